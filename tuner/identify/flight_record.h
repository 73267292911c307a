// A recorded flight for identification: per sample, the time, the full rigid-body state and the
// rotor speeds (and, when recorded, the rotor speed commands), read from a CSV file through a
// column map, so that quadtune's own traces and any other log read the same way.
//
// The CSV: '#' comment lines anywhere, one header row naming the columns, then one row of numbers
// per sample. Timestamps must strictly increase; they need not be uniform. No line is longer than
// 64 KiB and the header row comes within the first 64 KiB, so that a file that is no CSV is
// refused at once, not read to the end of memory.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace quadtune {

// The quantities a record holds, by the names --columns maps (e.g. "x=pos_x").
//   time (s); x, y, z (m, world, z up); vx, vy, vz (m/s, world); roll, pitch, yaw (rad, ZYX);
//   roll_rate, pitch_rate, yaw_rate (rad/s, Euler-angle rates); w1..w4 (rad/s, rotor speeds);
//   w_cmd1..w_cmd4 (rad/s, rotor speed commands). The speeds and the commands are each optional,
//   but not both: with commands the motor model turns them into speeds (the motor lag can be
//   fitted), with speeds alone they are interpolated between samples.
// Default column names: those of `quadtune simulate --trace` (time_s, x_m, ..., w1_rad_s).
const std::vector<std::string>& flight_quantity_names();
const std::map<std::string, std::string>& default_flight_columns();

// "time=t,x=pos_x" -> {time: t, x: pos_x} over the defaults; throws std::invalid_argument naming
// the entry and the allowed quantities.
std::map<std::string, std::string> parse_column_map(const std::string& text);

struct FlightSample {
  double time_s;
  Eigen::Vector3d position_m, velocity_m_s, euler_rad, euler_rate_rad_s;
  Eigen::Vector4d rotor_speed_rad_s;    // NaN when not recorded.
  Eigen::Vector4d rotor_command_rad_s;  // NaN when not recorded.
};

struct FlightRecord {
  std::string source;  // "trace 'PATH'".
  std::vector<FlightSample> samples;
  bool has_commands = false;
  bool has_speeds = false;
};

// Reads `path`; throws std::invalid_argument naming the file, the line and the column: a missing
// file, no header row within the first 64 KiB, a line above 64 KiB, a missing column (with the
// --columns entry that would map it), neither rotor speeds nor rotor commands, a value that is
// not a finite number, a row of the wrong width, timestamps that do not increase.
FlightRecord read_flight_record(const std::string& path,
                                const std::map<std::string, std::string>& columns);

}  // namespace quadtune
