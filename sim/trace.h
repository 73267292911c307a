// The per-control-step record of a flight, for plots and debugging.
#pragma once

#include <array>

#include <Eigen/Core>

namespace quadtune {

struct TraceRow {
  double time_s;
  Eigen::Vector3d position_m;  // True plant state (world frame).
  Eigen::Vector3d euler_rad;   // roll, pitch, yaw.
  Eigen::Vector3d velocity_m_s;
  Eigen::Vector3d euler_rate_rad_s;
  Eigen::Vector3d reference_position_m;
  Eigen::Vector3d reference_velocity_m_s;
  Eigen::Vector3d desired_euler_rad;  // roll_d, pitch_d from the outer loop; the reference's yaw.
  Eigen::Vector4d wrench;             // U the laws asked for.
  Eigen::Vector4d rotor_command_rad_s;
  Eigen::Vector4d rotor_speed_rad_s;  // What the plant's rotors turn at.
  Eigen::Vector4d surface;            // s1..s4.
  bool saturated;
};

// The columns of a trace, in order, each named with its unit (the CSV's header, Python's
// arrays), and a row's values in that order (saturated as 1 or 0).
inline constexpr int kTraceColumns = 39;
const std::array<const char*, kTraceColumns>& trace_column_names();
std::array<double, kTraceColumns> trace_values(const TraceRow& row);

// Receives one row per control step. A virtual call per control step, and only when a trace
// was asked for.
class TraceSink {
 public:
  virtual ~TraceSink() = default;
  virtual void record(const TraceRow& row) = 0;
};

}  // namespace quadtune
