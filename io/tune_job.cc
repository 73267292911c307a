#include "io/tune_job.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/cost_options.h"
#include "io/scenario_options.h"
#include "io/tune_preset.h"
#include "io/usage_error.h"

namespace quadtune {

namespace {

// The local searches a refinement may use (NLopt's derivative-free local algorithms, or a
// CMA-ES with a small step, whose batches keep many workers busy), or none.
std::vector<std::string> refine_names() {
  return {"sbplx", "bobyqa", "neldermead", "cobyla", "praxis", "cmaes", "none"};
}

constexpr long kMaxBudget = 1000000000;  // Rollouts; keeps every count within an int.

bool parse_bound(const std::string& text, double& value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return !text.empty() && ec == std::errc() && ptr == end && std::isfinite(value);
}

// "NAME=LOWER:UPPER" with NAME a gain and 0 < LOWER < UPPER, both finite.
std::string bound_problem(const std::string& entry) {
  constexpr const char* kForm = "must be NAME=LOWER:UPPER with NAME a gain and 0 < LOWER < UPPER";
  const auto eq = entry.find('=');
  const auto colon = entry.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos) {
    return fmt::format("{}, e.g. kd=0.5:20", kForm);
  }
  const std::string name = entry.substr(0, eq);
  const ExtraGainSpec* extra = find_extra_gain(name);
  if (gain_index(name) < 0 && extra == nullptr) {
    return fmt::format(
        "{}: '{}' is not a gain (kp, kd, k1..k4, lambda1..lambda4, b1..b4, or a controller's own)",
        kForm, name);
  }
  double lo = 0.0, hi = 0.0;
  if (!parse_bound(entry.substr(eq + 1, colon - eq - 1), lo) ||
      !parse_bound(entry.substr(colon + 1), hi)) {
    return fmt::format("{}: LOWER and UPPER must be finite numbers", kForm);
  }
  // An offset (the sigmoid's p) is searched linearly and may be of either sign.
  const bool offset = extra != nullptr && !extra->log_scaled;
  if (!((lo > 0.0 || offset) && lo < hi)) {
    return offset ? fmt::format("{}: {} is an offset, LOWER < UPPER of either sign", kForm, name)
                  : kForm;
  }
  return "";
}

// "" for 'all' or a comma list of gains; else what is wrong, naming the first entry that is not
// a gain and the gain nearest to it.
std::string free_problem(const std::string& list) {
  constexpr const char* kAllowed =
      "must be 'all' or a comma list of gains (kp, kd, k1..k4, lambda1..lambda4, b1..b4)";
  if (list == "all") return "";
  po::options_description gains;
  for (const std::string_view name : gain_names())
    gains.add_options()(std::string(name).c_str(), "");
  std::stringstream in(list);
  bool any = false;
  for (std::string entry; std::getline(in, entry, ',');) {
    if (entry.empty()) return fmt::format("an entry is empty; {}", kAllowed);
    if (gain_index(entry) < 0 && find_extra_gain(entry) == nullptr) {
      const std::string nearest = nearest_option(entry, gains);
      return fmt::format("entry '{}' is not a gain{}; {}", entry,
                         nearest.empty() ? "" : fmt::format(" (did you mean '{}'?)", nearest),
                         kAllowed);
    }
    any = true;
  }
  return any ? "" : kAllowed;
}

// Throws UsageError(message) unless `ok`.
void require(bool ok, const std::string& message) {
  if (!ok) throw UsageError(message);
}

// --out, --threads and the test options, into `job`.
void read_run_options(const po::variables_map& vm, TuneJob& job) {
  job.out = vm["out"].as<std::string>();
  require(!job.out.empty(), "option 'out' = '': must be a folder name");
  while (job.out.size() > 1 && job.out.back() == '/') job.out.pop_back();
  job.threads = vm["threads"].as<int>();
  require(job.threads >= 1 && job.threads <= kMaxThreads,
          fmt::format("option 'threads' = {}: must be an integer in [1, {}]", job.threads,
                      kMaxThreads));
  if (vm.count("checkpoint-seconds"))
    job.checkpoint_seconds = vm["checkpoint-seconds"].as<double>();
  if (vm.count("test-interrupt-after")) job.interrupt_after = vm["test-interrupt-after"].as<long>();
}

// The training problem of `job`'s flight on the plants `scenarios` draws from its seed: the
// plants, their trajectories, the cost and the noise streams.
void read_training_problem(const po::variables_map& vm, const ScenarioSetOptions& scenarios,
                           TuneJob& job) {
  TuningProblem& p = job.problem;
  p.model = job.flight.model;
  p.trajectory = *job.flight.trajectory;
  p.options = job.flight.options;
  p.crazys = job.flight.crazys;
  p.plant_vehicle = job.flight.plant_vehicle;
  const ScenarioSet set =
      scenarios.make(job.flight.scenario, job.settings.seed, ScenarioStream::kTraining);
  p.scenarios = set.scenarios;
  job.scenario_trajectory_specs = set.trajectories;
  if (set.any_trajectory()) {
    for (const std::string& spec : set.trajectories) {
      p.scenario_trajectories.push_back(scenario_trajectory(p.trajectory, spec));
      const QuinticTrajectory& t = p.scenario_trajectories.back();
      require(t.end_time() + p.options.hold_s <= kMaxFlightSeconds,
              fmt::format("option 'trajectory-families': the trajectory {} drawn for a training "
                          "plant lasts {} s with the hold: at most {} s",
                          quote(spec), t.end_time() + p.options.hold_s, kMaxFlightSeconds));
    }
  }
  job.reference_scales = vm["tracking-scales"].as<std::string>() == "reference";
  p.weights = read_cost_weights(vm);
  p.aggregate = scenarios.aggregate;
  p.cvar_alpha = scenarios.cvar_alpha;
  const std::string streams = vm["noise-streams"].as<std::string>();
  if (streams == "common") {
    p.streams = NoiseStreams::kCommon;
  } else if (streams == "per-candidate") {
    p.streams = NoiseStreams::kPerCandidate;
  } else {
    throw UsageError(fmt::format("option 'noise-streams' = {}: must be 'common' or 'per-candidate'",
                                 quote(streams)));
  }
}

// --bounds over the default bounds of `controller`; throws UsageError for a malformed entry or a
// gain given twice.
GainBounds read_bounds(const po::variables_map& vm, ControllerKind controller) {
  GainBounds bounds = default_gain_bounds(controller);
  if (vm.count("bounds")) {
    std::vector<std::string> seen;
    for (const std::string& entry : vm["bounds"].as<std::vector<std::string>>()) {
      const std::string problem = bound_problem(entry);
      require(problem.empty(), fmt::format("option 'bounds' = {}: {}", quote(entry), problem));
      const std::string name = entry.substr(0, entry.find('='));
      require(std::find(seen.begin(), seen.end(), name) == seen.end(),
              fmt::format("option 'bounds' = {}: {} has bounds already: give each "
                          "gain's bounds once",
                          quote(entry), name));
      seen.push_back(name);
      try {
        apply_bound_override(entry, bounds);
      } catch (const std::invalid_argument& e) {
        throw UsageError(fmt::format("option 'bounds' = {}: {}", quote(entry), e.what()));
      }
    }
  }
  return bounds;
}

// --free and --no-ties, into `job`; throws UsageError when nothing is left to search.
void read_searched_gains(const po::variables_map& vm, ControllerKind controller, TuneJob& job) {
  const std::string free = vm["free"].as<std::string>();
  try {
    job.free = parse_free_gains(free, controller);
  } catch (const std::invalid_argument& e) {
    const std::string problem = free_problem(free);
    throw UsageError(
        fmt::format("option 'free' = {}: {}", quote(free), problem.empty() ? e.what() : problem));
  }
  job.ties = !vm["no-ties"].as<bool>();
  bool any_searched = false;
  const auto names = gain_names(controller);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const bool extra_pitch =
        i >= kGainCount && extra_gain_specs(controller)[i - kGainCount].law == 2;
    const std::string_view name = names[i];
    const bool follows_roll =
        job.ties && (name == "k3" || name == "lambda3" || name == "b3" || extra_pitch);
    any_searched = any_searched || (job.free[i] && !follows_roll);
  }
  if (!any_searched) {
    throw UsageError(fmt::format(
        "option 'free' = {}: names only pitch gains, which follow the roll gains while roll and "
        "pitch are tied; name k2, lambda2 or b2 instead, or give --no-ties",
        quote(free)));
  }
}

}  // namespace

