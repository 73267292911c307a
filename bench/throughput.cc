#include "bench/throughput.h"

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <vector>

#include "bench/benchmark_flight.h"
#include "bench/reference_design_flight.h"
#include "sim/rollout.h"
#include "tuner/evaluator.h"
#include "tuner/scenario_set.h"
#include "tuner/search_space.h"
#include "tuner/tune.h"

namespace quadtune {

namespace {

double median_seconds(int repetitions, const std::function<void()>& work) {
  std::vector<double> times;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    work();
    times.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

struct NullObserver : TuneObserver {
  void on_evaluation(long, const Gains&, const Evaluation&) override {}
};

// Evaluations per second of a CMA-ES tune of the default scenario (odometry noise on CrazyS).
double tune_rate(const BenchSettings& s, int threads) {
  TuningProblem problem;
  Scenario base;
  base.disturbances.noise = {0.0005, 0.005, 0.001, 0.005};
  problem.scenarios = make_scenarios(base, s.tune_scenarios, 1, {});
  std::array<bool, kGainCount> free;
  free.fill(true);
  const SearchSpace space(default_gain_bounds(), free, true, published_gains());
  TuneSettings settings;
  settings.budget_rollouts = s.tune_evaluations * s.tune_scenarios;
  const double seconds = median_seconds(s.repetitions, [&] {
    Evaluator evaluator(problem, threads);
    NullObserver observer;
    run_tune(evaluator, space, settings, observer);
  });
  return static_cast<double>(s.tune_evaluations) / seconds;
}

}  // namespace

BenchReport run_benchmarks(const BenchSettings& s) {
  BenchReport report;
  for (const PlantKind plant : {PlantKind::kCrazyS, PlantKind::kDesign}) {
    const BenchmarkFlight flight(plant);
    report.plant_steps_per_rollout = flight.plant_steps();
    const RolloutInputs in = flight.inputs();
    const double scalar = median_seconds(s.repetitions, [&] { fly(in); });
    std::vector<const RolloutInputs*> inputs(s.batch_flights, &in);
    std::vector<RolloutResult> results(s.batch_flights);
    const double batch =
        median_seconds(s.repetitions,
                       [&] { fly_batch(inputs.data(), inputs.size(), results.data()); }) /
        s.batch_flights;
    const double steps = static_cast<double>(report.plant_steps_per_rollout);
    if (plant == PlantKind::kCrazyS) {
      report.rollout_ms_crazys = 1e3 * batch;
      report.rollout_ms_crazys_scalar = 1e3 * scalar;
      report.steps_per_second_crazys = steps / batch;
      report.steps_per_second_crazys_scalar = steps / scalar;
    } else {
      report.rollout_ms_design = 1e3 * batch;
      report.rollout_ms_design_scalar = 1e3 * scalar;
      report.steps_per_second_design = steps / batch;
      report.steps_per_second_design_scalar = steps / scalar;
    }
  }
  const double reference_kd = BenchmarkFlight(PlantKind::kDesign).gains.kd;
  report.rollout_ms_design_reference =
      1e3 * median_seconds(s.repetitions, [&] { reference::fly_design(reference_kd, 0.0); });
  report.tune_evals_per_second_1t = tune_rate(s, 1);
  report.tune_evals_per_second_2t = tune_rate(s, 2);

  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  report.peak_memory_mb = usage.ru_maxrss / 1024.0;  // Linux reports KiB.
  return report;
}

}  // namespace quadtune
