#include "tuner/optbench.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/random.h"
#include "tuner/optimizer.h"
#include "tuner/random_search.h"

namespace quadtune {

namespace {

constexpr std::uint64_t kOptbenchStream = 0x6f707462656e6368ULL;  // "optbench"
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void OptbenchConfig::validate() const {
  const int minimum_dimension = function == TestFunction::kRosenbrock ? 2 : 1;
  if (dimension < minimum_dimension) {
    throw std::invalid_argument(fmt::format("dimension = {}: must be >= {} for {}", dimension,
                                            minimum_dimension, to_string(function)));
  }
  if (seeds < 1) throw std::invalid_argument(fmt::format("seeds = {}: must be >= 1", seeds));
  if (!std::isfinite(target)) {
    throw std::invalid_argument(fmt::format("target = {}: must be finite", target));
  }
  const std::vector<std::string> names = optimizer_names();
  if (std::find(names.begin(), names.end(), algorithm) == names.end()) {
    throw std::invalid_argument(
        fmt::format("algorithm = '{}': must be one of {}", algorithm, fmt::join(names, ", ")));
  }
}

void summarise(OptbenchResult& result) {
  const auto k = result.runs.size();
  std::vector<double> successes;
  for (const OptbenchRun& run : result.runs) {
    if (run.success) successes.push_back(static_cast<double>(run.evaluations));
  }
  std::sort(successes.begin(), successes.end());
  result.success_rate =
      k > 0 ? static_cast<double>(successes.size()) / static_cast<double>(k) : 0.0;
  result.min_evaluations = successes.empty() ? kNaN : successes.front();
  result.max_evaluations = successes.empty() ? kNaN : successes.back();
  // Failures rank above every success, so order statistic i (0-based) of all K runs is a
  // success exactly when i < successes.size().
  auto order_statistic = [&successes](std::size_t i) {
    return i < successes.size() ? successes[i] : kNaN;
  };
  if (k == 0) {
    result.median_evaluations = kNaN;
  } else if (k % 2 == 1) {
    result.median_evaluations = order_statistic(k / 2);
  } else {
    result.median_evaluations = 0.5 * (order_statistic(k / 2 - 1) + order_statistic(k / 2));
  }
}

Box optbench_bounds(int dimension) {
  return Box{Eigen::VectorXd::Constant(dimension, -5.0), Eigen::VectorXd::Constant(dimension, 5.0)};
}

Eigen::VectorXd optbench_start(int dimension, std::uint64_t seed) {
  const Box region{Eigen::VectorXd::Constant(dimension, -4.0),
                   Eigen::VectorXd::Constant(dimension, 4.0)};
  RandomEngine engine(derive_seed({seed, kOptbenchStream}));
  return sample_uniform(region, engine);
}

OptbenchResult run_optbench(const OptbenchConfig& config) {
  config.validate();
  const Box bounds = optbench_bounds(config.dimension);

  OptbenchResult result;
  for (int k = 0; k < config.seeds; ++k) {
    const std::uint64_t seed = config.base_seed + static_cast<std::uint64_t>(k);
    const Eigen::VectorXd start = optbench_start(config.dimension, seed);

    long counted = 0;
    long first_hit = 0;  // 1-based index of the first point with f <= target; 0 if none yet.
    const BatchObjective objective = [&](const std::vector<Eigen::VectorXd>& points,
                                         std::vector<double>& costs) {
      for (std::size_t i = 0; i < points.size(); ++i) {
        costs[i] = evaluate(config.function, points[i]);
        ++counted;
        if (first_hit == 0 && costs[i] <= config.target) first_hit = counted;
      }
    };

    OptimizerSettings settings;
    settings.max_evaluations = config.budget();
    settings.seed = seed;
    settings.target_value = config.target;
    settings.initial_step_fraction = 0.2;
    const OptimizerResult r =
        make_optimizer(config.algorithm)->minimize(objective, start, bounds, settings);
    OptbenchRun run;
    run.seed = seed;
    run.success = first_hit > 0;
    run.evaluations = run.success ? first_hit : r.evaluations;
    run.best_cost = r.best_cost;
    run.stop = stop_description(r);
    result.runs.push_back(std::move(run));
  }
  summarise(result);
  return result;
}

}  // namespace quadtune
