#include "apps/quadtune/sweep_job.h"

#include <algorithm>
#include <string_view>

#include <fmt/format.h>

#include "io/cost_options.h"
#include "io/scenario_options.h"
#include "sweep/sweep_grid.h"
#include "io/usage_error.h"

namespace quadtune {

namespace {

// --vary, --log, --per-scenario, --scenario-stream.
po::options_description grid_options() {
  po::options_description d("Grid");
  // clang-format off
  d.add_options()
    ("vary", text_list(),
     "an axis: NAME=lo:hi:n, NAME=v1,v2,..., NAME=v, A+B=..., gains=SET,..., plant=..., "
     "trajectory=SPEC,... (repeatable)")
    ("log", text_list(),
     "space this axis geometrically (repeatable, or comma-separated names)")
    ("per-scenario", switch_value(false),
     "a row per point and scenario (each flight alone, with its plant and wind) instead of per "
     "point")
    ("scenario-stream", one_of({"training", "validation"})->default_value("training"),
     "draw the perturbed plants as tune draws its training plants, or its held-out validation "
     "plants (tune's validation.csv is such a sweep: validation.ini in its folder)");
  // clang-format on
  return d;
}

// The names of --log items, each a name or a comma-separated list of them.
std::vector<std::string> split_names(const std::vector<std::string>& items) {
  std::vector<std::string> names;
  for (const std::string& item : items) {
    std::size_t start = 0;
    while (start <= item.size()) {
      const std::size_t end = std::min(item.find(',', start), item.size());
      if (end > start) names.push_back(item.substr(start, end - start));
      start = end + 1;
    }
  }
  return names;
}

// Reads and checks --out, --threads and --comment into `job`; throws UsageError naming the option.
void read_sweep_output(const po::variables_map& vm, SweepJob& job) {
  if (vm.count("out") == 0) throw UsageError("option 'out' is required: --out FILE.csv");
  job.out = vm["out"].as<std::string>();
  job.threads = vm["threads"].as<int>();
  if (job.threads < 1) {
    throw UsageError(fmt::format("option 'threads' = {}: must be at least 1", job.threads));
  }
  job.extra_comments = vm.count("comment") ? vm["comment"].as<std::vector<std::string>>()
                                           : std::vector<std::string>{};
  for (const std::string& line : job.extra_comments) {
    if (line.find_first_of("\n\r") != std::string::npos) {
      throw UsageError("option 'comment': must be one line");
    }
  }
}

// Throws UsageError for a gain option given with a gains axis, which replaces every gain.
void reject_gain_options_beside_gains_axis(const po::variables_map& vm) {
  std::vector<std::string_view> names(gain_names().begin(), gain_names().end());
  for (const ControllerKind kind : all_controller_kinds()) {
    for (const ExtraGainSpec& spec : extra_gain_specs(kind)) names.push_back(spec.name);
  }
  for (const std::string_view name : names) {
    if (vm.count(std::string(name))) {
      throw UsageError(fmt::format(
          "option '{}' with a gains axis: the axis replaces all 14 gains and the law with its "
          "own gains; vary {} on an axis of its own instead",
          name, name));
    }
  }
}

// The grid and the base flight `vm` and `flight` describe, checked (validate_sweep); throws
// UsageError naming the option.
SweepSettings read_sweep_settings(const po::variables_map& vm, const FlightSetup& flight) {
  SweepSettings settings;
  settings.grid = SweepGrid(
      vm.count("vary") ? vm["vary"].as<std::vector<std::string>>() : std::vector<std::string>{},
      split_names(vm.count("log") ? vm["log"].as<std::vector<std::string>>()
                                  : std::vector<std::string>{}));
  if (settings.grid.varies_gains()) reject_gain_options_beside_gains_axis(vm);
  settings.base = {flight.gains, flight.scenario, flight.options};
  settings.base.time_scale = flight.time_scale;
  settings.common = {flight.model, *flight.unscaled_trajectory, flight.crazys,
                     flight.plant_vehicle};
  settings.scenarios = read_scenario_set_options(vm);
  settings.seed = flight.scenario.seed;
  settings.weights = read_cost_weights(vm);
  settings.per_scenario = vm["per-scenario"].as<bool>();
  settings.stream = vm["scenario-stream"].as<std::string>() == "validation"
                        ? ScenarioStream::kValidation
                        : ScenarioStream::kTraining;
  validate_sweep(settings);
  return settings;
}

}  // namespace

po::options_description sweep_cli_options() {
  po::options_description d("sweep");
  // clang-format off
  d.add_options()
    ("help,h", "show this help")
    ("config", text_list(), "INI file with any sweep option (repeatable; a key in one file only)")
    ("out", text(), "the CSV file to write (required)")
    ("overwrite", switch_value(false), "replace the --out file if it exists (else refused)")
    ("comment", text_list(),
     "a line for the CSV's comment header, e.g. how to regenerate it (repeatable)")
    ("threads", integer(1, kMaxThreads)->default_value(default_thread_count()),
     "threads flying rollouts (results do not depend on it)");
  // clang-format on
  return d;
}

po::options_description sweep_configurable_options() {
  po::options_description d;
  d.add(grid_options()).add(scenario_set_options()).add(cost_options()).add(flight_options());
  return d;
}

SweepJob read_sweep_job(const po::variables_map& vm) {
  SweepJob job;
  read_sweep_output(vm, job);
  job.flight = read_flight_setup(vm);
  job.settings = read_sweep_settings(vm, job.flight);
  return job;
}

}  // namespace quadtune
