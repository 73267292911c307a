// A flight built from its options (io/flight_options.h): the controller's model, the gains, the
// reference, the plant with its mismatch and disturbances, and the simulation settings, each
// checked against the others; a UsageError names the option whose value does not fit.
#pragma once

#include <optional>
#include <string>

#include <boost/program_options.hpp>

#include "core/gains.h"
#include "core/trajectory.h"
#include "core/vehicle.h"
#include "sim/rollout.h"

namespace quadtune {

namespace po = boost::program_options;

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

// Reads and validates every flight option; throws UsageError naming the offending option.
FlightSetup read_flight_setup(const po::variables_map& vm);

// The plant and the reference for a report: "crazyflie flying circle:radius=1", "plant.ini
// flying the --waypoints", "crazys flying handout".
std::string flight_description(const FlightSetup& setup);

}  // namespace quadtune
