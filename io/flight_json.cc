#include "io/flight_json.h"

#include "io/json.h"
#include "io/plant_file.h"
#include "core/build_info.h"

namespace quadtune {

std::string flight_json(const FlightSetup& setup, const RolloutResult& r, const Evaluation& e) {
  const Metrics& m = r.metrics;
  const CostTerms& cost = e.terms;
  JsonObject json;
  json.add("status", to_string(r.status))
      .add("failure_reason", to_string(r.reason))
      .add("failure_time_s", r.failure_time_s)
      .add("description", describe(r, setup.options.limits))
      .add("plant", setup.plant_name)
      .add("dynamics", plant_dynamics_name(setup.scenario.plant))
      .add("gains_source", setup.gains_source)
      .add_raw("gains", gains_json(setup.gains))
      .add("seed", setup.scenario.seed)
      .add("flight_duration_s", r.flight_duration_s)
      .add("flown_time_s", m.flown_time_s)
      .add("rms_position_error_m", m.rms_position_error_m)
      .add("max_position_error_m", m.max_position_error_m)
      .add("rms_error_x_m", m.rms_axis_error_m.x())
      .add("rms_error_y_m", m.rms_axis_error_m.y())
      .add("rms_error_z_m", m.rms_axis_error_m.z())
      .add("rms_attitude_error_rad", m.rms_attitude_error_rad)
      .add("rms_yaw_error_rad", m.rms_yaw_error_rad)
      .add("saturation_fraction", m.saturation_fraction)
      .add("peak_rotor_speed_rad_s", m.peak_rotor_speed_rad_s)
      .add("final_rotor_speed_rad_s", m.final_rotor_speed_rad_s)
      .add("chattering", m.chattering_rad_s2)
      .add("control_effort_rad_s", m.control_effort_rad_s)
      .add("commanded_tilt_p99_deg", m.commanded_tilt_p99_deg)
      .add("commanded_tilt_max_deg", m.commanded_tilt_max_deg)
      .add("commanded_tilt_over_limit_fraction", m.commanded_tilt_over_limit_fraction)
      .add("commanded_tilt_over_peak_fraction", m.commanded_tilt_over_peak_fraction)
      .add("max_yaw_error_rad", m.max_yaw_error_rad)
      .add("yaw_error_over_limit_fraction", m.yaw_error_over_limit_fraction)
      .add("max_heading_error_deg", setup.options.max_heading_error_rad * 57.29577951308232)
      .add("max_commanded_tilt_deg", setup.options.max_commanded_tilt_rad * 57.29577951308232)
      .add("max_commanded_tilt_peak_deg",
           setup.options.max_commanded_tilt_peak_rad * 57.29577951308232)
      .add("cost", e.cost)
      .add("cost_tracking", cost.tracking)
      .add("cost_heading", cost.heading)
      .add("cost_saturation", cost.saturation)
      .add("cost_chattering", cost.chattering)
      .add("cost_constraint", cost.constraint)
      .add("cost_failure", cost.failure)
      .add("cost_nominal_saturation_excess", e.nominal_excess)
      .add("revision", kGitRevision);
  return json.str();
}

}  // namespace quadtune
