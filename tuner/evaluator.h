// Flies candidates x scenarios in parallel and turns each candidate's flights into one cost.
//
// Determinism: every rollout's random stream is fixed by (run seed, scenario index) and, with
// per-candidate streams, the candidate's evaluation index; results land in slots indexed by
// (candidate, scenario) and are combined in index order after the parallel loop. So the costs are
// bit-identical for every thread count and every schedule.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "core/gains.h"
#include "core/trajectory.h"
#include "core/vehicle.h"
#include "sim/rollout.h"
#include "tuner/cost.h"
#include "tuner/scenario_set.h"

namespace quadtune {

// Common random numbers (the default) give every candidate the same gusts and noise on a given
// scenario, so J is a deterministic function of the gains: comparisons between candidates are
// fair and the local searches and the finite differences of the polish see a smooth function.
// Per-candidate streams draw fresh noise for every evaluation (seed from the candidate index).
enum class NoiseStreams { kCommon, kPerCandidate };

struct TuningProblem {
  VehicleParams model = crazyflie2();
  QuinticTrajectory trajectory = default_trajectory();
  SimulationOptions options;
  CrazySExtras crazys;
  std::optional<VehicleParams> plant_vehicle;  // The plant's vehicle; none: the model.
  std::vector<Scenario> scenarios;
  // What each scenario flies, one per scenario; empty: every one flies `trajectory`.
  std::vector<QuinticTrajectory> scenario_trajectories;
  // The tracking scale of each scenario's cost (m), one per scenario, in place of
  // weights.tracking_scale_m (CostWeights); empty: that scale for every one.
  std::vector<double> tracking_scales_m;
  CostWeights weights;
  Aggregate aggregate = Aggregate::kMean;
  double cvar_alpha = 0.25;
  NoiseStreams streams = NoiseStreams::kCommon;

  const QuinticTrajectory& trajectory_of(std::size_t scenario) const {
    return scenario_trajectories.empty() ? trajectory : scenario_trajectories[scenario];
  }
};

// Throws std::invalid_argument unless the per-scenario vectors are empty or one per scenario
// and every tracking scale is finite and > 0.
void validate(const TuningProblem& problem);

struct Evaluation {
  double cost = 0.0;  // terms.total() + nominal_excess
  Gains gains{};
  CostTerms terms;  // Aggregated over the scenarios.
  // The mean of each metric over the flights the aggregate combines (all of them for the mean,
  // the costliest for the worst, ...): what the cost was computed from, in physical units.
  Metrics metrics;
  // What the nominal plant's saturation above its budget costs (CostWeights::
  // nominal_saturation_limit), the one part of the cost outside terms: the global search of a
  // tune minimises terms.total(), the refinement the cost (tuner/tune.h).
  double nominal_excess = 0.0;
  int failed_flights = 0;     // Scenarios on which the flight did not end ok.
  int violating_flights = 0;  // Scenarios on which a flown flight violated a constraint.
};

// Whether flights[0] of a candidate is the nominal plant as configured (scenario 0 of every
// scenario set, and the one flight of `simulate`), which pays the nominal saturation budget
// (CostWeights::nominal_saturation_limit), or a flight of another plant, priced on its terms alone
// (a held-out plant of a per-scenario sweep row).
enum class NominalFlight { kFirst, kNone };

// Combines one candidate's flights (in scenario order) into its evaluation: the per-flight costs
// aggregated as aggregate() does, the mean metrics of the flights it combined, the saturation
// constraint on their mean saturation (tuner/cost.h) and, with NominalFlight::kFirst, the nominal
// saturation budget of flights[0]. Every cost quadtune reports (tune, sweep, simulate) is this
// one's, so one flight has one cost whichever command prices it.
// `tracking_scales_m`, when not empty, holds each flight's tracking scale in place of the
// weights' (TuningProblem::tracking_scales_m).
Evaluation judge(const Gains& gains, std::span<const RolloutResult> flights,
                 const CostWeights& weights, Aggregate how, double cvar_alpha,
                 std::span<const double> tracking_scales_m = {},
                 NominalFlight nominal = NominalFlight::kFirst);

// What the nominal plant's saturation above its limit costs (CostWeights::
// nominal_saturation_limit): flights[0] is the nominal plant.
double nominal_saturation_excess(std::span<const RolloutResult> flights,
                                 const CostWeights& weights);

// The mean of each metric over flights[used[0]], flights[used[1]], ... (one flight: its values).
Metrics mean_metrics(std::span<const RolloutResult> flights, const std::vector<int>& used);

// Per-scenario tracking scales from a reference gain set's flights (TuningProblem::
// tracking_scales_m): each scenario's RMS position error flown by `reference`, so that a
// scenario's tracking is priced against what that set does there and hard and easy scenarios
// weigh alike. No less than kReferenceScaleFloor x weights.tracking_scale_m (a reference that
// tracks a gentle flight to a millimetre must not make its millimetres dear); where the
// reference fails, weights.tracking_scale_m. The flights are `problem`'s own (its streams, the
// reference as candidate 0).
inline constexpr double kReferenceScaleFloor = 0.1;
std::vector<double> reference_tracking_scales(const TuningProblem& problem, const Gains& reference,
                                              int threads);

// A placeholder worse than every evaluation: infinite cost.
inline Evaluation unevaluated() {
  Evaluation e;
  e.cost = std::numeric_limits<double>::infinity();
  return e;
}

class Evaluator {
 public:
  // threads >= 1; OpenMP runs the rollouts, the calling thread included.
  Evaluator(const TuningProblem& problem, int threads);

  // `first_index` is the evaluation index of candidates[0] (it seeds per-candidate streams).
  std::vector<Evaluation> evaluate(const std::vector<Gains>& candidates, long first_index);

  // The flights behind evaluate(): result [c * scenarios + s] is candidate c on scenario s.
  // `traces`, when not null, holds one sink (or null) per flight in the same order.
  std::vector<RolloutResult> fly_batch(const std::vector<Gains>& candidates, long first_index,
                                       TraceSink* const* traces = nullptr);

  // Combines one candidate's flights (in scenario order) into its evaluation.
  Evaluation combine(const Gains& gains, const RolloutResult* flights) const;

  long rollouts() const { return rollouts_; }
  const TuningProblem& problem() const { return problem_; }
  int threads() const { return threads_; }

 private:
  Scenario scenario_for(int scenario, long candidate_index) const;

  const TuningProblem& problem_;
  int threads_;
  long rollouts_ = 0;
};

}  // namespace quadtune
