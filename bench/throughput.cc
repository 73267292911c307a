#include "bench/throughput.h"

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "bench/benchmark_flight.h"
#include "bench/phase_split.h"
#include "bench/reference_design_flight.h"
#include "sim/rollout.h"
#include "tuner/evaluator.h"
#include "tuner/scenario_set.h"
#include "tuner/search_space.h"
#include "tuner/tune.h"

namespace quadtune {

namespace {

double seconds(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// CPU seconds of the calling thread: what a one-thread timing counts, so that another process
// taking the core for a while (this machine's two cores are shared) does not count.
double thread_seconds(const std::function<void()>& work) {
  auto now = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
  };
  const double start = now();
  work();
  return now() - start;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct NullObserver : TuneObserver {
  void on_evaluation(long, const Gains&, const Evaluation&) override {}
};

// Seconds of the process's CPU time, all threads.
double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto seconds_of = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds_of(usage.ru_utime) + seconds_of(usage.ru_stime);
}

struct TuneTime {
  double wall_s;
  double cpu_s;  // Of every thread: an idle OpenMP thread spins, so waiting counts too.
};

// A tune's refinement: the default (two Sbplx runs side by side), or another.
struct Refinement {
  std::string algorithm = TuneSettings{}.refine_algorithm;
  int runs = TuneSettings{}.refine_runs;
};

// The default tune's algorithm (CMA-ES, then a refinement) on the default scenario (odometry
// noise on CrazyS) on `scenarios` plants, `evaluations` candidates.
TuneTime time_tune(long evaluations, int scenarios, int threads, const Refinement& refine = {}) {
  TuningProblem problem;
  Scenario base;
  base.disturbances.noise = crazyflie_sensor_noise();
  problem.scenarios = make_scenarios(base, scenarios, 1, {});
  std::array<bool, kGainCount> free;
  free.fill(true);
  const SearchSpace space(default_gain_bounds(), free, true, published_gains());
  TuneSettings settings;
  settings.budget_rollouts = evaluations * scenarios;
  settings.refine_algorithm = refine.algorithm;
  settings.refine_runs = refine.runs;
  const double cpu_start = cpu_seconds();
  const double wall = seconds([&] {
    Evaluator evaluator(problem, threads);
    NullObserver observer;
    run_tune(evaluator, space, settings, observer);
  });
  return {wall, cpu_seconds() - cpu_start};
}

void report_progress(const BenchSettings& s, const std::string& part, int done, int steps) {
  if (s.progress) s.progress({part, done, steps});
}

struct TuneScaling {
  double evals_per_second_1t, evals_per_second_2t;
  double median, min;  // Of t(1 thread) / t(2 threads) over the pairs.
  double cpu;          // 2 x CPU time(1 thread) / CPU time(2 threads), median.
  double share;        // CPU time / (2 x wall time) of the 2-thread runs, median.
};

// Scaling: 1- and 2-thread tunes in adjacent pairs, in alternating order (1, 2, then 2, 1),
// so that a drift in the machine's speed over a pair cancels; the ratio within each pair, then
// the median over the pairs: a pair disturbed by another process moves the median little. A
// process that holds a core for longer slows every 2-thread run, which no statistic undoes:
// the share of two cores the 2-thread runs got says whether that happened, and the CPU-time
// ratio what the scaling is on cores of its own (the same work on 2 threads, the spinning of a
// thread that waits included, against 1).
TuneScaling measure_scaling(const BenchSettings& s, const Refinement& refine,
                            const std::string& part) {
  std::vector<double> one_thread, two_threads, ratios, cpu_ratios, shares;
  for (int p = 0; p < s.scaling_pairs; ++p) {
    report_progress(s, part, p, s.scaling_pairs);
    TuneTime t1, t2;
    if (p % 2 == 0) {
      t1 = time_tune(s.tune_evaluations, s.tune_scenarios, 1, refine);
      t2 = time_tune(s.tune_evaluations, s.tune_scenarios, 2, refine);
    } else {
      t2 = time_tune(s.tune_evaluations, s.tune_scenarios, 2, refine);
      t1 = time_tune(s.tune_evaluations, s.tune_scenarios, 1, refine);
    }
    one_thread.push_back(t1.wall_s);
    two_threads.push_back(t2.wall_s);
    ratios.push_back(t1.wall_s / t2.wall_s);
    cpu_ratios.push_back(2.0 * t1.cpu_s / t2.cpu_s);
    shares.push_back(t2.cpu_s / (2.0 * t2.wall_s));
  }
  report_progress(s, part, s.scaling_pairs, s.scaling_pairs);
  const double evaluations = static_cast<double>(s.tune_evaluations);
  return {evaluations / median(one_thread), evaluations / median(two_threads), median(ratios),
          *std::min_element(ratios.begin(), ratios.end()), median(cpu_ratios), median(shares)};
}

}  // namespace

BenchReport run_benchmarks(const BenchSettings& s) {
  BenchReport report;
  const BenchmarkFlight crazys(PlantKind::kCrazyS), design(PlantKind::kDesign);
  const BenchmarkFlight noisy(PlantKind::kCrazyS, BenchNoise::kTypicalOdometry);
  const RolloutInputs crazys_in = crazys.inputs(), design_in = design.inputs();
  const RolloutInputs noisy_in = noisy.inputs();
  const OwnSeedFlights own_seeds(noisy, static_cast<std::size_t>(s.batch_flights));
  std::vector<const RolloutInputs*> crazys_batch(s.batch_flights, &crazys_in);
  std::vector<const RolloutInputs*> design_batch(s.batch_flights, &design_in);
  std::vector<const RolloutInputs*> noisy_batch(s.batch_flights, &noisy_in);
  std::vector<RolloutResult> results(s.batch_flights);
  const double reference_kd = design.gains.kd;
  std::vector<PhaseTimes> phases;
  // The flights take turns within each repetition, so that a machine whose speed drifts (a
  // shared or throttled core) slows them alike and their ratios stay meaningful.
  const std::function<void()> work[] = {
      [&] { fly(crazys_in); },
      [&] { fly_batch(crazys_batch.data(), crazys_batch.size(), results.data()); },
      [&] { fly(design_in); },
      [&] { fly_batch(design_batch.data(), design_batch.size(), results.data()); },
      [&] { reference::fly_design(reference_kd, 0.0); },
      [&] { reference_native::fly_design(reference_kd, 0.0); },
      [&] { fly_batch(noisy_batch.data(), noisy_batch.size(), results.data()); },
      [&] { phases.push_back(time_phases(noisy_in)); },
      [&] { fly_batch(own_seeds.batch.data(), own_seeds.batch.size(), results.data()); }};
  constexpr int kWork = sizeof(work) / sizeof(work[0]);
  std::vector<double> times[kWork];
  const std::string flights_part = "rollouts and their phases";
  for (int r = 0; r < s.repetitions; ++r) {
    report_progress(s, flights_part, r, s.repetitions);
    for (int w = 0; w < kWork; ++w) times[w].push_back(thread_seconds(work[w]));
  }
  report_progress(s, flights_part, s.repetitions, s.repetitions);
  const double flights = static_cast<double>(s.batch_flights);
  report.plant_steps_per_rollout = crazys.plant_steps();
  const double steps = static_cast<double>(report.plant_steps_per_rollout);
  const double crazys_scalar = median(times[0]), crazys_batched = median(times[1]) / flights;
  const double design_scalar = median(times[2]), design_batched = median(times[3]) / flights;
  report.rollout_ms_crazys = 1e3 * crazys_batched;
  report.rollout_ms_crazys_scalar = 1e3 * crazys_scalar;
  report.steps_per_second_crazys = steps / crazys_batched;
  report.steps_per_second_crazys_scalar = steps / crazys_scalar;
  report.rollout_ms_design = 1e3 * design_batched;
  report.rollout_ms_design_scalar = 1e3 * design_scalar;
  report.steps_per_second_design = steps / design_batched;
  report.steps_per_second_design_scalar = steps / design_scalar;
  report.rollout_ms_design_reference = 1e3 * median(times[4]);
  report.rollout_ms_design_reference_native = 1e3 * median(times[5]);
  report.rollout_ms_crazys_noisy = 1e3 * median(times[6]) / flights;
  report.rollout_ms_crazys_noisy_own_seeds = 1e3 * median(times[8]) / flights;
  auto median_of = [&](double PhaseTimes::*field) {
    std::vector<double> v;
    for (const PhaseTimes& p : phases) v.push_back(p.*field);
    return median(v);
  };
  report.phases.plant_ms = median_of(&PhaseTimes::plant_ms);
  report.phases.odometry_ms = median_of(&PhaseTimes::odometry_ms);
  report.phases.controller_ms = median_of(&PhaseTimes::controller_ms);
  report.phases.noise_ms = median_of(&PhaseTimes::noise_ms);
  report.phases.metrics_ms = median_of(&PhaseTimes::metrics_ms);
  report.phases.flown = phases.front().flown;

  const TuneScaling default_tune = measure_scaling(s, {}, "tune scaling, 1 and 2 threads");
  report.tune_evals_per_second_1t = default_tune.evals_per_second_1t;
  report.tune_evals_per_second_2t = default_tune.evals_per_second_2t;
  report.tune_scaling_2t = default_tune.median;
  report.tune_scaling_2t_min = default_tune.min;
  report.tune_scaling_2t_cpu = default_tune.cpu;
  report.tune_cpu_share_2t = default_tune.share;
  const TuneScaling one_run = measure_scaling(s, {.runs = 1}, "tune scaling, one refinement run");
  report.tune_evals_per_second_2t_one_refine_run = one_run.evals_per_second_2t;
  report.tune_scaling_2t_one_refine_run = one_run.median;
  report.tune_scaling_2t_one_refine_run_min = one_run.min;
  const TuneScaling cmaes =
      measure_scaling(s, {.algorithm = "cmaes"}, "tune scaling, CMA-ES refinement");
  report.tune_evals_per_second_2t_cmaes_refine = cmaes.evals_per_second_2t;
  report.tune_scaling_2t_cmaes_refine = cmaes.median;
  report.tune_scaling_2t_cmaes_refine_min = cmaes.min;

  const long robust_candidates = std::max(
      1L, std::lround(s.robust_tune_fraction * static_cast<double>(kRobustTuneCandidates)));
  std::vector<double> robust;
  for (int r = 0; r < s.repetitions; ++r) {
    report_progress(s, "robust tune", r, s.repetitions);
    robust.push_back(time_tune(robust_candidates, kRobustTuneScenarios, 2).wall_s);
  }
  report_progress(s, "robust tune", s.repetitions, s.repetitions);
  report.robust_tune_s = median(robust) * static_cast<double>(kRobustTuneCandidates) /
                         static_cast<double>(robust_candidates);

  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  report.peak_memory_mb = usage.ru_maxrss / 1024.0;  // Linux reports KiB.
  return report;
}

}  // namespace quadtune
