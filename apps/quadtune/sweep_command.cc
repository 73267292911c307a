// quadtune sweep: fly a grid over gains, gain sets, plants, trajectories, plant mismatch,
// disturbances and simulation options, and write a CSV row per point with its status, metrics and
// cost terms.

#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "apps/quadtune/commands.h"
#include "io/flight_options.h"
#include "session/run_folder.h"
#include "session/run_lock.h"
#include "sweep/sweep_grid.h"
#include "apps/quadtune/sweep_job.h"
#include "sweep/sweep_table.h"
#include "io/usage_error.h"
#include "core/atomic_file.h"
#include "core/build_info.h"

namespace quadtune {

namespace {

constexpr const char* kDescription =
    R"(usage: quadtune sweep --vary NAME=lo:hi:n [--vary ...] [options] --out FILE.csv

Flies every point of the Cartesian product of the --vary axes (the first one outermost, the last
one changing fastest) and writes one CSV row per point: the varied values, status, every metric,
every cost term and the 14 gains flown. The other options describe the base flight as in
simulate and tune (noise-free odometry by default, as CrazyS's); every point meets the same
seeded noise and gusts, so rows differ only by what was varied. Rows do not depend on --threads.

Axes:
  NAME=lo:hi:n       n values from lo to hi, evenly spaced; geometrically with --log NAME
  NAME=v1,v2,...     the listed values          NAME=v   one value
  A+B=...            several variables set to the same values (b2+b3=0.1:10:9 ties roll, pitch)
  gains=SET,...      whole gain sets: published, public_95_6, public_100_5, public_90_10, a gains
                     file, or LABEL=FILE (the label goes in the CSV)
  plant=NAME,...     whole plants: crazys, design, crazyflie, crazys-multibody, a plant file, or
                     LABEL=FILE (the plant's dynamics and parameters; not the controller's model)
  trajectory=SPEC,...  whole trajectories, each a --trajectory spec (handout, step:dx=1:duration=4,
                     circle:laps=2, file:PATH, ...) or LABEL=SPEC (fast=handout:time-scale=0.5);
                     the CSV shows the label or the spec
NAME is a gain (kp kd k1..k4 lambda1..lambda4 b1..b4), an extra gain of the law every point
flies (--controller, or a gains axis' files): sigmoid tl1 pl1 ta1 pa1 tf1 pf1 tl2 ... pf4,
super-twisting alpha1..alpha4 beta1..beta4, smooth eps1..eps4 (the table then has the law's
gains after the 14, as it has whenever --controller names a law other than the seed's and no
gains axis replaces it), or one of
  mass-scale inertia-scale thrust-coefficient-scale moment-coefficient-scale
  motor-time-constant-scale wind-x wind-y wind-z gust-intensity gust-time-constant
  noise-position noise-velocity noise-attitude noise-rate control-delay control-rate
  plant-step hold time-scale (which multiplies the waypoint times of every point's trajectory)

With --scenarios N > 1 each point is flown on N plants as tune draws them from --seed: the point
itself, the point with a Crazyflie's sensor noise (unless --perturb-sensor-noise 0) and
perturbed copies (--scenario-stream validation: tune's held-out plants instead).
failed_flights counts the failed ones; status, failure_reason and failure_time_s are those of
the first failed scenario ("ok" if none); the metric columns are the mean over the flights
--aggregate combines (all N for mean, the costliest one for worst, the ceil(alpha N) costliest
for cvar); the cost columns are the aggregate, as tune prices a candidate. --per-scenario
writes a row per flight instead, with the scenario's index, kind, mismatch, delay, noise, wind
and seed.
)";

// A note on `err` for each varied variable that only the rigid-body plant reads, when every
// point flies the design plant.
void note_variables_without_effect(std::ostream& err, const FlightSetup& flight,
                                   const SweepSettings& settings) {
  const bool design_only =
      flight.scenario.plant == PlantKind::kDesign && !settings.grid.varies("plant");
  for (const SweepAxis& axis : settings.grid.axes()) {
    for (const SweepVariable* v : axis.variables) {
      if (design_only && v->crazys_only) {
        fmt::print(err, "quadtune sweep: note: {} has no effect on the design plant\n", v->name);
      }
    }
  }
}

// Creates the folder `out` goes in; throws UsageError when it cannot be made.
void create_output_folder(const std::string& out) {
  const std::filesystem::path parent = std::filesystem::path(out).parent_path();
  if (!parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) {
      throw UsageError(fmt::format("option 'out' = '{}': cannot create {} ({})", out,
                                   parent.string(), ec.message()));
    }
  }
}

// Whether `out` is a device or a FIFO (/dev/null): written in place, it holds no table to
// protect, and its folder no lock file.
bool is_device(const std::string& out) {
  std::error_code ec;
  return std::filesystem::exists(out, ec) && !std::filesystem::is_regular_file(out, ec);
}

// Flies the grid, reporting the points done to `context`'s progress callback or its progress
// line.
std::vector<SweepRow> fly_with_progress(const CommandContext& context,
                                        const SweepSettings& settings, int threads) {
  const std::size_t points = settings.grid.size();
  const bool interactive = context.shows_progress_line();
  const std::vector<SweepRow> rows = fly_sweep(settings, threads, [&](std::size_t done) {
    if (context.progress) {
      context.progress({static_cast<long>(done), static_cast<long>(points),
                        std::numeric_limits<double>::quiet_NaN()});
    }
    if (interactive) fmt::print(*context.err, "\r  {:>6}/{} points", done, points);
  });
  if (interactive) fmt::print(*context.err, "\n");
  return rows;
}

// The table's comment header: everything the rows depend on, and nothing else (no thread count,
// no time), then the caller's lines and the options as config lines.
std::vector<std::string> sweep_comments(const CommandContext& context, const po::variables_map& vm,
                                        const po::options_description& configurable,
                                        const FlightSetup& flight, const SweepSettings& settings,
                                        const std::vector<std::string>& extra_comments) {
  const std::size_t points = settings.grid.size();
  const int scenarios = settings.scenarios.total(settings.stream);
  std::string axes;
  for (const SweepAxis& a : settings.grid.axes()) {
    axes += fmt::format("{}{}{}", axes.empty() ? "" : " x ", a.spec, a.log ? " (log)" : "");
  }
  std::vector<std::string> comments = {
      fmt::format("command: {}", recorded_command("sweep", context.args, {"--threads", "--out"})),
      fmt::format("revision {}", kGitRevision),
      fmt::format("seed {}, plant {}, trajectory {}, gains {}", settings.seed, flight.plant_name,
                  flight.trajectory_name, flight.gains_source),
      fmt::format("grid {}: {} points x {} scenario{}, aggregate {}", axes, points, scenarios,
                  scenarios > 1 ? "s" : "", to_string(settings.scenarios.aggregate)),
      settings.per_scenario ? "a row per point and scenario: metrics and cost of that flight"
      : scenarios > 1       ? "metric columns: mean over the flights the aggregate combines; cost "
                              "columns: the aggregate; status: the first failed scenario's"
                            : "one flight per point: metrics and cost of that flight",
  };
  comments.insert(comments.end(), extra_comments.begin(), extra_comments.end());
  const std::string config = format_config(vm, configurable);
  for (std::size_t start = 0, end; start < config.size(); start = end + 1) {
    end = config.find('\n', start);
    comments.push_back("config " + config.substr(start, end - start));
  }
  return comments;
}

// The end-of-run report on `out`: the flights and failures, the lowest-cost row and the file.
void print_sweep_summary(std::ostream& out, const SweepSettings& settings,
                         const std::vector<SweepRow>& rows, const std::string& path) {
  const std::size_t points = settings.grid.size();
  const int scenarios = settings.scenarios.total(settings.stream);
  std::size_t best = 0, failed = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].total_cost() < rows[best].total_cost()) best = i;
    failed += rows[i].failed_flights;
  }
  fmt::print(out, "swept {} points x {} scenario{} = {} flights; {} failed\n", points, scenarios,
             scenarios > 1 ? "s" : "", points * scenarios, failed);
  const std::size_t best_point = settings.per_scenario ? best / scenarios : best;
  std::string best_values;
  const std::vector<std::size_t> c = settings.grid.coordinates(best_point);
  for (std::size_t a = 0; a < c.size(); ++a) {
    best_values += fmt::format("{}{} = {}", a == 0 ? "" : ", ", settings.grid.axes()[a].column,
                               settings.grid.axes()[a].labels[c[a]]);
  }
  if (settings.per_scenario) best_values += fmt::format(", scenario {}", rows[best].scenario_index);
  fmt::print(out, "lowest cost {:.5g} at point {} ({})\nwrote {}\n", rows[best].total_cost(),
             best_point, best_values, path);
}

}  // namespace

