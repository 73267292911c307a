#include "apps/quadtune/pareto_job.h"

#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/cost_options.h"
#include "io/scenario_options.h"
#include "sweep/sweep_grid.h"
#include "io/usage_error.h"

namespace quadtune {

namespace {

constexpr long kMaxBudget = 1000000000;
constexpr long kDefaultBudget = 16000;  // Rollouts: the default tune's.

// "" for one positive finite number or a comma list of them; else what is allowed.
std::string reference_problem(const std::string& text) {
  constexpr const char* kAllowed =
      "must be a number > 0 (every objective) or a comma list of one per objective, in each "
      "objective's scales";
  std::stringstream in(text);
  bool any = false;
  for (std::string entry; std::getline(in, entry, ',');) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(entry, &used);
    } catch (const std::exception&) {
      return kAllowed;
    }
    if (used != entry.size() || !std::isfinite(v) || v <= 0.0) return kAllowed;
    any = true;
  }
  return any && text.back() != ',' ? "" : kAllowed;
}

}  // namespace

po::options_description pareto_cli_options() { return run_cli_options("pareto", "runs/pareto"); }

po::options_description pareto_output_options() {
  po::options_description d("Outputs");
  d.add_options()("plot", switch_value(true),
                  "draw front.png (with /usr/bin/python3 and matplotlib; skipped without them)");
  return d;
}

po::options_description pareto_search_options() {
  const auto objectives_check = [](const std::string& token, std::string&) {
    return objective_list_problem(token);
  };
  const auto reference_check = [](const std::string& token, std::string&) {
    return reference_problem(token);
  };
  const MooSettings m;
  po::options_description d("Trade-off search");
  // clang-format off
  d.add_options()
    ("algo", one_of(moo_algorithm_names())->default_value(m.algorithm),
     "pagmo2's nsga2 (NSGA-II), moead (MOEA/D, Tchebycheff) or nspso (non-dominated sorting "
     "PSO); or weighted-cmaes, a family of 2 x objectives CMA-ES tunes of weighted sums")
    ("objectives", text(objectives_check)->default_value(kDefaultObjectives),
     "comma list of at least two of tracking, heading, saturation, chattering, worst-tracking, "
     "cvar-tracking")
    ("population", integer(2, 4096)->default_value(40),
     "individuals per generation (nsga2: a multiple of 4)")
    ("generations", integer(0, 1000000)->default_value(0),
     "generations after the initial population (0: as many as --budget allows)")
    ("budget", integer(1L, kMaxBudget)->default_value(kDefaultBudget),
     "rollouts in all, initial population included (an evaluation flies every training plant); "
     "ignored with --generations")
    ("hv-reference", text(reference_check)->default_value(fmt::format("{}", kDefaultReferenceScales)),
     "hypervolume reference point in each objective's scales (the cost's: 0.08 m, 0.05 rad, 0.15, "
     "2e4 rad/s^2), one number or one per objective")
    ("mark", text(),
     "gain sets to fly on the training plants and mark in summary.json and front.png beside the "
     "published set: public sets by name and LABEL=FILE.ini, comma-separated");
  // clang-format on
  return d;
}

po::options_description pareto_configurable_options() {
  po::options_description d;
  d.add(pareto_search_options())
      .add(pareto_output_options())
      .add(gain_space_options())
      .add(scenario_set_options(kDefaultTrainingPlants))
      .add(cost_options())
      .add(flight_options());
  return d;
}

po::variables_map read_pareto_arguments(const std::vector<std::string>& args) {
  po::options_description cli_all;
  cli_all.add(pareto_cli_options()).add(tune_hidden_options());
  return parse_arguments(args, cli_all, pareto_configurable_options());
}

ParetoJob read_pareto_job(const po::variables_map& vm) {
  auto require = [](bool ok, const std::string& message) {
    if (!ok) throw UsageError(message);
  };
  ParetoJob job;
  job.base = read_gain_job(vm);
  MooSettings& m = job.search;
  m.algorithm = vm["algo"].as<std::string>();
  m.seed = job.base.settings.seed;
  m.population = vm["population"].as<int>();
  const std::string population_rule = population_problem(m.algorithm, m.population);
  require(population_rule.empty(),
          fmt::format("option 'population' = {}: {}", m.population, population_rule));
  const std::string list = vm["objectives"].as<std::string>();
  try {
    job.objectives = parse_objectives(list);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("option 'objectives' = {}: {}", quote(list), e.what()));
  }
  const int n_objectives = static_cast<int>(job.objectives.size());
  require(m.algorithm != "moead" || m.population >= n_objectives,
          fmt::format("option 'population' = {}: must be at least the number of objectives ({}) "
                      "for moead",
                      m.population, n_objectives));

  const long scenarios = job.base.scenario_count;
  const int generations = vm["generations"].as<int>();
  if (generations > 0) {
    m.generations = generations;
    job.budget_rollouts = planned_evaluations(m) * scenarios;
  } else {
    job.budget_rollouts = vm["budget"].as<long>();
    const long evaluations = job.budget_rollouts / scenarios;
    require(evaluations >= m.population,
            fmt::format("option 'budget' = {}: less than the initial population ({} evaluations "
                        "of {} training plant(s)); must be at least {}",
                        job.budget_rollouts, m.population, scenarios, m.population * scenarios));
    m.generations = static_cast<int>(evaluations / m.population - 1);
  }

  if (vm.count("mark")) {
    const SweepAxis marks = parse_gain_set_list(vm["mark"].as<std::string>(), "mark");
    job.mark_labels = marks.labels;
    job.mark_gains = marks.gain_sets;
  }

  const std::string reference = vm["hv-reference"].as<std::string>();
  std::stringstream in(reference);
  for (std::string entry; std::getline(in, entry, ',');) job.reference.push_back(std::stod(entry));
  if (job.reference.size() == 1) job.reference.assign(job.objectives.size(), job.reference[0]);
  require(job.reference.size() == job.objectives.size(),
          fmt::format("option 'hv-reference' = {}: {} numbers for {} objectives; must be one "
                      "number or one per objective ({})",
                      quote(reference), job.reference.size(), job.objectives.size(), list));
  return job;
}

}  // namespace quadtune
