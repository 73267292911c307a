#include "sim/trace.h"

namespace quadtune {

const std::array<const char*, kTraceColumns>& trace_column_names() {
  static const std::array<const char*, kTraceColumns> names = {"time_s",
                                                               "x_m",
                                                               "y_m",
                                                               "z_m",
                                                               "roll_rad",
                                                               "pitch_rad",
                                                               "yaw_rad",
                                                               "vx_m_s",
                                                               "vy_m_s",
                                                               "vz_m_s",
                                                               "roll_rate_rad_s",
                                                               "pitch_rate_rad_s",
                                                               "yaw_rate_rad_s",
                                                               "x_ref_m",
                                                               "y_ref_m",
                                                               "z_ref_m",
                                                               "vx_ref_m_s",
                                                               "vy_ref_m_s",
                                                               "vz_ref_m_s",
                                                               "roll_des_rad",
                                                               "pitch_des_rad",
                                                               "yaw_des_rad",
                                                               "u1_N",
                                                               "u2_Nm",
                                                               "u3_Nm",
                                                               "u4_Nm",
                                                               "w_cmd1_rad_s",
                                                               "w_cmd2_rad_s",
                                                               "w_cmd3_rad_s",
                                                               "w_cmd4_rad_s",
                                                               "w1_rad_s",
                                                               "w2_rad_s",
                                                               "w3_rad_s",
                                                               "w4_rad_s",
                                                               "s1",
                                                               "s2",
                                                               "s3",
                                                               "s4",
                                                               "saturated"};
  return names;
}

std::array<double, kTraceColumns> trace_values(const TraceRow& r) {
  std::array<double, kTraceColumns> out;
  int at = 0;
  out[at++] = r.time_s;
  auto put = [&](const auto& v) {
    for (int i = 0; i < v.size(); ++i) out[at++] = v[i];
  };
  put(r.position_m);
  put(r.euler_rad);
  put(r.velocity_m_s);
  put(r.euler_rate_rad_s);
  put(r.reference_position_m);
  put(r.reference_velocity_m_s);
  put(r.desired_euler_rad);
  put(r.wrench);
  put(r.rotor_command_rad_s);
  put(r.rotor_speed_rad_s);
  put(r.surface);
  out[at++] = r.saturated ? 1.0 : 0.0;
  return out;
}

}  // namespace quadtune
