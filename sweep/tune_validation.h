// Held-out validation of a tune: its best gains and the published set flown on plants the search
// never saw, so that a lower cost on the training plants cannot hide gains that only fit them.
//
// The validation set is tune's scenario set drawn from the validation stream
// (tuner/scenario_set.h): the nominal plant as trained, the nominal plant with a Crazyflie's sensor
// noise (unless
// --perturb-sensor-noise 0) and --validation-plants perturbed plants within the training ranges,
// with their own gusts and noise. It is flown as a sweep (sweep/sweep_table.h) over the gains axis
// best, published with a row per flight, so validation.csv is exactly what
//   cd DIR && quadtune sweep --config validation.ini --out check.csv
// writes, and anyone can re-fly it.
#pragma once

#include <string>
#include <vector>

#include "io/option_parsing.h"
#include "sweep/sweep_table.h"
#include "io/tune_job.h"

namespace quadtune {

// Survival and tracking over one group of held-out cases (ScenarioKind): how many there are,
// how many each set flies, and on how many of those both fly the best tracks better.
struct CaseGroupSummary {
  int cases = 0;
  int flown_best = 0;
  int flown_published = 0;
  int both_flown = 0;
  int best_lower_rms = 0;
};

// Figures over the held-out perturbed plants (not the nominal ones). A median is over the plants
// a set flies (NaN when it flies none); dominates_share is over the plants both fly. The held-out
// trajectories and wide plants have groups of their own; `lost` names every held-out case, of any
// group, that the published set flies and the best does not.
struct ValidationSummary {
  int plants = 0;
  int flown_best = 0;
  int flown_published = 0;
  int both_flown = 0;
  int best_lower_rms = 0;  // Of the plants both fly, those where the best tracks better.
  double dominates_share = 0.0;
  double rms_best_median_m = 0.0;
  double rms_published_median_m = 0.0;
  double rms_ratio_median = 0.0;  // Median over the plants both fly of best RMS / published RMS.
  double saturation_best_median = 0.0;
  double saturation_published_median = 0.0;
  double chattering_best_median = 0.0;
  double chattering_published_median = 0.0;
  double commanded_tilt_p99_best_max_deg = 0.0;  // The largest over the plants the best flies.
  // Held-out plants a set flies but on which it breaks a constraint (the commanded tilt): an
  // engineer's limit a tune must keep off its training plants too.
  int violating_best = 0;
  int violating_published = 0;
  CaseGroupSummary trajectories;  // ScenarioKind::kHeldOutTrajectory.
  CaseGroupSummary wide_plants;   // ScenarioKind::kWidePlant.
  std::vector<std::string> lost;  // Case names (validation_case_name), in scenario order.
  // How each set's held-out flights that failed ended, every group together: the count of each
  // failure reason, in FailureReason order ("12 tilt, 4 ground_impact"); "" when none failed.
  std::string failures_best;
  std::string failures_published;
  // Better: no case lost, as many of every group flown, tracking better on at least 80 % of the
  // cases both fly (every group together) and no more plants outside the constraints. Worse:
  // fewer flown in all, or tracking better on under half. None flown: neither set flies a single
  // held-out case, so there is nothing to compare. Else mixed.
  enum class Verdict { kBetter, kMixed, kWorse, kNoneFlown } verdict = Verdict::kMixed;
};

// A held-out case for people: its kind and index, and what makes it that case, e.g.
// "held_out_trajectory 19: circle:radius=0.41:segment=1.3" or "wide_plant 24: mass x1.17,
// inertia x0.81, kF x0.93, kM x1.2, motor lag x1.5, delay 3".
std::string validation_case_name(const SweepRow& row);

struct Validation {
  SweepSettings settings;
  std::vector<SweepRow> rows;  // Best on every scenario, then published on every scenario.
  int scenarios = 0;           // Per gain set: the nominal plant(s), then the held-out ones.
  ValidationSummary summary;

  const SweepRow& best(int scenario) const { return rows[scenario]; }
  const SweepRow& published(int scenario) const { return rows[scenarios + scenario]; }
  ScenarioKind kind(int scenario) const;
};

// Flies the validation of `best` for `job` on `threads` threads.
Validation run_validation(const TuneJob& job, const Gains& best, int threads);

// The validation summary of each of `sets` against the published set, all flown in one sweep (the
// published set once).
std::vector<ValidationSummary> validate_gain_sets(const TuneJob& job,
                                                  const std::vector<Gains>& sets, int threads);

// validation.csv: the sweep table, under `comment_lines`.
std::string validation_csv(const Validation& validation,
                           const std::vector<std::string>& comment_lines);
// validation.ini: the sweep options that re-fly validation.csv from the tune's folder.
std::string validation_config(const po::variables_map& vm, const Validation& validation);
// The summary.json object.
std::string validation_json(const Validation& validation);
// "better", "mixed", "worse", "none_flown".
const char* to_string(ValidationSummary::Verdict verdict);
// One line for people: the verdict in words, with the figures behind it.
std::string validation_verdict(const ValidationSummary& summary);

}  // namespace quadtune
