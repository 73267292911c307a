// quadtune optbench: evaluations an optimiser needs to reach a target on a benchmark function,
// to set it beside the published behaviour of reference implementations.
#include <iostream>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "apps/quadtune/commands.h"
#include "io/json.h"
#include "io/option_parsing.h"
#include "io/usage_error.h"
#include "tuner/optbench.h"

namespace quadtune {

namespace {

// Beyond these a benchmark is no longer a quick check: CMA-ES keeps a dim x dim covariance.
constexpr int kMaxDimension = 1000;
constexpr int kMaxSeeds = 10000;
constexpr long kMaxEvaluations = 1000000000;

// The names --function takes.
const std::vector<std::string>& function_names() {
  static const std::vector<std::string> names = {"sphere", "ellipsoid", "rosenbrock", "rastrigin"};
  return names;
}

// The benchmark's options, which a config file may give too.
po::options_description optbench_options() {
  po::options_description options("Benchmark");
  // clang-format off
  options.add_options()
    ("function", one_of(function_names())->default_value("sphere"),
     "sphere, ellipsoid, rosenbrock or rastrigin")
    ("dim", integer(1, kMaxDimension)->default_value(10), "dimension")
    ("seeds", integer(1, kMaxSeeds)->default_value(11), "independent runs")
    ("target", number()->default_value(1e-10), "stop when f <= target")
    ("algo", one_of(optimizer_names())->default_value("cmaes"), "optimiser")
    ("max-evaluations", integer(0L, kMaxEvaluations)->default_value(0L),
     "budget per run (0: 10^4 dim)")
    ("seed", unsigned_text()->default_value("0"), "seed of the first run");
  // clang-format on
  return options;
}

// The benchmark `vm` describes, checked; throws UsageError naming the option at fault.
OptbenchConfig read_optbench_config(const po::variables_map& vm) {
  OptbenchConfig config;
  const std::string function = vm["function"].as<std::string>();
  try {
    config.function = test_function_from_name(function);
  } catch (const std::invalid_argument&) {
    throw UsageError(fmt::format("option 'function' = {}: must be one of {}", quote(function),
                                 fmt::join(function_names(), ", ")));
  }
  config.dimension = vm["dim"].as<int>();
  config.seeds = vm["seeds"].as<int>();
  config.target = vm["target"].as<double>();
  config.algorithm = vm["algo"].as<std::string>();
  config.max_evaluations = vm["max-evaluations"].as<long>();
  config.base_seed = parse_unsigned(vm["seed"].as<std::string>(), "seed");
  const int minimum_dimension = config.function == TestFunction::kRosenbrock ? 2 : 1;
  if (config.dimension < minimum_dimension || config.dimension > kMaxDimension) {
    throw UsageError(fmt::format("option 'dim' = {}: must be an integer in [{}, {}] for {}",
                                 config.dimension, minimum_dimension, kMaxDimension, function));
  }
  if (config.max_evaluations < 0 || config.max_evaluations > kMaxEvaluations) {
    throw UsageError(fmt::format("option 'max-evaluations' = {}: must be an integer in [0, {}]",
                                 config.max_evaluations, kMaxEvaluations));
  }
  try {
    config.validate();
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("option {}", e.what()));
  }
  return config;
}

// The benchmark and its summary as one JSON object (--json).
std::string optbench_json(const OptbenchConfig& config, const OptbenchResult& r) {
  JsonObject json;
  json.add("function", to_string(config.function))
      .add("dimension", config.dimension)
      .add("algorithm", config.algorithm)
      .add("target", config.target)
      .add("seeds", config.seeds)
      .add("budget", config.budget())
      .add("median_evaluations", r.median_evaluations)
      .add("min_evaluations", r.min_evaluations)
      .add("max_evaluations", r.max_evaluations)
      .add("success_rate", r.success_rate);
  return json.str();
}

// The benchmark, a line per run and the summary, as a table.
void print_optbench_table(std::ostream& out, const OptbenchConfig& config,
                          const OptbenchResult& r) {
  fmt::print(out, "{} on {}-D {}, target {:g}, {} seeds, budget {} evaluations per run\n",
             config.algorithm, config.dimension, to_string(config.function), config.target,
             config.seeds, config.budget());
  for (const OptbenchRun& run : r.runs) {
    fmt::print(out, "  seed {:>4}  {:<7}  {:>8} evaluations  best {:.3e}  ({})\n", run.seed,
               run.success ? "reached" : "missed", run.evaluations, run.best_cost, run.stop);
  }
  fmt::print(out, "evaluations to target: median {}, min {}, max {}; success rate {:.0f} %\n",
             r.median_evaluations, r.min_evaluations, r.max_evaluations, 100.0 * r.success_rate);
}

}  // namespace

int optbench_command(const CommandContext& context) {
  po::options_description cli("optbench");
  // clang-format off
  cli.add_options()
    ("help,h", "show this help")
    ("config", text_list(), "INI file with any benchmark option")
    ("json", "print one JSON object instead of a table");
  // clang-format on
  const po::options_description options = optbench_options();
  const po::variables_map vm = parse_arguments(context.args, cli, options);
  if (vm.count("help")) {
    *context.out << "usage: quadtune optbench [options]\n\n"
                    "Runs an optimiser from --seeds starts on a benchmark function in [-5, 5]^dim\n"
                    "and reports the evaluations it needed to reach the target.\n\n"
                 << cli << '\n'
                 << options << '\n';
    return 0;
  }
  const OptbenchConfig config = read_optbench_config(vm);
  const OptbenchResult r = run_optbench(config);
  if (vm.count("json")) {
    *context.out << optbench_json(config, r) << '\n';
  } else {
    print_optbench_table(*context.out, config, r);
  }
  return 0;
}

}  // namespace quadtune