po::options_description run_cli_options(const std::string& command,
                                        const std::string& default_out) {
  po::options_description d(command);
  // clang-format off
  d.add_options()
    ("help,h", "show this help")
    ("config", text_list(),
     fmt::format("INI file with any {} option (repeatable; a key in one file only)", command)
         .c_str())
    ("out", text()->default_value(default_out), "output folder")
    ("threads", integer(1, kMaxThreads)->default_value(default_thread_count()),
     "threads flying rollouts (results do not depend on it)")
    ("resume", text(),
     "continue the interrupted run in this folder with the options of its config.ini (only "
     "--threads may be given besides)")
    ("overwrite", switch_value(false),
     "replace the run already in --out (without it a folder that holds a run is refused)");
  // clang-format on
  return d;
}

po::options_description tune_cli_options() {
  po::options_description d = run_cli_options("tune", "runs/tune");
  d.add_options()("plot", switch_value(true),
                  "write report.html at the end (with /usr/bin/python3 and matplotlib; skipped "
                  "without them)");
  return d;
}

po::options_description tune_hidden_options() {
  po::options_description d("tests");
  // clang-format off
  d.add_options()
    ("checkpoint-seconds", number(Range::closed(0.0, 86400.0))->default_value(5.0),
     "seconds between checkpoints (0: after every batch)")
    ("test-interrupt-after", integer(0L, kMaxBudget)->default_value(0L),
     "send this process SIGINT once this many evaluations are recorded (0: never)");
  // clang-format on
  return d;
}

