// One interface for every search over a box: CMA-ES, NLopt's derivative-free algorithms and
// random search. The tuner's search space maps gains to a box; benchmarks use it directly.
//
// Contract, for every implementation:
// - The objective is called with batches of points (a CMA-ES population, or a single point for
//   sequential algorithms), so that the caller can evaluate a batch in parallel. Costs come back
//   in the order of the points. Every cost is finite (the tuner guarantees it).
// - The total number of points ever passed to the objective never exceeds
//   settings.max_evaluations, and every point lies inside the bounds.
// - Same inputs and seed give the same sequence of objective calls, bit for bit. No hidden or
//   global random state survives between runs (NLopt's global seed is set from settings.seed
//   before every run).
// - The best point seen is returned even when the run stops early (budget, target, stop request,
//   or an exception from the objective, which is rethrown after the optimiser has been unwound).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace quadtune {

struct Box {
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  int dimension() const { return static_cast<int>(lower.size()); }
};

// costs[i] = f(points[i]); costs is already sized to points.size().
using BatchObjective =
    std::function<void(const std::vector<Eigen::VectorXd>& points, std::vector<double>& costs)>;

struct OptimizerSettings {
  long max_evaluations = 1000;  // Hard cap on points evaluated.
  std::uint64_t seed = 0;
  // Stop as soon as a cost <= target_value has been seen (benchmarks); -inf never stops.
  double target_value = -std::numeric_limits<double>::infinity();
  // Initial step as a fraction of each bound's width (CMA-ES sigma0, NLopt initial step).
  double initial_step_fraction = 0.2;
  // Polled between batches; returning true ends the run cleanly with the best point so far.
  std::function<bool()> stop_requested;
  // Called after a batch whenever it holds a new best point (cost strictly below every earlier
  // one), with the number of points evaluated so far. A progress log for the caller, and the one
  // way to know the best point of a run that ends in an exception from the objective: the
  // exception is rethrown, so no OptimizerResult comes back.
  std::function<void(const Eigen::VectorXd& point, double cost, long evaluations)> on_new_best;
};

enum class StopReason {
  kBudget,         // max_evaluations used.
  kTarget,         // target_value reached.
  kConverged,      // The algorithm's own termination criteria (tolerances).
  kStopRequested,  // stop_requested() returned true.
};
const char* to_string(StopReason reason);

struct OptimizerResult {
  Eigen::VectorXd best_point;
  double best_cost = std::numeric_limits<double>::infinity();
  long evaluations = 0;
  StopReason stop_reason = StopReason::kBudget;
  // Algorithm-specific, in words: "IPOP restart 3, tolfun", "the cost changed by less than its
  // relative tolerance"; may be empty (an NLopt run its budget ended).
  std::string detail;
};
// The stop as a report line says it: "budget", or with a detail "converged (the cost ...)".
std::string stop_description(const OptimizerResult& result);

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  virtual std::string name() const = 0;
  // `start` lies inside `bounds`. Throws std::invalid_argument for bad bounds or settings.
  virtual OptimizerResult minimize(const BatchObjective& objective, const Eigen::VectorXd& start,
                                   const Box& bounds, const OptimizerSettings& settings) = 0;
};

// Names accepted by make_optimizer: "cmaes", "random", and the NLopt algorithms "bobyqa",
// "cobyla", "sbplx", "neldermead", "praxis", "crs2", "isres", "esch", "direct-l", "mlsl".
std::vector<std::string> optimizer_names();
// Throws std::invalid_argument listing the known names for an unknown one.
std::unique_ptr<Optimizer> make_optimizer(const std::string& name);

// The checks every minimize() starts with. Throws std::invalid_argument naming what is wrong:
// bounds empty, of unequal sizes, not finite, or not lower < upper in every coordinate; start of
// another size, not finite or outside the bounds; max_evaluations < 1; initial_step_fraction not
// in (0, 1]; target_value NaN.
void validate_problem(const Eigen::VectorXd& start, const Box& bounds,
                      const OptimizerSettings& settings);

// The bookkeeping every implementation shares, so that the contract above is kept in one place:
// it counts points against the budget, keeps the best point, notices the target, polls the stop
// request and reports new best points. One ledger per run, used from one thread.
class EvaluationLedger {
 public:
  // `start` stands as the best point (with cost +inf) until something has been evaluated.
  EvaluationLedger(const BatchObjective& objective, const Box& bounds,
                   const OptimizerSettings& settings, const Eigen::VectorXd& start);

  // Passes the points to the objective in one call; costs is resized to points.size(). The
  // points count against the budget even if the objective throws (they were handed out). More
  // points than remaining(), or a point outside the bounds, is a bug of the calling optimiser
  // and aborts. A NaN cost is kept but never becomes the best.
  void evaluate(const std::vector<Eigen::VectorXd>& points, std::vector<double>& costs);

  long evaluations() const { return evaluations_; }
  long remaining() const { return settings_.max_evaluations - evaluations_; }
  bool target_reached() const { return best_cost_ <= settings_.target_value; }
  const Eigen::VectorXd& best_point() const { return best_point_; }
  double best_cost() const { return best_cost_; }

  // The reason to end the run now, checked in the order target, budget, stop request (polled
  // here, so call it between batches only); nullopt to go on.
  std::optional<StopReason> should_stop() const;

  OptimizerResult result(StopReason reason, std::string detail) const;

 private:
  const BatchObjective& objective_;
  const Box& bounds_;
  const OptimizerSettings& settings_;
  long evaluations_ = 0;
  Eigen::VectorXd best_point_;
  double best_cost_ = std::numeric_limits<double>::infinity();
};

}  // namespace quadtune
