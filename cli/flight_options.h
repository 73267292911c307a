// The options that describe a flight: plant, gains, trajectory, mismatch, disturbances,
// simulation settings and seed. Shared by simulate, tune and sweep; accepted on the command line
// and in --config files under the same names.
#pragma once

#include <optional>
#include <string>
#include <vector>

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

// The longest flight (last waypoint plus hold), the farthest waypoint and the largest yaw: beyond
// these a flight is no longer a flight of this vehicle, and step counts would overflow.
inline constexpr double kMaxFlightSeconds = 3600.0;
inline constexpr double kMaxWaypointDistanceM = 1000.0;
inline constexpr double kMaxWaypointYawRad = 1000.0;  // 159 turns.

// "" or why `waypoints` are not those of a flight: times in [0, kMaxFlightSeconds], coordinates
// within kMaxWaypointDistanceM and yaws within kMaxWaypointYawRad; the message names the
// waypoint.
std::string waypoint_limits_problem(const std::vector<Waypoint>& waypoints);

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

// The options that fly the published set as tune and pareto fly it (the published gains of the
// seed's law on the seed's structure) on top of `vm`'s, a config file's among them: "--gains
// published", then --controller seed, each of the 14 gains `vm` gives at its published value and
// the structure fields it gives at the seed's (seed_structure_arguments). "" when `vm` changes
// none of them. A law's own gains in `vm` are not undone: flying them with the seed's law is then
// a usage error that names them.
std::string published_set_arguments(const po::variables_map& vm);

// Reads a gains file (the 14 keys kp ... b4, each once); throws UsageError naming the file.
Gains read_gains_file(const std::string& path);

// "kp = 40\n..." in index order, loadable by --gains and --config.
std::string format_gains_ini(const Gains& gains, const std::vector<std::string>& comment_lines);

// "t,x,y,z[,yaw]; t,x,y,z[,yaw]; ..." -> waypoints; throws UsageError.
std::vector<Waypoint> parse_waypoints(const std::string& text);

}  // namespace quadtune