po::options_description search_options() {
  const TuneSettings t;
  po::options_description d("Search");
  // clang-format off
  d.add_options()
    ("algo", one_of(optimizer_names())->default_value(t.algorithm),
     "cmaes, random, or an NLopt algorithm: bobyqa cobyla sbplx neldermead praxis crs2 isres esch "
     "direct-l mlsl")
    ("budget", integer(1L, kMaxBudget)->default_value(t.budget_rollouts),
     "rollouts in all (an evaluation flies every scenario once)")
    ("population", integer(0, 4096)->default_value(t.population),
     "CMA-ES population (0: 4 + floor(3 ln n)), of the search and of a cmaes refinement; ignored "
     "by the other algorithms")
    ("initial-step", number(Range::open_closed(0.0, 1.0))->default_value(t.initial_step_fraction),
     "initial step (CMA-ES sigma0) as a share of the log-bounds range")
    ("refine",
     one_of(refine_names())->default_value(t.refine_algorithm.empty() ? "none" : t.refine_algorithm),
     "local search from the global search's best on the whole cost, the nominal plant's "
     "saturation budget included (the global search leaves that out): an NLopt local algorithm, "
     "cmaes (a CMA-ES with a small step, whose batches keep every thread busy), or none")
    ("refine-share", number(Range::open(0.0, 1.0))->default_value(t.refine_share),
     "share of the budget kept for the refinement")
    ("refine-step", number(Range::closed(0.0, 1.0))->default_value(t.refine_step_fraction),
     fmt::format("the refinement's initial step as a share of the log-bounds range (0: "
                 "--initial-step for an NLopt refinement, {} for cmaes)", kCmaesRefineStep)
         .c_str())
    ("refine-runs", integer(1, 64)->default_value(t.refine_runs),
     "an NLopt refinement in this many runs side by side from the search's best, run k with 2^k "
     "times the initial step (past the whole range, the first run's halved once more a run), "
     "each on an equal share of the refinement's budget, the best of them kept: their candidates "
     "fly together, which keeps every thread busy (ignored by cmaes)")
    ("polish", switch_value(false), "polish the best point with Ceres Levenberg-Marquardt")
    ("polish-share", number(Range::open(0.0, 1.0))->default_value(t.polish_share),
     "share of the budget kept for the polish")
    ("polish-step", number(Range::open(0.0, 0.5))->default_value(t.polish_settings.step),
     "finite-difference step of the polish in log-bounds coordinates");
  // clang-format on
  d.add(gain_space_options());
  return d;
}