int sweep_command(const CommandContext& context) {
  const po::options_description cli = sweep_cli_options();
  const po::options_description configurable = sweep_configurable_options();
  const po::variables_map vm = parse_arguments(context.args, cli, configurable);
  if (vm.count("help")) {
    *context.out << kDescription << '\n'
                 << cli << '\n'
                 << configurable << '\n'
                 << trajectory_specs_help();
    return 0;
  }
  const SweepJob job = read_sweep_job(vm);
  note_variables_without_effect(*context.err, job.flight, job.settings);
  create_output_folder(job.out);

  // A second sweep into the same table is refused while this one flies.
  check_output_file("out", job.out, vm["overwrite"].as<bool>());
  std::optional<RunLock> lock;
  if (!is_device(job.out)) lock.emplace(file_lock_path(job.out), job.out, "sweep", *context.err);

  const std::vector<SweepRow> rows = fly_with_progress(context, job.settings, job.threads);
  const std::vector<std::string> comments =
      sweep_comments(context, vm, configurable, job.flight, job.settings, job.extra_comments);
  refuse_a_folder_in_use(job.out);  // A run that took the folder while the sweep flew.
  write_file_atomically(job.out, sweep_csv(job.settings, rows, comments));
  print_sweep_summary(*context.out, job.settings, rows, job.out);
  return 0;
}

}  // namespace quadtune
