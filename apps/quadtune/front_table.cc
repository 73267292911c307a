#include "apps/quadtune/front_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "io/columns.h"
#include "io/usage_error.h"
#include "pareto/gain_objectives.h"

namespace quadtune {

namespace {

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

// front.csv as read: the table, and each row's fields as text and the file's line, for messages
// that name the line and the value.
struct FrontText {
  std::string path;
  FrontTable table;
  std::vector<std::vector<std::string>> fields;
  std::vector<long> lines;

  // The column `name`; throws std::runtime_error when the file has none.
  int require(const std::string& name) const {
    const int c = table.column(name);
    if (c < 0) {
      throw std::runtime_error(
          fmt::format("{}: no column '{}'; not the front.csv of quadtune pareto", path, name));
    }
    return c;
  }

  // Each value of column `c` read as a number, then `problem` of it ("" when it is in range);
  // throws std::runtime_error naming the line, the column and the value of the first that is not.
  void check(int c, const std::function<std::string(double)>& problem) const {
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
      const std::string& text = fields[r][c];
      double v = 0.0;
      const std::string why = parse_any_number(text, v) ? problem(v) : "not a number";
      if (!why.empty()) {
        throw std::runtime_error(fmt::format("{} line {}, column '{}': {}: {}", path, lines[r],
                                             table.columns[c], quote(text), why));
      }
    }
  }
};

// The header and the rows of `path`, comment lines left out; throws std::runtime_error for a file
// that cannot be read, a row whose fields do not match the header, no header and no row.
FrontText read_front_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", path));
  FrontText f;
  f.path = path;
  FrontTable& t = f.table;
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
    for (const std::string& field : fields) row.push_back(number_or_nan(field));
    t.rows.push_back(std::move(row));
    f.fields.push_back(std::move(fields));
    f.lines.push_back(number);
  }
  if (t.columns.empty()) throw std::runtime_error(fmt::format("{}: no header row", path));
  if (t.rows.empty()) throw std::runtime_error(fmt::format("{}: no point under its header", path));
  return f;
}

// Checks the columns the pick reads besides the gains: the index, the metrics the bounds and the
// objective `prefer` read, and for the knee every fitness_ column (at least one).
void check_pick_columns(const FrontText& f, const std::string& prefer) {
  f.check(f.require("index"), [](double v) {
    return v >= 0.0 && v == std::floor(v) && v < 1e15 ? "" : "must be a whole number >= 0";
  });
  std::vector<std::string> metrics = {"rms_position_error_m", "saturation_fraction", "chattering"};
  if (prefer != "knee") metrics.push_back(objective_column(objective_from_name(prefer)));
  for (const std::string& metric : metrics) {
    f.check(f.require(metric), [](double v) { return v >= 0.0 ? "" : "must be a number >= 0"; });
  }
  if (prefer == "knee") {
    bool any = false;
    for (std::size_t c = 0; c < f.table.columns.size(); ++c) {
      if (f.table.columns[c].rfind("fitness_", 0) != 0) continue;
      any = true;
      f.check(static_cast<int>(c),
              [](double v) { return std::isnan(v) ? "must be a number" : ""; });
    }
    if (!any) {
      throw std::runtime_error(fmt::format(
          "{}: no fitness_ column for the knee; not the front.csv of quadtune pareto", f.path));
    }
  }
}

// The law of the front: the one whose own gains are columns (their names are unique across the
// laws), the seed's when none is; throws std::runtime_error when two laws' gains are.
ControllerKind front_law(const FrontText& f) {
  ControllerKind law = ControllerKind::kSeed;
  for (const ControllerKind kind : all_controller_kinds()) {
    const auto specs = extra_gain_specs(kind);
    if (specs.empty() || f.table.column(gain_column(specs[0].name)) < 0) continue;
    if (law != ControllerKind::kSeed) {
      throw std::runtime_error(fmt::format("{}: columns of the gains of both the {} and the {} law",
                                           f.path, to_string(law), to_string(kind)));
    }
    law = kind;
  }
  return law;
}

// Each row's gain set of `law`, every gain column checked first.
std::vector<Gains> front_gains(const FrontText& f, ControllerKind law) {
  const std::vector<std::string_view> names = gain_names(law);
  std::vector<int> gain_columns;
  for (std::size_t i = 0; i < names.size(); ++i) {
    gain_columns.push_back(f.require(gain_column(names[i])));
    f.check(gain_columns.back(), [&](double v) { return gain_value_problem(law, i, v); });
  }
  std::vector<Gains> sets;
  for (const std::vector<double>& row : f.table.rows) {
    Gains gains;
    gains.controller = law;
    std::vector<double> values;
    for (const int c : gain_columns) values.push_back(row[c]);
    set_gain_values(gains, values);
    sets.push_back(gains);
  }
  return sets;
}

}  // namespace

int FrontTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

FrontTable read_front_table(const std::string& path, const std::string& prefer) {
  FrontText f = read_front_text(path);
  check_pick_columns(f, prefer);
  f.table.gains = front_gains(f, front_law(f));
  return std::move(f.table);
}

}  // namespace quadtune
