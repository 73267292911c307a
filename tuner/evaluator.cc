#include "tuner/evaluator.h"

#include <algorithm>
#include <exception>
#include <stdexcept>

#include <omp.h>

#include "core/random.h"

namespace quadtune {

Evaluator::Evaluator(const TuningProblem& problem, int threads)
    : problem_(problem), threads_(threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  if (problem.scenarios.empty()) throw std::invalid_argument("a tuning problem needs a scenario");
}

Scenario Evaluator::scenario_for(int scenario, long candidate_index) const {
  Scenario s = problem_.scenarios[scenario];
  if (problem_.streams == NoiseStreams::kPerCandidate) {
    s.seed = derive_seed({s.seed, static_cast<std::uint64_t>(candidate_index)});
  }
  return s;
}

std::vector<RolloutResult> Evaluator::fly_batch(const std::vector<Gains>& candidates,
                                                long first_index, TraceSink* const* traces) {
  const int n_scenarios = static_cast<int>(problem_.scenarios.size());
  const long n_flights = static_cast<long>(candidates.size()) * n_scenarios;
  std::vector<RolloutResult> results(n_flights);
  std::vector<std::exception_ptr> errors(n_flights);

  // Flights are independent. Untraced flights go in lanes of kBatchWidth, flown together
  // (bit-identical to flying them one by one): scenario by scenario, the candidates side by
  // side, so that with common random numbers a batch's lanes share one noise and gust seed,
  // drawn once for all of them (LaneNormals). Dynamic scheduling balances batches whose flights
  // end early. Every flight writes only its own slot.
  std::vector<Scenario> scenarios(n_flights);
  std::vector<RolloutInputs> inputs;
  inputs.reserve(n_flights);
  for (long j = 0; j < n_flights; ++j) {
    scenarios[j] = scenario_for(static_cast<int>(j % n_scenarios), first_index + j / n_scenarios);
    inputs.push_back({problem_.model, candidates[j / n_scenarios], problem_.trajectory,
                      scenarios[j], problem_.options, problem_.crazys});
  }
  std::vector<long> order;  // Flight indices, scenario-major.
  order.reserve(n_flights);
  for (long s = 0; s < n_scenarios; ++s) {
    for (long j = s; j < n_flights; j += n_scenarios) order.push_back(j);
  }
  std::vector<const RolloutInputs*> pointers(n_flights);
  for (long k = 0; k < n_flights; ++k) pointers[k] = &inputs[order[k]];
  const long width = traces != nullptr ? 1 : static_cast<long>(kBatchWidth);
  const long groups = (n_flights + width - 1) / width;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
  for (long g = 0; g < groups; ++g) {
    const long begin = g * width, count = std::min(width, n_flights - begin);
    try {
      if (traces != nullptr) {
        results[order[begin]] = fly(*pointers[begin], traces[order[begin]]);
      } else {
        RolloutResult batch[kBatchWidth];
        quadtune::fly_batch(&pointers[begin], static_cast<std::size_t>(count), batch);
        for (long k = 0; k < count; ++k) results[order[begin + k]] = batch[k];
      }
    } catch (...) {
      errors[order[begin]] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  rollouts_ += n_flights;
  return results;
}

Evaluation Evaluator::combine(const Gains& gains, const RolloutResult* flights) const {
  const int n_scenarios = static_cast<int>(problem_.scenarios.size());
  std::vector<CostTerms> per_scenario(n_scenarios);
  Evaluation e;
  e.gains = gains;
  for (int s = 0; s < n_scenarios; ++s) {
    per_scenario[s] = cost_terms(flights[s], problem_.weights);
    e.failed_flights += flights[s].status != RolloutStatus::kOk;
  }
  e.terms = aggregate(per_scenario, problem_.aggregate, problem_.cvar_alpha);
  e.cost = e.terms.total();
  return e;
}

std::vector<Evaluation> Evaluator::evaluate(const std::vector<Gains>& candidates,
                                            long first_index) {
  const std::vector<RolloutResult> flights = fly_batch(candidates, first_index);
  const std::size_t n_scenarios = problem_.scenarios.size();
  std::vector<Evaluation> out;
  out.reserve(candidates.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    out.push_back(combine(candidates[c], &flights[c * n_scenarios]));
  }
  return out;
}

}  // namespace quadtune
