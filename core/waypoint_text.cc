#include "core/waypoint_text.h"

#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <fmt/format.h>

#include "core/text_fields.h"

namespace quadtune {

namespace {

bool parse_number(const std::string& text, double& value) {
  const char* begin = text.data();
  const char* end = begin + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return !text.empty() && ec == std::errc() && ptr == end && std::isfinite(value);
}

}  // namespace

std::string parse_waypoint_row(const std::string& row, Waypoint& out) {
  std::array<double, 5> v{};
  std::stringstream fields(row);
  std::string field;
  int n = 0;
  while (std::getline(fields, field, ',')) {
    if (n == 5) return "has more than five fields, not four or five";
    const std::string number_text = trim(field);
    if (!parse_number(number_text, v[n])) {
      return fmt::format("field {} = '{}' is not a finite number", n + 1, number_text);
    }
    ++n;
  }
  if (n < 4) return fmt::format("has {} field(s), not four or five", n);
  out = {v[0], {v[1], v[2], v[3]}, v[4]};
  return "";
}

std::vector<Waypoint> read_waypoints_csv(const std::string& path) {
  const std::string where = fmt::format("trajectory file '{}'", path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::invalid_argument(fmt::format("{}: is a folder, not a file", where));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(fmt::format("{}: cannot be read", where));
  std::vector<Waypoint> waypoints;
  std::vector<int> lines;  // Of each waypoint.
  std::string line;
  std::size_t bytes = 0;
  bool first_row = true;
  constexpr const char* kForm = "a row is t,x,y,z[,yaw] (s, m, rad)";
  for (int number = 1; std::getline(in, line); ++number) {
    bytes += line.size() + 1;
    if (bytes > kMaxTrajectoryFileBytes) {
      throw std::invalid_argument(fmt::format(
          "{}: larger than {} bytes, too large for a trajectory", where, kMaxTrajectoryFileBytes));
    }
    const std::string row = trim(line.substr(0, line.find('#')));
    if (row.empty()) continue;
    double first_value = 0.0;
    if (first_row && !parse_number(trim(row.substr(0, row.find(','))), first_value)) {
      first_row = false;  // A header.
      continue;
    }
    first_row = false;
    Waypoint w;
    const std::string problem = parse_waypoint_row(row, w);
    if (!problem.empty()) {
      throw std::invalid_argument(fmt::format("{} line {}: {}; {}", where, number, problem, kForm));
    }
    if (!waypoints.empty() && !(w.time_s > waypoints.back().time_s)) {
      throw std::invalid_argument(
          fmt::format("{} line {}: time {} s does not come after line {}'s {} s; times must "
                      "strictly increase",
                      where, number, w.time_s, lines.back(), waypoints.back().time_s));
    }
    waypoints.push_back(w);
    lines.push_back(number);
  }
  if (in.bad()) throw std::invalid_argument(fmt::format("{}: cannot be read", where));
  if (waypoints.size() < 2) {
    throw std::invalid_argument(fmt::format("{}: {} waypoint row(s): at least two are needed; {}",
                                            where, waypoints.size(), kForm));
  }
  return waypoints;
}

}  // namespace quadtune
