#include "cli/flight_options.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "cli/controller_options.h"
#include "cli/flight_reference.h"
#include "cli/gain_options.h"
#include "cli/plant_file.h"
#include "cli/structure_options.h"
#include "cli/usage_error.h"
#include "core/file_checks.h"
#include "core/text_fields.h"
#include "core/trajectory_spec.h"

namespace quadtune {

namespace {

constexpr double kRadPerDeg = 0.017453292519943295;

}  // namespace

po::options_description flight_options() {
  const OdometryNoise noise;
  po::options_description d("Flight");
  const SimulationOptions sim;
  const FailureLimits limits;
  const WindConfig wind;
  const Range scale = Range::closed(0.01, 100.0);  // A hundredth to a hundred times the model.
  const Range speed = Range::closed(-100.0, 100.0);
  const Range sigma = Range::closed(0.0, 1000.0);
  // A file is named by its absolute path, as it is read, and must be readable then: config.ini
  // and scenario.ini name the same file from any folder, and a file that has gone is reported
  // where its name was read (the option, or the config file and line).
  const auto file_check = [](const char* kind) {
    return [kind](const std::string& token, std::string& value) {
      if (std::string reason = unreadable_file_reason(token); !reason.empty()) {
        return fmt::format("{} {} {}", kind, quote(token), reason);
      }
      value = std::filesystem::absolute(token).lexically_normal().string();
      return std::string();
    };
  };
  const auto gains_check = [gains_file = file_check("gains file")](const std::string& token,
                                                                   std::string& value) {
    if (token.empty()) {
      return std::string("must be 'published' or a gains file (INI with kp ... b4)");
    }
    return token == "published" ? std::string() : gains_file(token, value);
  };
  const auto tilt_limit_check = [](const std::string& token, std::string&) {
    double v = 0.0;
    return token == "vehicle" || (parse_number(token, v) && v > 0.0 && v <= 90.0)
               ? std::string()
               : std::string("must be 'vehicle' or a number in (0, 90] (degrees)");
  };
  const auto waypoints_check = [](const std::string& token, std::string&) {
    return waypoints_problem(token, nullptr);
  };
  // The spec as people wrote it, but a file's path made absolute: config.ini and scenario.ini
  // then name the same file from any folder.
  const auto trajectory_check = [](const std::string& token, std::string& value) {
    const std::string problem = trajectory_spec_problem(token);
    if (problem.empty()) value = with_absolute_path(token);
    return problem;
  };
  const std::string trajectory_help = fmt::format(
      "the reference, NAME[:KEY=VALUE]...: {} (default handout, the course handout's 65 s); "
      "every key and its default under Trajectories below",
      fmt::join(trajectory_names(), ", "));
  // clang-format off
  d.add_options()
    ("plant", one_of(plant_preset_names()),
     "plant preset (default crazys): crazys (the Gazebo plant the seed was tuned on), design "
     "(eqs 1-6), crazyflie (a real Crazyflie, published identification), crazys-multibody "
     "(crazys with Gazebo's multibody corrections); plants/*.ini hold them")
    ("plant-file", text(file_check("plant file")),
     "plant file: every plant parameter as key = value (plants/*.ini)")
    ("model-file", text(file_check("model file")),
     "the controller's model of the vehicle: a plant file or its model keys (default: the "
     "handout's Crazyflie, the design preset's values)")
    ("gains", text(gains_check)->default_value("published"),
     "start gains: 'published' or a gains file (INI with kp ... b4)")
    ("trajectory", text(trajectory_check), trajectory_help.c_str())
    ("waypoints", text(waypoints_check),
     "the reference as waypoints instead of --trajectory: 't,x,y,z[,yaw]; ...' (s, m, rad)")
    ("time-scale", number(Range::closed(kMinTimeScale, kMaxTimeScale)),
     "every waypoint time of the trajectory flown multiplied by this (default 1; 0.5 flies it "
     "twice as fast; --hold is not scaled)")
    ("seed", unsigned_text()->default_value("0"), "seed of every random stream")
    ("mass-scale", number(scale)->default_value(1.0), "plant mass / model mass")
    ("inertia-scale", number(scale)->default_value(1.0), "plant inertia / model inertia")
    ("thrust-coefficient-scale", number(scale)->default_value(1.0), "plant kF / model kF")
    ("moment-coefficient-scale", number(scale)->default_value(1.0), "plant kM / model kM")
    ("motor-time-constant-scale", number(scale)->default_value(1.0),
     "scale of both motor time constants (crazys)")
    ("wind-x", number(speed)->default_value(0.0), "mean wind, world x (m/s; crazys)")
    ("wind-y", number(speed)->default_value(0.0), "mean wind, world y (m/s; crazys)")
    ("wind-z", number(speed)->default_value(0.0), "mean wind, world z (m/s; crazys)")
    ("gust-intensity", number(Range::closed(0.0, 100.0))->default_value(0.0),
     "gust standard deviation per axis (m/s; crazys)")
    ("gust-time-constant",
     number(Range::open_closed(0.0, kMaxFlightSeconds))->default_value(wind.gust_time_constant_s),
     "gust correlation time (s)")
    ("noise-position", number(sigma)->default_value(noise.position_m),
     "odometry noise, position (m)")
    ("noise-velocity", number(sigma)->default_value(noise.velocity_m_s),
     "odometry noise, velocity (m/s)")
    ("noise-attitude", number(sigma)->default_value(noise.attitude_rad),
     "odometry noise, angles (rad)")
    ("noise-rate", number(sigma)->default_value(noise.rate_rad_s),
     "odometry noise, angle rates (rad/s)")
    ("control-delay", integer(0, kMaxControlDelaySteps)->default_value(0),
     "commands reach the motors this many control periods late")
    ("control-rate", number(Range::closed(0.1, 1e6))->default_value(sim.control_rate_hz),
     "controller rate (Hz); its period must be a whole number of plant steps")
    ("plant-step", number(Range::closed(1e-6, 0.1))->default_value(sim.plant_step_s),
     "RK4 step (s)")
    ("hold", number(Range::closed(0.0, kMaxFlightSeconds))->default_value(sim.hold_s),
     "flight time after the last waypoint (s)")
    ("max-commanded-tilt", text(tilt_limit_check)->default_value("40"),
     "commanded-tilt limit (deg, or 'vehicle': acos(1 / thrust-to-weight) of the controller's "
     "model, the tilt beyond which full thrust cannot hold the weight, 41.1 deg for the "
     "handout's Crazyflie), a constraint of the cost: the outer loop may command more in at most "
     "0.5 % of control steps; 90 turns it off")
    ("max-heading-error", number(Range::open_closed(0.0, 180.0))->default_value(180.0),
     "heading-error limit (deg), a constraint of the cost: |yaw - yaw reference| may exceed it in "
     "at most 0.5 % of control steps; 180 turns it off")
    ("max-commanded-tilt-peak", number(Range::open_closed(0.0, 90.0))->default_value(60.0),
     "commanded-tilt peak (deg), a constraint of the cost: never commanded in any control step; "
     "90 turns it off")
    ("max-position-error", number(Range::above(0.0))->default_value(limits.max_position_error_m),
     "a flight further than this from the reference has diverged (m)")
    ("max-tilt", number(Range::open_closed(0.0, 90.0))->default_value(limits.max_tilt_rad / kRadPerDeg),
     "a flight tilted more than this has diverged (deg)")
    ("max-impact-speed", number(Range::above(0.0))->default_value(limits.max_impact_speed_m_s),
     "touching the ground faster than this is a crash (m/s)")
    ("max-touchdown-height", number(Range::above(0.0))->default_value(limits.max_touchdown_height_m),
     "touching the ground while the reference is higher than this is a failure: landed (m)")
    ("max-runaway-time", number(Range::above(0.0))->default_value(limits.max_all_rotors_at_limit_s),
     "all rotors at a limit longer than this is a runaway (s)");
  // clang-format on
  d.add(gain_options());
  return d;
}

std::string trajectory_specs_help() {
  std::string text =
      "Trajectories (--trajectory SPEC): stop-and-go through waypoints, from the ground below the "
      "first\n(docs/simulate.md says what each flies); every key at its default:\n";
  for (const std::string& form : trajectory_spec_forms()) text += "  " + form + "\n";
  return text;
}

std::string flight_description(const FlightSetup& setup) {
  return fmt::format("{} flying {}", setup.plant_name, setup.trajectory_name);
}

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

  // The values were checked as they were parsed (option_parsing.h); what is left are the checks
  // that involve more than one option, and those of callers that filled `vm` themselves.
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

}  // namespace quadtune
