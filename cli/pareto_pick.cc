#include "cli/pareto_pick.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include "cli/flight_options.h"
#include "cli/run_folder.h"
#include "cli/usage_error.h"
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

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// Whether `text` is a number as from_chars reads one ("nan" and "inf" are, unlike
// parse_number).
bool parse_any_number(const std::string& text, double& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc() && ptr == text.data() + text.size();
}

double number_or_nan(const std::string& text) {
  double v = 0.0;
  return parse_any_number(text, v) ? v : std::numeric_limits<double>::quiet_NaN();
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

int FrontTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

FrontTable read_front_table(const std::string& path, const PickRules& rules) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", path));
  FrontTable t;
  std::vector<long> lines;  // The file's line of each row.
  std::vector<std::vector<std::string>> texts;
  std::string line;
  for (long number = 1; std::getline(in, line); ++number) {
    if (line.rfind("#", 0) == 0) continue;
    if (t.columns.empty()) {
      t.columns = split(line);
      continue;
    }
    std::vector<std::string> fields = split(line);
    if (fields.size() != t.columns.size()) {
      throw std::runtime_error(fmt::format("{} line {}: {} fields where the header has {}", path,
                                           number, fields.size(), t.columns.size()));
    }
    std::vector<double> row;
    for (const std::string& f : fields) row.push_back(number_or_nan(f));
    t.rows.push_back(std::move(row));
    texts.push_back(std::move(fields));
    lines.push_back(number);
  }
  if (t.columns.empty()) throw std::runtime_error(fmt::format("{}: no header row", path));
  if (t.rows.empty()) throw std::runtime_error(fmt::format("{}: no point under its header", path));
  auto require = [&](const std::string& name) {
    const int c = t.column(name);
    if (c < 0) {
      throw std::runtime_error(
          fmt::format("{}: no column '{}'; not the front.csv of quadtune pareto", path, name));
    }
    return c;
  };
  // Each value of column `c` read as a number, then `problem` of it ("" when it is in range).
  auto check = [&](int c, const std::function<std::string(double)>& problem) {
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      const std::string& text = texts[r][c];
      double v = 0.0;
      const std::string why = parse_any_number(text, v) ? problem(v) : "not a number";
      if (!why.empty()) {
        throw std::runtime_error(fmt::format("{} line {}, column '{}': {}: {}", path, lines[r],
                                             t.columns[c], quote(text), why));
      }
    }
  };
  check(require("index"), [](double v) {
    return v >= 0.0 && v == std::floor(v) && v < 1e15 ? "" : "must be a whole number >= 0";
  });
  std::vector<std::string> metrics = {"rms_position_error_m", "saturation_fraction",
                                      "chattering_rad_s2"};
  if (rules.prefer != "knee")
    metrics.push_back(objective_column(objective_from_name(rules.prefer)));
  for (const std::string& metric : metrics) {
    check(require(metric), [](double v) { return v >= 0.0 ? "" : "must be a number >= 0"; });
  }
  if (rules.prefer == "knee") {
    bool any = false;
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      if (t.columns[c].rfind("fitness_", 0) != 0) continue;
      any = true;
      check(static_cast<int>(c), [](double v) { return std::isnan(v) ? "must be a number" : ""; });
    }
    if (!any) {
      throw std::runtime_error(fmt::format(
          "{}: no fitness_ column for the knee; not the front.csv of quadtune pareto", path));
    }
  }
  // The law: the one whose own gains are columns (their names are unique across the laws).
  ControllerKind law = ControllerKind::kSeed;
  for (const ControllerKind kind : all_controller_kinds()) {
    const auto specs = extra_gain_specs(kind);
    if (specs.empty() || t.column(std::string(specs[0].name)) < 0) continue;
    if (law != ControllerKind::kSeed) {
      throw std::runtime_error(fmt::format("{}: columns of the gains of both the {} and the {} law",
                                           path, to_string(law), to_string(kind)));
    }
    law = kind;
  }
  const std::vector<std::string_view> names = gain_names(law);
  std::vector<int> gain_columns;
  for (std::size_t i = 0; i < names.size(); ++i) {
    gain_columns.push_back(require(std::string(names[i])));
    check(gain_columns.back(), [&](double v) { return gain_value_problem(law, i, v); });
  }
  for (const std::vector<double>& row : t.rows) {
    Gains gains;
    gains.controller = law;
    std::vector<double> values;
    for (const int c : gain_columns) values.push_back(row[c]);
    set_gain_values(gains, values);
    t.gains.push_back(gains);
  }
  return t;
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
        within(row, "chattering_rad_s2", rules.max_chattering_rad_s2)) {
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
  const FrontTable front = read_front_table(path, rules);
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
        lowest("chattering_rad_s2")));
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
             100.0 * r[front.column("saturation_fraction")], r[front.column("chattering_rad_s2")],
             out);
  return 0;
}

}  // namespace quadtune
