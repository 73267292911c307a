// The objectives of a trade-off search over the gains, and the constraint handling.
//
// Each objective is a metric of a candidate's flights on the training plants, in physical units:
//   tracking         RMS 3-D position error (m), mean over the flights the aggregate combines
//   heading          RMS yaw error (rad), likewise
//   saturation       share of control steps with a rotor command clamped, likewise
//   chattering       total variation of the rotor commands per second (rad/s^2), likewise
//   worst-tracking   the largest RMS position error over the training plants (robustness)
//   cvar-tracking    the mean of the ceil(alpha n) largest RMS position errors (CVaR_alpha)
// The search minimises each over the cost's scale for it (tuner/cost.h: what the published set
// scores, so about 1 for the published set), capped at kTermCap scales as the cost caps its terms.
//
// Constraints (the commanded tilt, the saturation limit, failed flights) are the cost's: a
// candidate that violates one, or fails a flight, gets the cost's penalty (constraint_base plus
// its graded violation, or failure_base plus its graded unflown share, both far above kTermCap) in
// every objective. So every feasible candidate dominates every violating one, every violating one
// dominates every failed one, and within each class the penalised candidates lie on the diagonal,
// ranked by how far they violate or how far they got: the lexicographic ranking of the cost,
// which pagmo's unconstrained algorithms then respect through non-dominated sorting alone.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "sim/rollout.h"
#include "tuner/evaluator.h"

namespace quadtune {

enum class GainObjective {
  kTracking,
  kHeading,
  kSaturation,
  kChattering,
  kWorstTracking,
  kCvarTracking
};

// "tracking", "heading", "saturation", "chattering", "worst-tracking", "cvar-tracking".
const std::vector<std::string>& gain_objective_names();
const char* to_string(GainObjective objective);
// Throws std::invalid_argument for a name that is not an objective's.
GainObjective objective_from_name(const std::string& name);
// A comma list of distinct names, at least two; "" when fine, else what is wrong.
std::string objective_list_problem(const std::string& list);
// Throws std::invalid_argument with objective_list_problem's message.
std::vector<GainObjective> parse_objectives(const std::string& list);

// The column of the objective in front.csv and all.csv (its physical value):
// "rms_position_error_m", "worst_rms_position_error_m", ...
std::string objective_column(GainObjective objective);

// The robustness figures over a candidate's flights: the largest RMS position error, and the mean
// of the cvar_count(alpha, n) largest (tuner/scenario_set.h).
double worst_tracking(std::span<const RolloutResult> flights);
double cvar_tracking(std::span<const RolloutResult> flights, double cvar_alpha);

// The objective's physical value for a candidate judged into `evaluation`, with its robustness
// figures.
double objective_value(GainObjective objective, const Evaluation& evaluation,
                       double worst_tracking_m, double cvar_tracking_m);

// The value the search minimises for the objective: value / scale, capped at kTermCap.
double scaled_objective(GainObjective objective, double value, const CostWeights& weights);

enum class Feasibility { kFeasible, kViolating, kFailed };
Feasibility feasibility(const Evaluation& evaluation);
const char* to_string(Feasibility feasibility);

// The fitness vector of a candidate: the scaled objectives when feasible, else the penalty
// (terms.constraint + terms.failure) in every coordinate.
std::vector<double> penalised_fitness(const std::vector<GainObjective>& objectives,
                                      const std::vector<double>& values,
                                      const Evaluation& evaluation, const CostWeights& weights);

}  // namespace quadtune
