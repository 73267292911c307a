#include "io/flight_options.h"

#include <filesystem>

#include <fmt/format.h>

#include "io/flight_reference.h"
#include "io/gain_options.h"
#include "io/option_values.h"
#include "io/plant_file.h"
#include "io/usage_error.h"
#include "core/file_checks.h"
#include "core/trajectory_spec.h"
#include "sim/disturbances.h"
#include "sim/rollout.h"

namespace quadtune {

namespace {

constexpr double kRadPerDeg = 0.017453292519943295;

// A file is named by its absolute path, as it is read, and must be readable then: config.ini
// and scenario.ini name the same file from any folder, and a file that has gone is reported
// where its name was read (the option, or the config file and line).
auto readable_file(const char* kind) {
  return [kind](const std::string& token, std::string& value) {
    if (std::string reason = unreadable_file_reason(token); !reason.empty()) {
      return fmt::format("{} {} {}", kind, quote(token), reason);
    }
    value = std::filesystem::absolute(token).lexically_normal().string();
    return std::string();
  };
}

// --plant, --plant-file, --model-file, --gains, --trajectory, --waypoints, --time-scale and
// --seed.
void add_plant_and_reference_options(po::options_description& d) {
  const auto gains_check = [gains_file = readable_file("gains file")](const std::string& token,
                                                                      std::string& value) {
    if (token.empty()) {
      return std::string("must be 'published' or a gains file (INI with kp ... b4)");
    }
    return token == "published" ? std::string() : gains_file(token, value);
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
    ("plant-file", text(readable_file("plant file")),
     "plant file: every plant parameter as key = value (plants/*.ini)")
    ("model-file", text(readable_file("model file")),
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
    ("seed", unsigned_text()->default_value("0"), "seed of every random stream");
  // clang-format on
}

// The plant's mismatch, the wind, the odometry noise and the control delay.
void add_mismatch_and_disturbance_options(po::options_description& d) {
  const OdometryNoise noise;
  const WindConfig wind;
  const Range scale = Range::closed(0.01, 100.0);  // A hundredth to a hundred times the model.
  const Range speed = Range::closed(-100.0, 100.0);
  const Range sigma = Range::closed(0.0, 1000.0);
  // clang-format off
  d.add_options()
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
     "commands reach the motors this many control periods late");
  // clang-format on
}

// The simulation settings, the cost's constraints and the failure limits.
void add_simulation_options(po::options_description& d) {
  const SimulationOptions sim;
  const FailureLimits limits;
  const auto tilt_limit_check = [](const std::string& token, std::string&) {
    double v = 0.0;
    return token == "vehicle" || (parse_number(token, v) && v > 0.0 && v <= 90.0)
               ? std::string()
               : std::string("must be 'vehicle' or a number in (0, 90] (degrees)");
  };
  // clang-format off
  d.add_options()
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
}

}  // namespace

po::options_description flight_options() {
  po::options_description d("Flight");
  add_plant_and_reference_options(d);
  add_mismatch_and_disturbance_options(d);
  add_simulation_options(d);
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

}  // namespace quadtune
