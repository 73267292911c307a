#include "tuner/nlopt_optimizer.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <exception>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlopt.h>

#include "core/random.h"

namespace quadtune {

namespace {

constexpr std::uint64_t kNloptStream = 0x6e6c6f7074ULL;  // "nlopt"

struct Algorithm {
  const char* name;
  nlopt_algorithm id;
};

constexpr Algorithm kAlgorithms[] = {
    {"bobyqa", NLOPT_LN_BOBYQA},     {"cobyla", NLOPT_LN_COBYLA},
    {"sbplx", NLOPT_LN_SBPLX},       {"neldermead", NLOPT_LN_NELDERMEAD},
    {"praxis", NLOPT_LN_PRAXIS},     {"crs2", NLOPT_GN_CRS2_LM},
    {"isres", NLOPT_GN_ISRES},       {"esch", NLOPT_GN_ESCH},
    {"direct-l", NLOPT_GN_DIRECT_L}, {"mlsl", NLOPT_G_MLSL_LDS},
};
constexpr const char* kLocalAlgorithms[] = {"bobyqa", "cobyla", "sbplx", "neldermead", "praxis"};

std::optional<nlopt_algorithm> find_algorithm(const std::string& name) {
  for (const Algorithm& a : kAlgorithms) {
    if (name == a.name) return a.id;
  }
  return std::nullopt;
}

using NloptHandle = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, decltype(&nlopt_destroy)>;

NloptHandle create(nlopt_algorithm algorithm, unsigned n) {
  NloptHandle handle(nlopt_create(algorithm, n), &nlopt_destroy);
  if (!handle) throw std::bad_alloc();
  return handle;
}

// Setters fail only for arguments the checks before them rule out, or out of memory.
void check(nlopt_result result, const char* what) {
  if (result == NLOPT_OUT_OF_MEMORY) throw std::bad_alloc();
  if (result < 0) {
    throw std::invalid_argument(
        fmt::format("NLopt rejected {}: {}", what, nlopt_result_to_string(result)));
  }
}

// Why NLopt's algorithm ended, in words rather than NLopt's enum; "" for a stop this wrapper
// forced (the budget, a stop request, a non-finite proposal), which the stop reason and the rest
// of the detail say.
std::string ending_in_words(nlopt_result result) {
  switch (result) {
    case NLOPT_SUCCESS:
      return "the algorithm's own convergence test passed";
    case NLOPT_STOPVAL_REACHED:
      return "the target cost reached";
    case NLOPT_FTOL_REACHED:
      return "the cost changed by less than its relative tolerance";
    case NLOPT_XTOL_REACHED:
      return "the steps became shorter than their relative tolerance";
    case NLOPT_MAXEVAL_REACHED:
      return "the evaluations it was given counted";
    case NLOPT_MAXTIME_REACHED:
      return "out of time";
    case NLOPT_ROUNDOFF_LIMITED:
      return "rounding errors kept it from going further";
    case NLOPT_FORCED_STOP:
      return "";
    default:
      return fmt::format("the algorithm failed ({})", nlopt_result_to_string(result));
  }
}

void set_tolerances(nlopt_opt opt, double ftol_rel, double xtol_rel) {
  check(nlopt_set_ftol_rel(opt, ftol_rel), "ftol_rel");
  check(nlopt_set_xtol_rel(opt, xtol_rel), "xtol_rel");
}

// What the C callback needs; lives on minimize()'s stack for one nlopt_optimize call.
struct Run {
  nlopt_opt opt;
  EvaluationLedger& ledger;
  const Box& bounds;
  std::exception_ptr error;
  std::optional<StopReason> stopped_by_wrapper;
  bool non_finite_proposal = false;
  long clamped = 0;
  std::vector<Eigen::VectorXd> batch;
  std::vector<double> costs;
};

double objective_callback(unsigned n, const double* x, double* /*grad: derivative-free*/,
                          void* data) {
  Run& run = *static_cast<Run*>(data);
  // NLopt may call once more before it notices a forced stop; never evaluate then.
  if (run.error || run.stopped_by_wrapper || run.non_finite_proposal) {
    nlopt_force_stop(run.opt);
    return HUGE_VAL;
  }
  try {
    if (const auto reason = run.ledger.should_stop()) {
      run.stopped_by_wrapper = reason;
      nlopt_force_stop(run.opt);
      return HUGE_VAL;
    }
    const Eigen::Map<const Eigen::VectorXd> proposed(x, static_cast<Eigen::Index>(n));
    if (!proposed.allFinite()) {
      // PRAXIS can break down into NaN near the bounds (whose +inf it is fed): the algorithm
      // can go no further, and a NaN has no place in the box to clamp to.
      run.non_finite_proposal = true;
      nlopt_force_stop(run.opt);
      return HUGE_VAL;
    }
    Eigen::VectorXd& point = run.batch.front();
    point = proposed.cwiseMax(run.bounds.lower).cwiseMin(run.bounds.upper);
    if (point != proposed) ++run.clamped;
    run.ledger.evaluate(run.batch, run.costs);
    // Stop at once rather than at NLopt's next check, so that no call is wasted.
    if (run.ledger.target_reached() || run.ledger.remaining() <= 0) nlopt_force_stop(run.opt);
    const double cost = run.costs.front();
    return std::isnan(cost) ? HUGE_VAL : cost;
  } catch (...) {
    // An exception must not cross NLopt's C frames.
    run.error = std::current_exception();
    nlopt_force_stop(run.opt);
    return HUGE_VAL;
  }
}

}  // namespace

void NloptOptions::validate() const {
  if (std::find(std::begin(kLocalAlgorithms), std::end(kLocalAlgorithms), local_algorithm) ==
      std::end(kLocalAlgorithms)) {
    throw std::invalid_argument(fmt::format("local_algorithm = '{}': must be one of {}",
                                            local_algorithm, fmt::join(kLocalAlgorithms, ", ")));
  }
  const std::pair<const char*, double> tolerances[] = {{"local_relative_ftol", local_relative_ftol},
                                                       {"local_relative_xtol", local_relative_xtol},
                                                       {"relative_ftol", relative_ftol},
                                                       {"relative_xtol", relative_xtol}};
  for (const auto& [field, value] : tolerances) {
    if (!std::isfinite(value) || value < 0.0) {
      throw std::invalid_argument(fmt::format("{} = {}: must be finite and >= 0", field, value));
    }
  }
}

NloptOptimizer::NloptOptimizer(std::string name, NloptOptions options)
    : name_(std::move(name)), options_(std::move(options)) {
  if (!find_algorithm(name_)) {
    throw std::invalid_argument(fmt::format("unknown NLopt optimizer '{}'; known: {}", name_,
                                            fmt::join(nlopt_optimizer_names(), ", ")));
  }
  options_.validate();
}

OptimizerResult NloptOptimizer::minimize(const BatchObjective& objective,
                                         const Eigen::VectorXd& start, const Box& bounds,
                                         const OptimizerSettings& settings) {
  validate_problem(start, bounds, settings);
  const auto n = static_cast<unsigned>(bounds.dimension());
  const nlopt_algorithm algorithm = *find_algorithm(name_);
  EvaluationLedger ledger(objective, bounds, settings, start);

  const Eigen::VectorXd step = settings.initial_step_fraction * (bounds.upper - bounds.lower);
  NloptHandle opt = create(algorithm, n);
  check(nlopt_set_lower_bounds(opt.get(), bounds.lower.data()), "lower bounds");
  check(nlopt_set_upper_bounds(opt.get(), bounds.upper.data()), "upper bounds");
  if (std::isfinite(settings.target_value)) {
    check(nlopt_set_stopval(opt.get(), settings.target_value), "stopval");
  }
  check(nlopt_set_initial_step(opt.get(), step.data()), "initial step");
  set_tolerances(opt.get(), options_.relative_ftol, options_.relative_xtol);
  if (options_.population > 0)
    check(nlopt_set_population(opt.get(), options_.population), "population");
  if (algorithm == NLOPT_G_MLSL_LDS) {
    NloptHandle local = create(*find_algorithm(options_.local_algorithm), n);
    set_tolerances(local.get(), options_.local_relative_ftol, options_.local_relative_xtol);
    check(nlopt_set_initial_step(local.get(), step.data()), "local initial step");
    check(nlopt_set_local_optimizer(opt.get(), local.get()), "local optimizer");  // Copies it.
  }

  Run run{opt.get(), ledger, bounds, nullptr, std::nullopt, false, 0, {start}, {}};
  check(nlopt_set_min_objective(opt.get(), &objective_callback, &run), "objective");

  // NLopt counts toward maxeval every point its algorithm asks for, also those its bound wrapper
  // answers with +inf without calling us (PRAXIS's proposals outside the box), so it can report
  // MAXEVAL_REACHED with part of our budget unspent. Then it starts again from the best point
  // with what is left, until the budget is used or the algorithm stops for a reason of its own.
  std::vector<double> x(start.data(), start.data() + start.size());
  nlopt_result result = NLOPT_FAILURE;
  int restarts = 0;
  long unevaluated = 0;  // Points NLopt counted that never reached the objective.
  bool restart_evaluated_nothing = false;
  for (;;) {
    const long before = ledger.evaluations();
    check(
        nlopt_set_maxeval(opt.get(), static_cast<int>(std::min<long>(ledger.remaining(), INT_MAX))),
        "maxeval");
    // Restart 0 keeps the run's own stream; restart k a stream of its own.
    nlopt_srand(static_cast<unsigned long>(
        restarts == 0
            ? derive_seed({settings.seed, kNloptStream})
            : derive_seed({settings.seed, kNloptStream, static_cast<std::uint64_t>(restarts)})));
    double nlopt_best = HUGE_VAL;
    result = nlopt_optimize(opt.get(), x.data(), &nlopt_best);
    if (run.error) std::rethrow_exception(run.error);
    const long evaluated = ledger.evaluations() - before;
    unevaluated += std::max(0L, static_cast<long>(nlopt_get_numevals(opt.get())) - evaluated);
    if (result != NLOPT_MAXEVAL_REACHED || ledger.remaining() <= 0 || run.stopped_by_wrapper ||
        run.non_finite_proposal || ledger.target_reached()) {
      break;
    }
    if (restarts > 0 && evaluated == 0) {
      restart_evaluated_nothing = true;
      break;
    }
    ++restarts;
    x.assign(ledger.best_point().data(), ledger.best_point().data() + ledger.best_point().size());
  }

  // The budget's end is the stop reason's to say; MAXEVAL_REACHED then only repeats it.
  std::vector<std::string> parts;
  const bool budget_used = ledger.remaining() <= 0 && result == NLOPT_MAXEVAL_REACHED;
  if (const std::string words = ending_in_words(result); !words.empty() && !budget_used) {
    parts.push_back(words);
  }
  if (run.clamped > 0)
    parts.push_back(fmt::format("{} points clamped into the bounds", run.clamped));
  if (run.non_finite_proposal) parts.push_back("stopped on a non-finite proposal");
  if (unevaluated > 0) {
    parts.push_back(fmt::format(
        "{} proposals outside the bounds counted by NLopt but not evaluated", unevaluated));
  }
  if (restarts > 0) {
    parts.push_back(fmt::format("restarted {} time{} from the best point with the budget left",
                                restarts, restarts > 1 ? "s" : ""));
  }
  if (restart_evaluated_nothing) {
    parts.push_back(fmt::format(
        "stopped: the last restart proposed only points outside the bounds ({} of the budget "
        "unused)",
        ledger.remaining()));
  }
  const std::string detail = fmt::format("{}", fmt::join(parts, ", "));
  if (ledger.target_reached()) return ledger.result(StopReason::kTarget, detail);
  if (run.stopped_by_wrapper == StopReason::kStopRequested) {
    return ledger.result(StopReason::kStopRequested, detail);
  }
  if (run.non_finite_proposal) return ledger.result(StopReason::kConverged, detail);
  if (ledger.remaining() <= 0) return ledger.result(StopReason::kBudget, detail);
  if (result == NLOPT_INVALID_ARGS) {
    throw std::invalid_argument(fmt::format("NLopt {} rejected the problem: {}", name_, detail));
  }
  if (result == NLOPT_OUT_OF_MEMORY) throw std::bad_alloc();
  return ledger.result(StopReason::kConverged, detail);
}

std::vector<std::string> nlopt_optimizer_names() {
  std::vector<std::string> names;
  for (const Algorithm& a : kAlgorithms) names.emplace_back(a.name);
  return names;
}

}  // namespace quadtune
