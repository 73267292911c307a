// The throughput figures of `quadtune bench`: rollouts and plant steps per second for each
// plant, alone and in lock-step batches, the straightforward reference beside them, where a
// batch rollout's time goes, tuner evaluations per second on 1 and 2 threads, a robust tune,
// peak memory. Every figure is the median of `repetitions` timings on this machine; the
// flights' timings are the thread's CPU time (one thread; time the core spent on another
// process does not count), the tunes' wall clock. The timings of one repetition run back to
// back, so that a drift in the machine's speed touches all of them alike.
#pragma once

#include <functional>
#include <string>

#include "bench/phase_split.h"

namespace quadtune {

// Where run_benchmarks is, for a progress line: the part being timed (kBenchmarkParts of them,
// in order) and how many of its `steps` (repetitions or 1- and 2-thread pairs) are done.
struct BenchProgress {
  std::string part;
  int done = 0;
  int steps = 0;
};
inline constexpr int kBenchmarkParts = 5;

struct BenchSettings {
  // Called on the calling thread as each part starts (done 0) and after each of its steps; it
  // changes no figure. Empty: nothing is called.
  std::function<void(const BenchProgress&)> progress;
  int repetitions = 5;
  int batch_flights = 16;       // Flights per batch timing (a multiple of the batch width).
  // The timed tune: the default tune's algorithm (CMA-ES, then the Sbplx refinement's two runs
  // side by side) and, by default, its eight training plants, so that an evaluation is a
  // tune's: eight flights.
  // Candidates (each flown on every plant): 80 are four whole CMA-ES generations of 16 and,
  // for a CMA-ES refinement, one more, as in the default tune (100 and 25 of them).
  long tune_evaluations = 80;
  int tune_scenarios = 8;      // Plants per evaluation.
  int scaling_pairs = 9;  // Adjacent 1- and 2-thread tunes whose time ratios give the scaling.
  // The robust tune (16 plants x 3,000 candidates, 2 threads) is timed over its first
  // `robust_tune_fraction` of evaluations and scaled up.
  double robust_tune_fraction = 0.05;
};

// The robust tune of the bench: CMA-ES over the default scenario on 16 plants (the nominal one
// and 15 perturbed), 3,000 candidates.
inline constexpr int kRobustTuneScenarios = 16;
inline constexpr long kRobustTuneCandidates = 3000;

struct BenchReport {
  // 65 s flights (the handout's trajectory, no hold), 1 kHz control, 1 ms RK4 steps.
  double rollout_ms_crazys = 0;  // Amortised, in batches (the tuner's path).
  double rollout_ms_design = 0;
  double rollout_ms_crazys_noisy = 0;   // In batches, with a tune's odometry noise, one seed:
                                        // candidates on one plant under common random numbers.
  double rollout_ms_crazys_noisy_own_seeds = 0;  // The same, each flight its own noise seed: a
                                                 // candidate on several plants, validation.
  double rollout_ms_crazys_scalar = 0;  // One flight at a time.
  double rollout_ms_design_scalar = 0;
  double rollout_ms_design_reference = 0;         // bench/reference_design_flight.cc, our flags.
  double rollout_ms_design_reference_native = 0;  // The same, -O3 -march=native.
  double steps_per_second_crazys = 0;      // Plant steps per second, batches.
  double steps_per_second_design = 0;
  double steps_per_second_crazys_scalar = 0;
  double steps_per_second_design_scalar = 0;
  PhaseTimes phases;  // Of rollout_ms_crazys_noisy.
  double tune_evals_per_second_1t = 0;
  double tune_evals_per_second_2t = 0;
  double tune_scaling_2t = 0;      // Median over adjacent pairs of t(1 thread) / t(2 threads).
  double tune_scaling_2t_min = 0;  // The lowest pair.
  double tune_scaling_2t_cpu = 0;  // 2 x CPU time(1 thread) / CPU time(2 threads), median.
  double tune_cpu_share_2t = 0;    // CPU time / (2 x wall time) of the 2-thread runs, median.
  // The same tune with its Sbplx refinement in one run (TuneSettings::refine_runs = 1), whose
  // steps are one candidate each.
  double tune_evals_per_second_2t_one_refine_run = 0;
  double tune_scaling_2t_one_refine_run = 0;
  double tune_scaling_2t_one_refine_run_min = 0;
  // The same tune with the CMA-ES refinement (TuneSettings::refine_algorithm = "cmaes").
  double tune_evals_per_second_2t_cmaes_refine = 0;
  double tune_scaling_2t_cmaes_refine = 0;
  double tune_scaling_2t_cmaes_refine_min = 0;
  double robust_tune_s = 0;        // Scaled to the whole tune.
  double peak_memory_mb = 0;       // Peak resident set of the process.
  long plant_steps_per_rollout = 0;
};

BenchReport run_benchmarks(const BenchSettings& settings);

}  // namespace quadtune
