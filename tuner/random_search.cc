#include "tuner/random_search.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace quadtune {

namespace {

// Tags the stream so that it is unrelated to the CMA-ES and optbench streams of the same seed.
constexpr std::uint64_t kRandomSearchStream = 0x72616e646f6dULL;  // "random"

}  // namespace

Eigen::VectorXd sample_uniform(const Box& box, RandomEngine& engine) {
  const Eigen::Index n = box.lower.size();
  Eigen::VectorXd x(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double u = uniform01(engine);
    const double width = box.upper[i] - box.lower[i];
    // lower + u width can round past upper when u is within an ulp of 1.
    x[i] = std::min(box.lower[i] + u * width, box.upper[i]);
  }
  return x;
}

void RandomSearchOptions::validate() const {
  if (batch_size < 1) {
    throw std::invalid_argument(fmt::format("batch_size = {}: must be >= 1", batch_size));
  }
}

RandomSearch::RandomSearch(RandomSearchOptions options) : options_(options) { options_.validate(); }

OptimizerResult RandomSearch::minimize(const BatchObjective& objective,
                                       const Eigen::VectorXd& start, const Box& bounds,
                                       const OptimizerSettings& settings) {
  validate_problem(start, bounds, settings);
  EvaluationLedger ledger(objective, bounds, settings, start);
  RandomEngine engine(derive_seed({settings.seed, kRandomSearchStream}));
  bool start_pending = options_.evaluate_start;
  std::vector<Eigen::VectorXd> batch;
  std::vector<double> costs;
  while (true) {
    if (const auto reason = ledger.should_stop()) {
      return ledger.result(*reason, fmt::format("{} points", ledger.evaluations()));
    }
    const long size = std::min<long>(options_.batch_size, ledger.remaining());
    batch.clear();
    if (start_pending) {
      batch.push_back(start);
      start_pending = false;
    }
    while (static_cast<long>(batch.size()) < size) batch.push_back(sample_uniform(bounds, engine));
    ledger.evaluate(batch, costs);
  }
}

}  // namespace quadtune
