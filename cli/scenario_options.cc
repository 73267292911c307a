#include "cli/scenario_options.h"

#include <stdexcept>

#include <fmt/format.h>

#include "cli/usage_error.h"

namespace quadtune {

po::options_description scenario_set_options(int default_count) {
  const PerturbationRanges r;
  const Range half_range = Range::closed_open(0.0, 1.0);
  po::options_description d("Scenarios");
  // clang-format off
  d.add_options()
    ("scenarios", integer(1, kMaxScenarios)->default_value(default_count),
     "plants per evaluation: 1 is the nominal plant, 2 adds it with a Crazyflie's sensor noise, "
     "more add perturbed copies")
    ("aggregate", one_of({"mean", "worst", "cvar"})->default_value("mean"),
     "combine scenario costs by mean, worst or cvar")
    ("cvar-alpha", number(Range::open_closed(0.0, 1.0))->default_value(0.25),
     "share of worst scenarios CVaR averages")
    ("perturb-mass", number(half_range)->default_value(r.mass), "mass half-range (relative)")
    ("perturb-inertia", number(half_range)->default_value(r.inertia), "inertia half-range")
    ("perturb-thrust-coefficient", number(half_range)->default_value(r.thrust_coefficient),
     "kF half-range")
    ("perturb-moment-coefficient", number(half_range)->default_value(r.moment_coefficient),
     "kM half-range")
    ("perturb-motor-time-constant", number(half_range)->default_value(r.motor_time_constant),
     "motor time constant half-range")
    ("perturb-wind", number(Range::closed(0.0, 100.0))->default_value(r.max_wind_m_s),
     "largest steady horizontal wind (m/s)")
    ("perturb-gust", number(Range::closed(0.0, 100.0))->default_value(r.max_gust_intensity_m_s),
     "largest gust intensity (m/s)")
    ("perturb-control-delay", integer(0, kMaxControlDelaySteps)->default_value(r.max_control_delay_steps),
     "largest control delay (control periods, uniform from 0; Gazebo's motor plugin lags one "
     "step)")
    ("perturb-sensor-noise", number(Range::closed(0.0, 100.0))->default_value(r.sensor_noise),
     "scale of a Crazyflie's sensor noise (0.5 mm, 5 mm/s, 1 mrad, 5 mrad/s) added to every "
     "scenario but the nominal one; 0 for none");
  // clang-format on
  return d;
}

ScenarioSetOptions read_scenario_set_options(const po::variables_map& vm) {
  // The checked option types have range-checked every value as it was parsed; these checks
  // repeat the ranges for callers that fill `vm` another way.
  ScenarioSetOptions s;
  s.count = vm["scenarios"].as<int>();
  if (s.count < 1 || s.count > kMaxScenarios) {
    throw UsageError(fmt::format("option 'scenarios' = {}: must be an integer in [1, {}]", s.count,
                                 kMaxScenarios));
  }
  PerturbationRanges& r = s.ranges;
  r.mass = vm["perturb-mass"].as<double>();
  r.inertia = vm["perturb-inertia"].as<double>();
  r.thrust_coefficient = vm["perturb-thrust-coefficient"].as<double>();
  r.moment_coefficient = vm["perturb-moment-coefficient"].as<double>();
  r.motor_time_constant = vm["perturb-motor-time-constant"].as<double>();
  r.max_wind_m_s = vm["perturb-wind"].as<double>();
  r.max_gust_intensity_m_s = vm["perturb-gust"].as<double>();
  r.max_control_delay_steps = vm["perturb-control-delay"].as<int>();
  r.sensor_noise = vm["perturb-sensor-noise"].as<double>();
  try {
    validate(r);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("option {}", e.what()));
  }
  const std::string aggregate = vm["aggregate"].as<std::string>();
  try {
    s.aggregate = parse_aggregate(aggregate);
  } catch (const std::invalid_argument&) {
    throw UsageError(fmt::format("option 'aggregate' = {}: must be 'mean', 'worst' or 'cvar'",
                                 quote(aggregate)));
  }
  s.cvar_alpha = vm["cvar-alpha"].as<double>();
  if (!(s.cvar_alpha > 0.0 && s.cvar_alpha <= 1.0)) {
    throw UsageError(
        fmt::format("option 'cvar-alpha' = {}: must be a number in (0, 1]", s.cvar_alpha));
  }
  return s;
}

}  // namespace quadtune
