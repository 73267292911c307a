#include "io/columns.h"

#include <array>

namespace quadtune {

namespace {

#define QUADTUNE_METRIC(name, unit, expression)                  \
  MetricColumn {                                                 \
    name, unit, [](Metrics& m) -> double& { return expression; } \
  }

const std::array kMetricColumns = {
    QUADTUNE_METRIC("flown_time_s", "s", m.flown_time_s),
    QUADTUNE_METRIC("rms_position_error_m", "m", m.rms_position_error_m),
    QUADTUNE_METRIC("max_position_error_m", "m", m.max_position_error_m),
    QUADTUNE_METRIC("rms_error_x_m", "m", m.rms_axis_error_m.x()),
    QUADTUNE_METRIC("rms_error_y_m", "m", m.rms_axis_error_m.y()),
    QUADTUNE_METRIC("rms_error_z_m", "m", m.rms_axis_error_m.z()),
    QUADTUNE_METRIC("rms_attitude_error_rad", "rad", m.rms_attitude_error_rad),
    QUADTUNE_METRIC("rms_yaw_error_rad", "rad", m.rms_yaw_error_rad),
    QUADTUNE_METRIC("saturation_fraction", "1", m.saturation_fraction),
    QUADTUNE_METRIC("peak_rotor_speed_rad_s", "rad/s", m.peak_rotor_speed_rad_s),
    QUADTUNE_METRIC("final_rotor_speed_rad_s", "rad/s", m.final_rotor_speed_rad_s),
    QUADTUNE_METRIC("chattering", "rad/s^2", m.chattering_rad_s2),
    QUADTUNE_METRIC("control_effort_rad_s", "rad/s", m.control_effort_rad_s),
    QUADTUNE_METRIC("commanded_tilt_p99_deg", "deg", m.commanded_tilt_p99_deg),
    QUADTUNE_METRIC("commanded_tilt_max_deg", "deg", m.commanded_tilt_max_deg),
    QUADTUNE_METRIC("commanded_tilt_over_limit_fraction", "1",
                    m.commanded_tilt_over_limit_fraction),
    QUADTUNE_METRIC("commanded_tilt_over_peak_fraction", "1", m.commanded_tilt_over_peak_fraction),
    QUADTUNE_METRIC("max_yaw_error_rad", "rad", m.max_yaw_error_rad),
    QUADTUNE_METRIC("yaw_error_over_limit_fraction", "1", m.yaw_error_over_limit_fraction),
};

#undef QUADTUNE_METRIC

constexpr std::array<CostTermColumn, 6> kCostTermColumns = {{
    {"cost_tracking", &CostTerms::tracking},
    {"cost_heading", &CostTerms::heading},
    {"cost_saturation", &CostTerms::saturation},
    {"cost_chattering", &CostTerms::chattering},
    {"cost_constraint", &CostTerms::constraint},
    {"cost_failure", &CostTerms::failure},
}};

}  // namespace

std::span<const MetricColumn> metric_columns() { return kMetricColumns; }

std::span<const CostTermColumn> cost_term_columns() { return kCostTermColumns; }

std::string gain_column(std::string_view gain) { return "gain_" + std::string(gain); }

}  // namespace quadtune
