// The input checks and the evaluation bookkeeping that optimizer.h declares for every optimiser.
#include "tuner/optimizer.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

const char* to_string(StopReason reason) {
  switch (reason) {
    case StopReason::kBudget:
      return "budget";
    case StopReason::kTarget:
      return "target";
    case StopReason::kConverged:
      return "converged";
    case StopReason::kStopRequested:
      return "stop-requested";
  }
  return "unknown";
}

std::string stop_description(const OptimizerResult& result) {
  return result.detail.empty()
             ? std::string(to_string(result.stop_reason))
             : fmt::format("{} ({})", to_string(result.stop_reason), result.detail);
}

void validate_problem(const Eigen::VectorXd& start, const Box& bounds,
                      const OptimizerSettings& settings) {
  const Eigen::Index n = bounds.lower.size();
  if (n == 0) throw std::invalid_argument("bounds: dimension must be >= 1");
  if (bounds.upper.size() != n) {
    throw std::invalid_argument(
        fmt::format("bounds: lower has {} entries, upper has {}", n, bounds.upper.size()));
  }
  if (start.size() != n) {
    throw std::invalid_argument(
        fmt::format("start has {} entries, the bounds have {}", start.size(), n));
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    const double lo = bounds.lower[i];
    const double hi = bounds.upper[i];
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) {
      throw std::invalid_argument(
          fmt::format("bounds[{}] = [{}, {}]: must be finite with lower < upper", i, lo, hi));
    }
    if (!std::isfinite(hi - lo)) {
      throw std::invalid_argument(fmt::format("bounds[{}] = [{}, {}]: width overflows", i, lo, hi));
    }
    if (!(start[i] >= lo && start[i] <= hi)) {
      throw std::invalid_argument(
          fmt::format("start[{}] = {}: outside the bounds [{}, {}]", i, start[i], lo, hi));
    }
  }
  if (settings.max_evaluations < 1) {
    throw std::invalid_argument(
        fmt::format("max_evaluations = {}: must be >= 1", settings.max_evaluations));
  }
  if (!(settings.initial_step_fraction > 0.0 && settings.initial_step_fraction <= 1.0)) {
    throw std::invalid_argument(fmt::format("initial_step_fraction = {}: must be in (0, 1]",
                                            settings.initial_step_fraction));
  }
  if (std::isnan(settings.target_value)) {
    throw std::invalid_argument("target_value = nan: must be a number (-inf never stops)");
  }
}

EvaluationLedger::EvaluationLedger(const BatchObjective& objective, const Box& bounds,
                                   const OptimizerSettings& settings, const Eigen::VectorXd& start)
    : objective_(objective), bounds_(bounds), settings_(settings), best_point_(start) {}

void EvaluationLedger::evaluate(const std::vector<Eigen::VectorXd>& points,
                                std::vector<double>& costs) {
  // Broken invariants of the optimiser, not bad input: abort loudly rather than break the
  // contract (budget hard cap, points inside the bounds).
  if (static_cast<long>(points.size()) > remaining()) {
    fmt::print(stderr, "EvaluationLedger: {} points asked for with {} evaluations left\n",
               points.size(), remaining());
    std::abort();
  }
  for (const Eigen::VectorXd& x : points) {
    if (x.size() != bounds_.lower.size() || !(x.array() >= bounds_.lower.array()).all() ||
        !(x.array() <= bounds_.upper.array()).all()) {
      fmt::print(stderr, "EvaluationLedger: point outside the bounds\n");
      std::abort();
    }
  }
  if (points.empty()) return;
  costs.assign(points.size(), std::numeric_limits<double>::quiet_NaN());
  evaluations_ += static_cast<long>(points.size());
  objective_(points, costs);

  int best_index = -1;
  for (std::size_t i = 0; i < points.size(); ++i) {
    // `<` is false for NaN, so a NaN cost never becomes the best.
    if (costs[i] < best_cost_ &&
        (best_index < 0 || costs[i] < costs[static_cast<std::size_t>(best_index)])) {
      best_index = static_cast<int>(i);
    }
  }
  if (best_index >= 0) {
    best_cost_ = costs[static_cast<std::size_t>(best_index)];
    best_point_ = points[static_cast<std::size_t>(best_index)];
    if (settings_.on_new_best) settings_.on_new_best(best_point_, best_cost_, evaluations_);
  }
}

std::optional<StopReason> EvaluationLedger::should_stop() const {
  if (target_reached()) return StopReason::kTarget;
  if (remaining() <= 0) return StopReason::kBudget;
  if (settings_.stop_requested && settings_.stop_requested()) return StopReason::kStopRequested;
  return std::nullopt;
}

OptimizerResult EvaluationLedger::result(StopReason reason, std::string detail) const {
  OptimizerResult result;
  result.best_point = best_point_;
  result.best_cost = best_cost_;
  result.evaluations = evaluations_;
  result.stop_reason = reason;
  result.detail = std::move(detail);
  return result;
}

}  // namespace quadtune
