// Waypoints written as text: one waypoint as "t,x,y,z[,yaw]" (s, m, rad; the yaw 0 when left
// out), and files of such rows. Shared by --waypoints and the file: trajectory
// (core/trajectory_spec.h), so both read a waypoint alike.
#pragma once

#include <string>
#include <vector>

#include "core/trajectory.h"

namespace quadtune {

// Sets `out` from `row` and returns "", or returns what is wrong with it ("has 6 fields, not
// four or five", "field 2 = 'x' is not a finite number"): four or five comma-separated finite
// numbers, spaces and tabs around them allowed.
std::string parse_waypoint_row(const std::string& row, Waypoint& out);

// The largest trajectory file read (bytes): a million waypoints and more.
inline constexpr std::size_t kMaxTrajectoryFileBytes = 64 << 20;

// Waypoints from a CSV file of t,x,y,z[,yaw] rows in time order. A '#' starts a comment to the
// end of its line; blank lines are skipped; the first row may be a header (one whose first field
// is not a number, "t,x,y,z,yaw"). Throws std::invalid_argument naming the file and the line: a
// missing or unreadable file, a bad row, a time that does not come after the row before, fewer
// than two rows.
std::vector<Waypoint> read_waypoints_csv(const std::string& path);

}  // namespace quadtune