po::options_description gain_space_options() {
  const auto free_check = [](const std::string& token, std::string&) {
    return free_problem(token);
  };
  const auto bound_check = [](const std::string& token, std::string&) {
    return bound_problem(token);
  };
  po::options_description d("Searched gains and validation");
  // clang-format off
  d.add_options()
    ("free", text(free_check)->default_value("all"), "searched gains: all, or kp,kd,...")
    ("no-ties", switch_value(false),
     "search roll and pitch gains separately (default: k3 = k2, lambda3 = lambda2, b3 = b2)")
    ("bounds", text_list(bound_check),
     "override a gain's bounds, NAME=LOWER:UPPER (repeatable; default published / 20 .. x 20, "
     "boundary layers / 100 .. x 100)")
    ("noise-streams", one_of({"common", "per-candidate"})->default_value("common"),
     "common: every candidate meets the same gusts and noise; per-candidate: fresh draws")
    ("validation-plants", integer(0, kMaxScenarios)->default_value(16),
     "held-out plants (drawn like the training plants, from a stream training never uses) on "
     "which the best and the published gains are flown after the search")
    ("tracking-scales", one_of({"fixed", "reference"})->default_value("fixed"),
     "each training scenario's tracking scale: --tracking-scale (fixed) or the start gains' RMS "
     "error on that scenario (reference; at least a tenth of --tracking-scale, and "
     "--tracking-scale where they fail), so that hard and easy scenarios weigh alike");
  // clang-format on
  return d;
}

po::options_description tune_configurable_options() {
  po::options_description d;
  d.add(tune_preset_options())
      .add(search_options())
      .add(scenario_set_options(kDefaultTrainingPlants))
      .add(cost_options())
      .add(flight_options());
  return d;
}

TuneJob read_gain_job(const po::variables_map& vm) {
  // Every value below was range-checked as it was parsed; these checks repeat the ranges for
  // callers that fill `vm` another way, and add the checks across options.
  TuneJob job;
  job.flight = read_flight_setup(vm);
  read_run_options(vm, job);
  job.settings.seed = job.flight.scenario.seed;
  const ScenarioSetOptions scenarios = read_scenario_set_options(vm);
  job.scenario_count = scenarios.count;
  job.scenario_set = scenarios;
  job.validation_plants = vm["validation-plants"].as<int>();
  read_training_problem(vm, scenarios, job);
  const ControllerKind controller = job.flight.gains.controller;
  job.bounds = read_bounds(vm, controller);
  read_searched_gains(vm, controller, job);
  make_search_space(job);  // Checks the start gains against the bounds.
  return job;
}

po::variables_map read_tune_arguments(const std::vector<std::string>& args) {
  po::options_description cli_all;
  cli_all.add(tune_cli_options()).add(tune_hidden_options());
  const po::options_description configurable = tune_configurable_options();
  po::variables_map vm = parse_arguments(args, cli_all, configurable);
  apply_tune_preset(vm, configurable);
  return vm;
}

