#include "tuner/tune.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "core/random.h"
#include "tuner/cmaes.h"
#include "tuner/lockstep.h"

namespace quadtune {

namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// "" when a flown evaluation reproduces the logged one bit for bit; else the first difference.
std::string evaluation_difference(const Evaluation& flown, const Evaluation& logged) {
  const std::string gains = gains_difference(flown.gains, logged.gains);
  if (!gains.empty()) return "gains " + gains;
  const std::pair<const char*, double> fields[][2] = {
      {{"cost", flown.cost}, {"cost", logged.cost}},
      {{"tracking", flown.terms.tracking}, {"", logged.terms.tracking}},
      {{"heading", flown.terms.heading}, {"", logged.terms.heading}},
      {{"saturation", flown.terms.saturation}, {"", logged.terms.saturation}},
      {{"chattering", flown.terms.chattering}, {"", logged.terms.chattering}},
      {{"constraint", flown.terms.constraint}, {"", logged.terms.constraint}},
      {{"failure", flown.terms.failure}, {"", logged.terms.failure}},
      {{"nominal saturation excess", flown.nominal_excess}, {"", logged.nominal_excess}},
  };
  for (const auto& f : fields) {
    if (!same_bits(f[0].second, f[1].second)) {
      return fmt::format("{} {} where the log holds {}", f[0].first, f[0].second, f[1].second);
    }
  }
  if (flown.failed_flights != logged.failed_flights) {
    return fmt::format("{} failed flights where the log holds {}", flown.failed_flights,
                       logged.failed_flights);
  }
  return "";
}

// The first of the logged evaluations before `end` that does not fly again to what the log holds,
// as "evaluation I flown again gives ...", or "" if they all do. A request that differs from the
// log follows from an earlier row whose cost the log holds wrong (the optimiser was answered with
// it), so that row, not the request, is what to name.
std::string first_differing_row(Evaluator& evaluator, std::span<const Evaluation> replay,
                                long end) {
  constexpr long kBatch = 64;
  for (long begin = 0; begin < end; begin += kBatch) {
    std::vector<Gains> gains;
    for (long i = begin; i < std::min(end, begin + kBatch); ++i) gains.push_back(replay[i].gains);
    const std::vector<Evaluation> flown = evaluator.evaluate(gains, begin);
    for (std::size_t k = 0; k < flown.size(); ++k) {
      const long index = begin + static_cast<long>(k);
      const std::string difference = evaluation_difference(flown[k], replay[index]);
      if (!difference.empty()) {
        return fmt::format("evaluation {} flown again gives {}", index, difference);
      }
    }
  }
  return "";
}

// The refinement's seed: the run's seed mixed with this tag ("refi").
constexpr std::uint64_t kRefineStream = 0x72656669;

// The initial steps of `runs` refinement runs from `step`: run k's is 2^k times it, while that
// stays within the whole range; past that, each run halves the first one's step once more, so
// that no two runs start alike (runs of one start and algorithm with one step would fly the same
// candidates).
std::vector<double> refine_run_steps(double step, long runs) {
  std::vector<double> steps = {step};
  double up = step, down = step;
  for (long k = 1; k < runs; ++k) steps.push_back(2 * up <= 1.0 ? (up *= 2) : (down /= 2));
  return steps;
}

// An NLopt refinement of `settings.max_evaluations` in `runs` (>= 2) runs side by side from
// `start`, with refine_run_steps, each on an equal share of the budget. Each run's result, in run
// order.
std::vector<TuneOutcome::RefineRun> refine_in_lockstep(const std::string& algorithm, long runs,
                                                       const BatchObjective& objective,
                                                       const Eigen::VectorXd& start,
                                                       const Box& bounds,
                                                       const OptimizerSettings& settings) {
  const std::vector<double> steps = refine_run_steps(settings.initial_step_fraction, runs);
  std::vector<LockstepRun> lockstep;
  for (long k = 0; k < runs; ++k) {
    OptimizerSettings run = settings;
    run.max_evaluations = settings.max_evaluations / runs + (k < settings.max_evaluations % runs);
    run.initial_step_fraction = steps[k];
    // A stream of its own for each run after the first, for the algorithms that draw.
    if (k > 0)
      run.seed = derive_seed({settings.seed, kRefineStream, static_cast<std::uint64_t>(k)});
    lockstep.push_back({make_optimizer(algorithm), start, run});
  }
  std::vector<OptimizerResult> results =
      minimize_in_lockstep(objective, bounds, std::move(lockstep), settings.stop_requested);
  std::vector<TuneOutcome::RefineRun> out;
  for (long k = 0; k < runs; ++k) out.push_back({steps[k], std::move(results[k])});
  return out;
}

// The refinement as one result: the best run's point, cost and stop reason (the first run's on a
// tie; a stop request if any run was stopped by one), every run's evaluations, and each run's
// detail.
OptimizerResult combined(const std::vector<TuneOutcome::RefineRun>& runs) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < runs.size(); ++k) {
    if (runs[k].result.best_cost < runs[best].result.best_cost) best = k;
  }
  OptimizerResult result = runs[best].result;
  for (const TuneOutcome::RefineRun& run : runs) {
    if (run.result.stop_reason == StopReason::kStopRequested) {
      result.stop_reason = StopReason::kStopRequested;
    }
  }
  result.evaluations = 0;
  result.detail = fmt::format("{} runs side by side, the best run {}", runs.size(), best + 1);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    result.evaluations += runs[k].result.evaluations;
    const std::string& detail = runs[k].result.detail;
    result.detail += fmt::format("; run {} (step {}): {}, {} evaluations{}{}", k + 1,
                                 runs[k].step_fraction, to_string(runs[k].result.stop_reason),
                                 runs[k].result.evaluations, detail.empty() ? "" : ", ", detail);
  }
  return result;
}

