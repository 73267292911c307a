#include "io/flight_reference.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "io/usage_error.h"
#include "core/trajectory_spec.h"
#include "core/waypoint_text.h"

namespace quadtune {

namespace {

// Why waypoint `k` cannot be a flight's ("" if it can): its time, coordinates and yaw against
// the limits of waypoint_limits_problem.
std::string waypoint_problem(const Waypoint& w, std::size_t k) {
  if (!(w.time_s >= 0.0 && w.time_s <= kMaxFlightSeconds)) {
    return fmt::format("waypoint {} time {} s: times must be in [0, {}] s", k, w.time_s,
                       kMaxFlightSeconds);
  }
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(w.position_m[i]) <= kMaxWaypointDistanceM)) {
      return fmt::format("waypoint {} coordinate {} = {} m: coordinates must be in [-{}, {}] m", k,
                         "xyz"[i], w.position_m[i], kMaxWaypointDistanceM, kMaxWaypointDistanceM);
    }
  }
  if (!(std::abs(w.yaw_rad) <= kMaxWaypointYawRad)) {
    return fmt::format("waypoint {} yaw {} rad: yaws must be in [-{}, {}] rad", k, w.yaw_rad,
                       kMaxWaypointYawRad, kMaxWaypointYawRad);
  }
  return "";
}

}  // namespace

std::string waypoints_problem(const std::string& text, std::vector<Waypoint>* out) {
  constexpr const char* kForm = "a trajectory is 't,x,y,z[,yaw]; t,x,y,z[,yaw]; ...' (s, m, rad)";
  std::vector<Waypoint> waypoints;
  std::stringstream entries(text);
  std::string entry;
  while (std::getline(entries, entry, ';')) {
    if (entry.find_first_not_of(" \t") == std::string::npos) continue;
    const std::size_t k = waypoints.size();
    Waypoint w;
    const std::string problem = parse_waypoint_row(entry, w);
    if (!problem.empty()) return fmt::format("waypoint {} {}; {}", k, problem, kForm);
    if (const std::string limits = waypoint_problem(w, k); !limits.empty()) return limits;
    if (k > 0 && !(w.time_s > waypoints.back().time_s)) {
      return fmt::format(
          "waypoint {} time {} s does not come after waypoint {}'s {} s: times must strictly "
          "increase",
          k, w.time_s, k - 1, waypoints.back().time_s);
    }
    waypoints.push_back(w);
  }
  if (waypoints.size() < 2) {
    return fmt::format("{} waypoint(s) given: at least two are needed; {}", waypoints.size(),
                       kForm);
  }
  if (out != nullptr) *out = std::move(waypoints);
  return "";
}

QuinticTrajectory read_trajectory(const po::variables_map& vm) {
  if (vm.count("trajectory") && vm.count("waypoints")) {
    throw UsageError(fmt::format(
        "options 'trajectory' = {} and 'waypoints' = {} are both given: give a spec or "
        "waypoints",
        quote(vm["trajectory"].as<std::string>()), quote(vm["waypoints"].as<std::string>())));
  }
  if (vm.count("waypoints")) {
    try {
      return QuinticTrajectory(parse_waypoints(vm["waypoints"].as<std::string>()));
    } catch (const std::invalid_argument& e) {
      throw UsageError(fmt::format("option 'waypoints': {}", e.what()));
    }
  }
  if (!vm.count("trajectory")) return default_trajectory();
  const std::string spec = vm["trajectory"].as<std::string>();
  try {
    QuinticTrajectory t = trajectory_from_spec(spec);
    if (const std::string problem = waypoint_limits_problem(t.waypoints()); !problem.empty()) {
      throw std::invalid_argument(problem);
    }
    return t;
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("option 'trajectory' = {}: {}", quote(spec), e.what()));
  }
}

std::string waypoint_limits_problem(const std::vector<Waypoint>& waypoints) {
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    if (std::string problem = waypoint_problem(waypoints[k], k); !problem.empty()) return problem;
  }
  return "";
}

std::vector<Waypoint> parse_waypoints(const std::string& text) {
  std::vector<Waypoint> waypoints;
  const std::string problem = waypoints_problem(text, &waypoints);
  if (!problem.empty()) {
    throw UsageError(fmt::format("option 'waypoints' = {}: {}", quote(text), problem));
  }
  return waypoints;
}

}  // namespace quadtune