void set_reference_scales(TuneJob& job) {
  if (job.reference_scales) {
    job.problem.tracking_scales_m =
        reference_tracking_scales(job.problem, job.flight.gains, job.threads);
  }
}

TuneJob read_job(const po::variables_map& vm) {
  TuneJob job = read_gain_job(vm);
  TuneSettings& t = job.settings;
  t.algorithm = vm["algo"].as<std::string>();
  const std::vector<std::string> names = optimizer_names();
  require(std::find(names.begin(), names.end(), t.algorithm) != names.end(),
          fmt::format("option 'algo' = {}: must be one of {}", quote(t.algorithm),
                      fmt::join(names, ", ")));
  t.budget_rollouts = vm["budget"].as<long>();
  require(t.budget_rollouts >= 1 && t.budget_rollouts <= kMaxBudget,
          fmt::format("option 'budget' = {}: must be an integer in [1, {}]", t.budget_rollouts,
                      kMaxBudget));
  t.population = vm["population"].as<int>();
  require(t.population == 0 || t.population >= 2,
          fmt::format("option 'population' = {}: must be 0 (the default size) or at least 2",
                      t.population));
  t.initial_step_fraction = vm["initial-step"].as<double>();
  require(t.initial_step_fraction > 0.0 && t.initial_step_fraction <= 1.0,
          fmt::format("option 'initial-step' = {}: must be a number in (0, 1]",
                      t.initial_step_fraction));
  const std::string refine = vm["refine"].as<std::string>();
  t.refine_algorithm = refine == "none" ? "" : refine;
  t.refine_share = vm["refine-share"].as<double>();
  t.refine_step_fraction = vm["refine-step"].as<double>();
  require(t.refine_step_fraction == 0.0 || !t.refine_algorithm.empty(),
          fmt::format("option 'refine-step' = {}: there is no refinement (option 'refine' = "
                      "'none'); leave it out or name a refinement",
                      t.refine_step_fraction));
  t.refine_runs = vm["refine-runs"].as<int>();
  t.polish = vm["polish"].as<bool>();
  t.polish_share = vm["polish-share"].as<double>();
  require(t.polish_share > 0.0 && t.polish_share < 1.0,
          fmt::format("option 'polish-share' = {}: must be a number in (0, 1)", t.polish_share));
  t.polish_settings.step = vm["polish-step"].as<double>();
  require(t.polish_settings.step > 0.0 && t.polish_settings.step < 0.5,
          fmt::format("option 'polish-step' = {}: must be a number in (0, 0.5)",
                      t.polish_settings.step));

  const double kept =
      (t.polish ? t.polish_share : 0.0) + (t.refine_algorithm.empty() ? 0.0 : t.refine_share);
  require(kept < 1.0, fmt::format("options 'polish-share' and 'refine-share' keep {} of the "
                                  "budget: together they must be less than 1",
                                  kept));
  const long polish_rollouts =
      t.polish ? static_cast<long>(std::floor(t.polish_share * t.budget_rollouts)) : 0;
  const long refine_rollouts =
      t.refine_algorithm.empty()
          ? 0
          : static_cast<long>(std::floor(t.refine_share * t.budget_rollouts));
  const long search_evaluations =
      (t.budget_rollouts - polish_rollouts - refine_rollouts) / job.scenario_count;
  require(search_evaluations >= 1,
          fmt::format("option 'budget' = {}: less than one evaluation of {} scenario(s){}; must be "
                      "at least {}",
                      t.budget_rollouts, job.scenario_count,
                      kept > 0.0 ? " after the refine and polish shares" : "",
                      static_cast<long>(std::ceil(job.scenario_count / (1.0 - kept)))));

  return job;
}

SearchSpace make_search_space(const TuneJob& job) {
  try {
    return SearchSpace(job.bounds, job.free, job.ties, job.flight.gains);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format(
        "option 'bounds': {}; the bounds of a searched gain must hold its start value (from "
        "--gains and the gain options)",
        e.what()));
  }
}

}  // namespace quadtune
