// Flying a sweep's grid and writing its table: one row per grid point.
//
// Each point is flown on the scenario set of its own flight: scenario 0 is the point itself, and
// with --scenarios N > 1 scenarios 1..N-1 perturb copies of it (tuner/scenario_set.h), drawn from
// the run seed, so every point meets the same perturbations, gusts and noise and rows differ only
// by the varied values. A row then reads:
//   status, failure_reason, failure_time_s  "ok" when every flight of the point flew to the end;
//                                           otherwise those of its first failed scenario
//   failed_flights                          how many of the N flights failed
//   metric columns                          the mean over the flights the aggregate uses: all N
//                                           for mean, the costliest one for worst, the
//                                           ceil(alpha N) costliest for cvar (each metric over
//                                           the part of its flight that was flown)
//   cost columns                            the terms combined by --aggregate over the N flights,
//                                           and the nominal saturation budget of scenario 0,
//                                           exactly as tune prices a candidate
// With N = 1 the row is the point's one flight, as `simulate` would report it. With
// per_scenario set there is a row per point and scenario instead, each that flight alone, with the
// scenario's index, plant mismatch, wind and flight seed after the varied values.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/scenario_options.h"
#include "sweep/sweep_grid.h"
#include "tuner/batch_flights.h"
#include "tuner/cost.h"
#include "tuner/evaluator.h"

namespace quadtune {

// A sweep is at most this many flights (points x scenarios): about 3.5 hours at 50 ms a flight
// on 2 cores, and the table stays a few tens of megabytes.
inline constexpr std::size_t kMaxSweepFlights = 250000;

struct SweepSettings {
  SweepGrid grid;
  SweepPoint base;  // The flight the options describe, before the axes set their values.
  // What every flight shares; its trajectory is the one a point without a trajectory axis flies,
  // before the point's time scale.
  FlightCommon common;
  ScenarioSetOptions scenarios;
  std::uint64_t seed = 0;  // Run seed: the perturbed plants and their random streams.
  CostWeights weights;
  bool per_scenario = false;                          // A row per flight instead of per point.
  ScenarioStream stream = ScenarioStream::kTraining;  // Which plants the scenario set draws.
};

struct SweepRow {
  RolloutStatus status = RolloutStatus::kOk;
  FailureReason reason = FailureReason::kNone;
  double failure_time_s = 0.0;
  int failed_flights = 0;
  Metrics metrics;
  CostTerms cost;
  // The nominal plant's saturation above its budget (Evaluation::nominal_excess): paid by a row
  // whose flights start with the nominal plant, as tune prices a candidate.
  double nominal_excess = 0.0;
  Gains gains{};  // What the point flew.

  // The cost tune gives these flights (Evaluation::cost): the terms and the nominal budget.
  double total_cost() const { return cost.total() + nominal_excess; }
  // Per-scenario rows: which scenario, and what it flew.
  int scenario_index = -1;
  Scenario scenario;
  ScenarioKind scenario_kind = ScenarioKind::kNominal;
  std::string scenario_trajectory;  // ScenarioSet::trajectories' entry.
};

// The flights of point `index`, scenario by scenario.
std::vector<FlightCase> point_flights(const SweepSettings& settings, std::size_t index);

// Throws UsageError for a sweep above kMaxSweepFlights or for the first point that is not a valid
// flight, naming the point's values and what is wrong.
void validate_sweep(const SweepSettings& settings);

// One point's row from its flights in scenario order, priced by judge() (tuner/evaluator.h).
SweepRow combine_point(const Gains& gains, const std::vector<RolloutResult>& flights,
                       const CostWeights& weights, Aggregate how, double cvar_alpha,
                       NominalFlight nominal = NominalFlight::kFirst);

// Flies every point (in parallel over all flights, `threads` >= 1) and returns the rows in point
// order (and scenario order within a point, with per_scenario); bit-identical for every thread
// count. `progress`, when set, is called from the calling
// thread after each batch with the points done.
std::vector<SweepRow> fly_sweep(const SweepSettings& settings, int threads,
                                const std::function<void(std::size_t done)>& progress = {});

// The table: `comment_lines` as "# " lines, the header row, a row per point.
std::string sweep_csv(const SweepSettings& settings, const std::vector<SweepRow>& rows,
                      const std::vector<std::string>& comment_lines);

// The law whose own gains the table shows after the 14 (gain_alpha1 ...): the one an axis varies
// the gains of, or the sweep's --controller when no gains axis replaces it (a gains axis may mix
// laws); none for the seed's law, whose tables stay as they were (tune's validation.csv too).
std::optional<ControllerKind> table_controller(const SweepSettings& settings);

// The header row's column names.
std::vector<std::string> sweep_columns(const SweepSettings& settings);

}  // namespace quadtune
