#include "io/flight_setup.h"

#include <stdexcept>

#include <fmt/format.h>

#include "io/controller_options.h"
#include "io/flight_reference.h"
#include "io/gain_options.h"
#include "io/option_values.h"
#include "io/plant_file.h"
#include "io/structure_options.h"
#include "io/usage_error.h"
#include "core/text_fields.h"

namespace quadtune {

namespace {

constexpr double kRadPerDeg = 0.017453292519943295;

// The plant of --plant or --plant-file and the controller's model of --model-file.
void read_plant(const po::variables_map& vm, FlightSetup& s) {
  if (vm.count("plant") && vm.count("plant-file")) {
    throw UsageError(fmt::format(
        "options 'plant' = {} and 'plant-file' = {} are both given: give a preset or a file",
        quote(vm["plant"].as<std::string>()), quote(vm["plant-file"].as<std::string>())));
  }
  const PlantDescription plant =
      vm.count("plant-file")
          ? read_plant_file(vm["plant-file"].as<std::string>())
          : plant_preset(vm.count("plant") ? vm["plant"].as<std::string>() : "crazys");
  s.scenario.plant = plant.dynamics;
  s.plant_vehicle = plant.vehicle;
  s.crazys = plant.crazys;
  s.plant_name = plant.name;
  if (vm.count("model-file")) s.model = read_model_file(vm["model-file"].as<std::string>());
}

// The gains of --gains and --controller, with the options that override them.
void read_gains(const po::variables_map& vm, FlightSetup& s) {
  const std::string gains = vm["gains"].as<std::string>();
  if (gains.empty()) {
    throw UsageError(
        "option 'gains' = '': must be 'published' or a gains file (INI with kp ... b4)");
  }
  const ControllerKind controller =
      vm.count("controller") ? read_controller_option(vm) : ControllerKind::kSeed;
  s.gains = default_gains(controller);
  if (gains != "published") {
    s.gains = read_gains_file(gains);
    s.gains_source = gains;
    if (s.gains.controller != controller) {
      throw UsageError(
          fmt::format("gains file {} is for the {} controller, not for the {} controller that "
                      "--controller names{}; fly it with --controller {}",
                      quote(gains), to_string(s.gains.controller), to_string(controller),
                      vm.count("controller") ? "" : " by default", to_string(s.gains.controller)));
    }
  }
  auto values = s.gains.to_array();
  bool overridden = false;
  for (int i = 0; i < kGainCount; ++i) {
    const std::string name(gain_names()[i]);
    if (vm.count(name)) {
      values[i] = vm[name].as<double>();
      overridden = true;
    }
  }
  assign_shared_gains(s.gains, values);
  if (apply_extra_gain_options(vm, s.gains)) overridden = true;
  if (apply_structure_options(vm, s.model, s.gains.structure)) overridden = true;
  if (overridden) s.gains_source += " + options";
}

// The seed, the plant's mismatch and the disturbances.
void read_scenario(const po::variables_map& vm, FlightSetup& s) {
  s.scenario.seed = parse_unsigned(vm["seed"].as<std::string>(), "seed");
  PlantMismatch& m = s.scenario.mismatch;
  m.mass_scale = vm["mass-scale"].as<double>();
  m.inertia_scale = vm["inertia-scale"].as<double>();
  m.thrust_coefficient_scale = vm["thrust-coefficient-scale"].as<double>();
  m.moment_coefficient_scale = vm["moment-coefficient-scale"].as<double>();
  m.motor_time_constant_scale = vm["motor-time-constant-scale"].as<double>();
  Disturbances& d = s.scenario.disturbances;
  d.wind.mean_m_s = {vm["wind-x"].as<double>(), vm["wind-y"].as<double>(),
                     vm["wind-z"].as<double>()};
  d.wind.gust_intensity_m_s = vm["gust-intensity"].as<double>();
  d.wind.gust_time_constant_s = vm["gust-time-constant"].as<double>();
  d.noise.position_m = vm["noise-position"].as<double>();
  d.noise.velocity_m_s = vm["noise-velocity"].as<double>();
  d.noise.attitude_rad = vm["noise-attitude"].as<double>();
  d.noise.rate_rad_s = vm["noise-rate"].as<double>();
  d.control_delay_steps = vm["control-delay"].as<int>();
}

// The simulation settings, the cost's constraints and the failure limits.
void read_simulation_options(const po::variables_map& vm, FlightSetup& s) {
  SimulationOptions& o = s.options;
  o.control_rate_hz = vm["control-rate"].as<double>();
  o.plant_step_s = vm["plant-step"].as<double>();
  o.hold_s = vm["hold"].as<double>();
  const std::string tilt_limit = vm["max-commanded-tilt"].as<std::string>();
  if (tilt_limit == "vehicle") {
    o.max_commanded_tilt_rad = sustainable_tilt_rad(s.model);
    if (!(o.max_commanded_tilt_rad > 0.0)) {
      throw UsageError(fmt::format(
          "option 'max-commanded-tilt' = 'vehicle': the controller's model cannot hold its weight "
          "at full thrust (thrust-to-weight {:.3g}), so no tilt is sustainable; give the limit in "
          "degrees or a model that can fly",
          thrust_to_weight(s.model)));
    }
  } else {
    double degrees = 0.0;
    if (!parse_number(tilt_limit, degrees) || !(degrees > 0.0 && degrees <= 90.0)) {
      throw UsageError(fmt::format(
          "option 'max-commanded-tilt' = {}: must be 'vehicle' or a number in (0, 90] (degrees)",
          quote(tilt_limit)));
    }
    o.max_commanded_tilt_rad = degrees * kRadPerDeg;
  }
  o.max_commanded_tilt_peak_rad = vm["max-commanded-tilt-peak"].as<double>() * kRadPerDeg;
  o.max_heading_error_rad = vm["max-heading-error"].as<double>() * kRadPerDeg;
  if (o.max_commanded_tilt_peak_rad < o.max_commanded_tilt_rad) {
    throw UsageError(fmt::format(
        "option 'max-commanded-tilt-peak' = {}: must be at least max-commanded-tilt = {} (deg)",
        vm["max-commanded-tilt-peak"].as<double>(), o.max_commanded_tilt_rad / kRadPerDeg));
  }
  o.limits.max_position_error_m = vm["max-position-error"].as<double>();
  const double max_tilt_deg = vm["max-tilt"].as<double>();
  if (!(max_tilt_deg > 0.0 && max_tilt_deg <= 90.0)) {
    throw UsageError(
        fmt::format("option 'max-tilt' = {}: must be a number in (0, 90] (degrees)", max_tilt_deg));
  }
  o.limits.max_tilt_rad = max_tilt_deg * kRadPerDeg;
  o.limits.max_impact_speed_m_s = vm["max-impact-speed"].as<double>();
  o.limits.max_touchdown_height_m = vm["max-touchdown-height"].as<double>();
  o.limits.max_all_rotors_at_limit_s = vm["max-runaway-time"].as<double>();
}

// The reference, at --time-scale, and the flight's length with --hold.
void read_reference(const po::variables_map& vm, FlightSetup& s) {
  const SimulationOptions& o = s.options;
  s.unscaled_trajectory.emplace(read_trajectory(vm));
  if (vm.count("time-scale")) s.time_scale = vm["time-scale"].as<double>();
  if (vm.count("trajectory")) s.trajectory_name = trim(vm["trajectory"].as<std::string>());
  if (vm.count("waypoints")) s.trajectory_name = "the --waypoints";
  if (s.time_scale != 1.0) s.trajectory_name += fmt::format(" at time scale {}", s.time_scale);
  try {
    s.trajectory.emplace(s.time_scale == 1.0 ? *s.unscaled_trajectory
                                             : time_scaled(*s.unscaled_trajectory, s.time_scale));
    if (const std::string problem = waypoint_limits_problem(s.trajectory->waypoints());
        !problem.empty()) {
      throw std::invalid_argument(problem);
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("option 'time-scale' = {}: {}", s.time_scale, e.what()));
  }
  const double end_time = s.trajectory->end_time();
  if (!(o.hold_s >= 0.0 && end_time + o.hold_s <= kMaxFlightSeconds)) {
    throw UsageError(fmt::format(
        "option 'hold' = {}: the flight, last waypoint at {} s plus the hold, must be at most {} s",
        o.hold_s, end_time, kMaxFlightSeconds));
  }
}

}  // namespace

FlightSetup read_flight_setup(const po::variables_map& vm) {
  FlightSetup s{.model = crazyflie2(),
                .gains = published_gains(),
                .gains_source = "published",
                .trajectory = std::nullopt,
                .unscaled_trajectory = std::nullopt,
                .time_scale = 1.0,
                .scenario = {},
                .options = {},
                .crazys = {},
                .plant_vehicle = std::nullopt,
                .plant_name = "crazys",
                .trajectory_name = "handout"};

  // The values were checked as they were parsed (io/option_values.h); what is left are the checks
  // that involve more than one option, and those of callers that filled `vm` themselves.
  read_plant(vm, s);
  read_gains(vm, s);
  read_scenario(vm, s);
  read_simulation_options(vm, s);
  read_reference(vm, s);
  try {
    validate(s.gains);
    validate(s.scenario.mismatch);
    validate(s.scenario.disturbances);
    validate(s.options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return s;
}

std::string flight_description(const FlightSetup& setup) {
  return fmt::format("{} flying {}", setup.plant_name, setup.trajectory_name);
}

}  // namespace quadtune
