// Levenberg-Marquardt polish (Ceres) of a tuned point, on a residual vector.
//
// Residuals: the position error of every scenario's flight sampled every `sample_stride` control
// steps, scaled so that their sum of squares is T^2 / (2 T0), with T = w_track rms|e| /
// tracking_scale the tracking term and T0 its value at the start, plus one residual sqrt(term)
// each for the other capped terms and the failure term. So the least-squares objective is J with
// its tracking term replaced by T^2 / (2 T0), which has J's value slope in T at the start: the
// two agree on which way is down and by how much (with T^2 alone, tracking would weigh 2 T0 times
// its share in J). Samples after a failure hold the failure's error limit, so the vector has a
// fixed length.
//
// The Jacobian is a central difference in the unit-box coordinates with a deliberately large
// step (default 0.01, i.e. 1 % of each gain's log range, about 6 % of the gain): the rotor clamp
// and the boundary layers make the simulated flight piecewise smooth, and a step of the 1e-6
// that suits smooth functions would measure the kinks, not the slope. The 2n + 1 flights of a
// Jacobian are flown as one parallel batch; the last point flown without a Jacobian is kept, so
// the Jacobian at an accepted step (Ceres asks for it at the candidate it has just priced) flies
// only the 2n differences.
//
// Ceres' projected line search is off (max_num_line_search_step_size_iterations = 0): each of
// its trials asks for a full Jacobian, (2n + 1) flights per scenario, so it spent most of the
// budget on a few iterations. Without it the bounds are kept by Ceres projecting each step onto
// the box, and an iteration costs exactly one priced candidate and, if it is accepted, the 2n
// differences at it: at most (2n + 1) flights per scenario, which is what the budget check
// before each iteration reserves, so the polish never runs out of budget inside an iteration.
//
// Every flight is an evaluation: it is reported to `record` and counts toward `max_rollouts`.
// The polished point is kept only if its J is lower than the start's.
#pragma once

#include <functional>
#include <string>

#include <Eigen/Core>

#include "tuner/evaluator.h"
#include "tuner/search_space.h"

namespace quadtune {

struct PolishSettings {
  long max_rollouts = 600;
  double step = 0.01;       // Finite-difference step in unit-box coordinates.
  int sample_stride = 100;  // Control steps between tracking residuals.
  // Polled before each batch of flights; true ends the polish with the best point so far.
  std::function<bool()> stop_requested;
  // Called after each batch of flights with the index the next evaluation will get and the best
  // evaluation so far (the start's, until the polish beats it).
  std::function<void(long next_index, const Evaluation& best)> on_progress;
};

// What the polish did, from Ceres' own Solver::Summary where Ceres ran.
struct PolishResult {
  Eigen::VectorXd best_point;
  Evaluation best;
  bool ran = false;       // Ceres was called: the budget held a Jacobian and a step.
  bool improved = false;  // best.cost < cost_before.
  long rollouts = 0;
  int iterations = 0;        // Steps tried after iteration 0 (successful + unsuccessful).
  int successful_steps = 0;  // Of those, the ones Ceres accepted.
  // ceres::TerminationTypeToString of the summary's termination_type ("CONVERGENCE",
  // "NO_CONVERGENCE", "USER_SUCCESS" for a stop by the budget or a stop request, "FAILURE"), or
  // "SKIPPED" when Ceres did not run.
  std::string termination = "SKIPPED";
  std::string message;              // The summary's message, or why the polish was skipped.
  bool stopped_on_request = false;  // USER_SUCCESS by settings.stop_requested, not the budget.
  double cost_before = 0.0;         // J of the start.
  double cost_after = 0.0;          // J of best.
  double ceres_initial_cost = 0.0;  // Ceres' 1/2 |r|^2 at the start and at its final point.
  double ceres_final_cost = 0.0;
  std::string report;  // Ceres' brief report, or the reason it was skipped.
};

// One line for a run's report, why Ceres stopped in words rather than its enum: "polish: Ceres
// Levenberg-Marquardt, 12 iterations (7 accepted), converged (Function tolerance reached. ...);
// cost 1.86 -> 1.69, 300 rollouts", "..., stopped by its budget: another step would pass 600
// rollouts; ...", or "polish: skipped, ...".
std::string polish_summary_line(const PolishResult& result);

// `record(index, evaluation)` is called for every evaluation, in order, starting at
// `first_index`.
using EvaluationRecorder = std::function<void(long index, const Evaluation& evaluation)>;

PolishResult polish(Evaluator& evaluator, const SearchSpace& space, const Eigen::VectorXd& start,
                    const Evaluation& start_evaluation, long first_index,
                    const PolishSettings& settings, const EvaluationRecorder& record);

}  // namespace quadtune