constexpr const char* kReplayAdvice =
    "the history was written by other code or with other options, so the run cannot be resumed "
    "exactly";

}  // namespace

std::string gains_difference(const Gains& requested, const Gains& logged) {
  if (requested.controller != logged.controller) {
    return fmt::format("the {} controller where the log holds the {} controller",
                       to_string(requested.controller), to_string(logged.controller));
  }
  const std::vector<double> r = gain_values(requested), l = gain_values(logged);
  const std::vector<std::string_view> names = gain_names(requested.controller);
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!same_bits(r[i], l[i])) {
      return fmt::format("{} = {} where the log holds {}", names[i], r[i], l[i]);
    }
  }
  return "";
}

TuneOutcome run_tune(Evaluator& evaluator, const SearchSpace& space, const TuneSettings& settings,
                     TuneObserver& observer) {
  const long scenarios = static_cast<long>(evaluator.problem().scenarios.size());
  if (settings.refine_runs < 1) {
    throw std::invalid_argument(
        fmt::format("refine_runs = {}: must be >= 1", settings.refine_runs));
  }
  const long polish_budget =
      settings.polish
          ? static_cast<long>(std::floor(settings.polish_share * settings.budget_rollouts))
          : 0;
  const long refine_budget =
      settings.refine_algorithm.empty()
          ? 0
          : static_cast<long>(std::floor(settings.refine_share * settings.budget_rollouts));
  const long search_evaluations =
      (settings.budget_rollouts - polish_budget - refine_budget) / scenarios;
  if (search_evaluations < 1) {
    throw std::invalid_argument(fmt::format(
        "budget {} rollouts is less than one evaluation ({} scenarios{})", settings.budget_rollouts,
        scenarios,
        settings.polish || refine_budget > 0 ? " after the refine and polish shares" : ""));
  }
  CmaesOptions cmaes_options;
  cmaes_options.population_size = settings.population;
  std::unique_ptr<Optimizer> optimizer = settings.algorithm == "cmaes"
                                             ? std::make_unique<CmaesOptimizer>(cmaes_options)
                                             : make_optimizer(settings.algorithm);
  const std::span<const Evaluation> replay = settings.replay;
  const long replay_size = static_cast<long>(replay.size());

  // The log must come from this simulator: its last evaluation, flown again, gives its cost.
  if (replay_size > 0) {
    const Evaluation& last = replay.back();
    const Evaluation again = evaluator.evaluate({last.gains}, replay_size - 1).front();
    const std::string difference = evaluation_difference(again, last);
    if (!difference.empty()) {
      throw ReplayMismatch(fmt::format("evaluation {} flown again gives {}: {}", replay_size - 1,
                                       difference, kReplayAdvice));
    }
  }

  TuneOutcome outcome;
  outcome.best = unevaluated();
  long next_index = 0;
  // What the optimiser is answered: the global search, the cost without the nominal saturation
  // budget; the refinement, the cost.
  bool price_nominal_budget = false;
  auto answer = [&](const Evaluation& e) {
    return price_nominal_budget ? e.cost : e.terms.total();
  };
  double search_best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd search_best_point;
  auto record = [&](long index, const Evaluation& e, const Eigen::VectorXd& point) {
    observer.on_evaluation(index, e.gains, e);
    if (e.cost < outcome.best.cost) {
      outcome.best = e;
      outcome.best_point = point;
    }
    if (!price_nominal_budget && answer(e) < search_best) {
      search_best = answer(e);
      search_best_point = point;
    }
  };

  const BatchObjective objective = [&](const std::vector<Eigen::VectorXd>& points,
                                       std::vector<double>& costs) {
    const long n = static_cast<long>(points.size());
    std::vector<Gains> gains;
    gains.reserve(points.size());
    for (const Eigen::VectorXd& u : points) gains.push_back(space.to_gains(u));
    // The head of the batch that the log answers, then the rest flown.
    long logged = 0;
    while (logged < n && next_index + logged < replay_size) {
      const long index = next_index + logged;
      const std::string difference = gains_difference(gains[logged], replay[index].gains);
      // The global search is answered the terms, not the cost, so a logged cost that is not
      // theirs would go unnoticed: flying the log again up to this row names the row.
      const Evaluation& row = replay[index];
      if (difference.empty() && !same_bits(row.cost, row.terms.total() + row.nominal_excess)) {
        std::string flown_again = first_differing_row(evaluator, replay, index + 1);
        if (flown_again.empty()) {
          flown_again =
              fmt::format("evaluation {} holds cost {}, not the sum of its terms", index, row.cost);
        }
        throw ReplayMismatch(fmt::format("{}: {}", flown_again, kReplayAdvice));
      }
      if (!difference.empty()) {
        std::string row = first_differing_row(evaluator, replay, index);
        if (row.empty()) row = fmt::format("evaluation {} asks for {}", index, difference);
        throw ReplayMismatch(fmt::format("{}: {}", row, kReplayAdvice));
      }
      ++logged;
    }
    std::vector<Evaluation> flown;
    if (logged < n) {
      flown = evaluator.evaluate({gains.begin() + logged, gains.end()}, next_index + logged);
    }
    outcome.replayed += logged;
    for (long i = 0; i < n; ++i) {
      const Evaluation& e = i < logged ? replay[next_index] : flown[i - logged];
      costs[i] = answer(e);
      record(next_index++, e, points[i]);
    }
    observer.on_progress(next_index, outcome.best);
  };

  OptimizerSettings os;
  os.max_evaluations = search_evaluations;
  os.seed = settings.seed;
  os.initial_step_fraction = settings.initial_step_fraction;
  bool stopped = false;
  auto stop_requested = [&] {
    stopped = stopped || (settings.stop_requested && settings.stop_requested());
    return stopped;
  };
  os.stop_requested = stop_requested;
  outcome.search = optimizer->minimize(objective, space.start_coordinates(), space.unit_box(), os);
  const long refine_evaluations =
      std::min(refine_budget, settings.budget_rollouts - polish_budget - next_index * scenarios) /
      scenarios;
  if (refine_evaluations >= 1 && !stopped && std::isfinite(search_best)) {
    price_nominal_budget = true;
    OptimizerSettings rs = os;
    rs.max_evaluations = refine_evaluations;
    const bool cmaes_refine = settings.refine_algorithm == "cmaes";
    rs.initial_step_fraction = settings.refine_step_fraction > 0.0 ? settings.refine_step_fraction
                               : cmaes_refine                      ? kCmaesRefineStep
                                                                   : os.initial_step_fraction;
    // A CMA-ES refinement gets a stream of its own, so that its first samples are not the
    // search's first generation's.
    if (cmaes_refine) rs.seed = derive_seed({settings.seed, kRefineStream});
    // No IPOP restarts: a restart starts from a random point of the whole box, which is not a
    // refinement of the search's best; a run that converges ends the refinement instead.
    CmaesOptions refine_options = cmaes_options;
    refine_options.max_restarts = 0;
    const std::unique_ptr<Optimizer> refiner =
        cmaes_refine ? std::make_unique<CmaesOptimizer>(refine_options)
                     : make_optimizer(settings.refine_algorithm);
    outcome.refine_step_fraction = rs.initial_step_fraction;
    // Never more runs than evaluations: each run flies at least one.
    const long runs = std::min<long>(settings.refine_runs, refine_evaluations);
    if (cmaes_refine || runs == 1) {
      outcome.refine = refiner->minimize(objective, search_best_point, space.unit_box(), rs);
    } else {
      outcome.refine_runs = refine_in_lockstep(settings.refine_algorithm, runs, objective,
                                               search_best_point, space.unit_box(), rs);
      outcome.refine = combined(outcome.refine_runs);
    }
  }
  // Every search evaluation flies every scenario, replayed ones counted as the original run flew
  // them: the same count whether or not the run was resumed.
  const long search_rollouts = next_index * scenarios;

  long polish_rollouts = 0;
  if (settings.polish && !stopped && std::isfinite(outcome.best.cost)) {
    PolishSettings ps = settings.polish_settings;
    ps.max_rollouts = settings.budget_rollouts - search_rollouts;
    std::string mismatch;
    ps.stop_requested = [&] { return !mismatch.empty() || stop_requested(); };
    // Progress and checkpoints go on through the polish, batch by batch, as in the search.
    ps.on_progress = [&](long evaluations, const Evaluation& best) {
      observer.on_progress(evaluations, best);
    };
    const EvaluationRecorder recorder = [&](long index, const Evaluation& e) {
      if (index < replay_size && mismatch.empty()) {
        const std::string difference = evaluation_difference(e, replay[index]);
        if (!difference.empty()) {
          mismatch =
              fmt::format("polish evaluation {} gives {}: {}", index, difference, kReplayAdvice);
        }
      }
      observer.on_evaluation(index, e.gains, e);
    };
    outcome.polish = quadtune::polish(evaluator, space, outcome.best_point, outcome.best,
                                      next_index, ps, recorder);
    if (!mismatch.empty()) throw ReplayMismatch(mismatch);
    polish_rollouts = outcome.polish->rollouts;
    next_index += outcome.polish->rollouts / scenarios;
    if (outcome.polish->improved) {
      outcome.best = outcome.polish->best;
      outcome.best_point = outcome.polish->best_point;
    }
    observer.on_progress(next_index, outcome.best);
  }
  if (!stopped && replay_size > next_index) {
    throw ReplayMismatch(fmt::format("the log holds {} evaluations but the run ends after {}: {}",
                                     replay_size, next_index, kReplayAdvice));
  }
  outcome.evaluations = next_index;
  outcome.rollouts = search_rollouts + polish_rollouts;
  outcome.stopped_early = stopped;
  return outcome;
}

}  // namespace quadtune
