#include "apps/quadtune/pareto_pick.h"

#include <cmath>
#include <fstream>
#include <limits>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "io/flight_options.h"
#include "session/run_folder.h"
#include "io/usage_error.h"
#include "core/atomic_file.h"
#include "pareto/front.h"
#include "pareto/gain_objectives.h"

namespace quadtune {

namespace {

std::vector<std::string> prefer_words() {
  std::vector<std::string> words = {"knee"};
  for (const std::string& name : gain_objective_names()) words.push_back(name);
  return words;
}

}  // namespace

po::options_description pareto_pick_options() {
  po::options_description d("pareto --pick");
  // clang-format off
  d.add_options()
    ("pick", text(), "a pareto run's folder: choose a point of its front.csv")
    ("max-rms", number(Range::above(0.0)), "keep points with RMS position error <= this (m)")
    ("max-saturation", number(Range::closed(0.0, 1.0)),
     "keep points with saturation fraction <= this")
    ("max-chattering", number(Range::above(0.0)), "keep points with chattering <= this (rad/s^2)")
    ("prefer", one_of(prefer_words())->default_value("knee"),
     "among the points kept: knee, or the objective to make lowest")
    ("out", text(), "the gains file to write (loadable by simulate and tune --gains)")
    ("overwrite", switch_value(false), "replace the --out gains file if it exists (else refused)")
    ("help,h", "show this help");
  // clang-format on
  return d;
}

int pick_row(const FrontTable& front, const PickRules& rules) {
  auto within = [&](const std::vector<double>& row, const char* column, double bound) {
    if (bound < 0.0) return true;
    const int c = front.column(column);
    if (c < 0) throw std::runtime_error(fmt::format("front.csv has no column '{}'", column));
    return row[c] <= bound;
  };
  std::vector<int> kept;
  for (std::size_t r = 0; r < front.rows.size(); ++r) {
    const std::vector<double>& row = front.rows[r];
    if (within(row, "rms_position_error_m", rules.max_rms_m) &&
        within(row, "saturation_fraction", rules.max_saturation) &&
        within(row, "chattering", rules.max_chattering_rad_s2)) {
      kept.push_back(static_cast<int>(r));
    }
  }
  if (kept.empty()) return -1;
  if (rules.prefer == "knee") {
    std::vector<int> fitness_columns;
    for (std::size_t c = 0; c < front.columns.size(); ++c) {
      if (front.columns[c].rfind("fitness_", 0) == 0)
        fitness_columns.push_back(static_cast<int>(c));
    }
    if (fitness_columns.empty()) throw std::runtime_error("front.csv has no fitness_ columns");
    std::vector<FitnessVector> points;
    for (const int r : kept) {
      FitnessVector f;
      for (const int c : fitness_columns) f.push_back(front.rows[r][c]);
      points.push_back(f);
    }
    return kept[knee_index(points)];
  }
  const std::string column = objective_column(objective_from_name(rules.prefer));
  const int c = front.column(column);
  if (c < 0) throw std::runtime_error(fmt::format("front.csv has no column '{}'", column));
  int best = kept.front();
  for (const int r : kept) {
    if (front.rows[r][c] < front.rows[best][c]) best = r;
  }
  return best;
}

int pareto_pick_command(const CommandContext& context) {
  const po::options_description options = pareto_pick_options();
  const po::variables_map vm = parse_arguments(context.args, options, po::options_description());
  if (vm.count("help")) {
    *context.out << options << '\n';
    return 0;
  }
  if (!vm.count("out")) {
    throw UsageError(
        "option 'out' is missing: --pick needs --out FILE.ini, the gains file to write");
  }
  const std::string dir = vm["pick"].as<std::string>();
  const std::string out = vm["out"].as<std::string>();
  check_output_file("out", out, vm["overwrite"].as<bool>());
  PickRules rules;
  if (vm.count("max-rms")) rules.max_rms_m = vm["max-rms"].as<double>();
  if (vm.count("max-saturation")) rules.max_saturation = vm["max-saturation"].as<double>();
  if (vm.count("max-chattering")) rules.max_chattering_rad_s2 = vm["max-chattering"].as<double>();
  rules.prefer = vm["prefer"].as<std::string>();
  const std::string path = dir + "/front.csv";
  if (!std::ifstream(path)) {
    throw UsageError(
        fmt::format("option 'pick' = {}: no front.csv there; must be the output "
                    "folder of quadtune pareto",
                    quote(dir)));
  }
  const FrontTable front = read_front_table(path, rules.prefer);
  const int row = pick_row(front, rules);
  if (row < 0) {
    auto lowest = [&](const char* column) {
      double v = std::numeric_limits<double>::infinity();
      const int c = front.column(column);
      for (const auto& r : front.rows) v = std::min(v, c >= 0 ? r[c] : v);
      return v;
    };
    throw std::runtime_error(fmt::format(
        "no point of {} ({} points) is within the bounds; the front's lowest RMS is {:.4g} m, "
        "saturation {:.4g}, chattering {:.4g} rad/s^2",
        path, front.rows.size(), lowest("rms_position_error_m"), lowest("saturation_fraction"),
        lowest("chattering")));
  }
  const std::vector<double>& r = front.rows[row];
  const long index = static_cast<long>(r[front.column("index")]);
  const std::string rule = fmt::format(
      "prefer {}{}{}{}", rules.prefer,
      rules.max_rms_m >= 0 ? fmt::format(", rms <= {}", rules.max_rms_m) : "",
      rules.max_saturation >= 0 ? fmt::format(", saturation <= {}", rules.max_saturation) : "",
      rules.max_chattering_rad_s2 >= 0
          ? fmt::format(", chattering <= {}", rules.max_chattering_rad_s2)
          : "");
  write_file_atomically(
      out,
      format_gains_ini(front.gains[row],
                       {fmt::format("quadtune pareto --pick {}: front.csv index {}", dir, index),
                        "rule: " + rule}));
  fmt::print(*context.out,
             "picked front.csv index {} ({}): RMS {:.1f} mm, saturation {:.1f} %, chattering "
             "{:.4g} rad/s^2 on the training plants\nwrote {}\n",
             index, rule, 1e3 * r[front.column("rms_position_error_m")],
             100.0 * r[front.column("saturation_fraction")], r[front.column("chattering")],
             out);
  return 0;
}

}  // namespace quadtune
