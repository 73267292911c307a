// The reference a flight flies, from --trajectory or --waypoints: the limits of a flight and of
// its waypoints, the check of a --waypoints value, and the trajectory the two options give.
// A problem is returned as "" or in the words of an allowed-values message (for the option's value
// check, io/option_values.h); the readers throw UsageError naming the option and the value.
#pragma once

#include <string>
#include <vector>

#include <boost/program_options.hpp>

#include "core/trajectory.h"

namespace quadtune {

namespace po = boost::program_options;

// The longest flight (last waypoint plus hold), the farthest waypoint and the largest yaw: beyond
// these a flight is no longer a flight of this vehicle, and step counts would overflow.
inline constexpr double kMaxFlightSeconds = 3600.0;
inline constexpr double kMaxWaypointDistanceM = 1000.0;
inline constexpr double kMaxWaypointYawRad = 1000.0;  // 159 turns.

// "" or why `waypoints` are not those of a flight: times in [0, kMaxFlightSeconds], coordinates
// within kMaxWaypointDistanceM and yaws within kMaxWaypointYawRad; the message names the
// waypoint.
std::string waypoint_limits_problem(const std::vector<Waypoint>& waypoints);

// Why `text` is not a list of waypoints ("" if it is one), in the words of an allowed-values
// message; the waypoints in `out` when it is one and `out` is given.
std::string waypoints_problem(const std::string& text, std::vector<Waypoint>* out);

// "t,x,y,z[,yaw]; t,x,y,z[,yaw]; ..." -> waypoints; throws UsageError.
std::vector<Waypoint> parse_waypoints(const std::string& text);

// The trajectory of --trajectory or --waypoints (the handout's without either), before
// --time-scale; throws UsageError naming the option when both are given or one is not a flight's.
QuinticTrajectory read_trajectory(const po::variables_map& vm);

}  // namespace quadtune
