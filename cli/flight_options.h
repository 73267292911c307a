// The options that describe a flight: plant, gains, trajectory, mismatch, disturbances,
// simulation settings and seed. Shared by simulate, tune and sweep; accepted on the command line
// and in --config files under the same names. Includes, for its includers, cli/gain_options.h
// (gains files, the published set's arguments) and cli/flight_reference.h (waypoints and a
// flight's limits).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cli/flight_reference.h"
#include "cli/gain_options.h"
#include "cli/option_parsing.h"
#include "core/gains.h"
#include "core/trajectory.h"
#include "core/vehicle.h"
#include "sim/rollout.h"

namespace quadtune {

struct FlightSetup {
  VehicleParams model;  // The controller's model of the vehicle (--model-file).
  Gains gains;
  std::string
      gains_source;  // "published", a file name, with "+ overrides" when options changed it.
  // The reference flown: the waypoints of --trajectory or --waypoints (`unscaled_trajectory`),
  // every time multiplied by --time-scale (`time_scale`; a sweep's time-scale axis replaces it).
  std::optional<QuinticTrajectory> trajectory;
  std::optional<QuinticTrajectory> unscaled_trajectory;
  double time_scale = 1.0;
  Scenario scenario;
  SimulationOptions options;
  CrazySExtras crazys;
  // The plant (--plant, --plant-file): its vehicle before mismatch and its name, a preset's or
  // the file's; its dynamics are scenario.plant.
  std::optional<VehicleParams> plant_vehicle;
  std::string plant_name = "crazys";
  // The reference for people: the --trajectory spec, "the --waypoints" or "handout" (the
  // default), with " at time scale X" when --time-scale is not 1.
  std::string trajectory_name = "handout";
};

// --plant, --plant-file, --model-file, --gains, --kp ... --b4, --trajectory, --waypoints,
// --time-scale, --seed, mismatch,
// disturbances, simulation. The odometry noise defaults to none, as CrazyS's odometry has (the
// seed's condition); the scenario sets of tune and sweep add sensor noise to the plants they
// perturb.
po::options_description flight_options();

// The --help block that lists every trajectory spec with its keys at their defaults.
std::string trajectory_specs_help();

// Reads and validates every flight option; throws UsageError naming the offending option.
FlightSetup read_flight_setup(const po::variables_map& vm);

// The plant and the reference for a report: "crazyflie flying circle:radius=1", "plant.ini
// flying the --waypoints", "crazys flying handout".
std::string flight_description(const FlightSetup& setup);

}  // namespace quadtune
