// Flies a list of independent flights in parallel, each with its own gains, scenario and
// simulation options (the Evaluator flies candidates x one fixed scenario set; a sweep also
// varies the plant, the disturbances and the control rate from point to point).
//
// Determinism: a flight's result depends only on its inputs (its scenario carries its seed; lanes
// are bit-identical to single flights), and results land in the slot of their flight, so they
// are bit-identical for every thread count.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "core/gains.h"
#include "core/trajectory.h"
#include "core/vehicle.h"
#include "sim/rollout.h"

namespace quadtune {

struct FlightCase {
  Gains gains;
  Scenario scenario;
  SimulationOptions options;
  // The flight's own trajectory, or null: the batch's (FlightCommon::trajectory).
  std::shared_ptr<const QuinticTrajectory> trajectory = nullptr;
};

// What every flight of a batch shares: the controller's model, the trajectory, the CrazyS
// constants, the plant's vehicle.
struct FlightCommon {
  VehicleParams model = crazyflie2();
  QuinticTrajectory trajectory = default_trajectory();
  CrazySExtras crazys;
  std::optional<VehicleParams> plant_vehicle;  // None: the model.
};

// result[i] is flights[i] flown. `threads` >= 1 (OpenMP, the calling thread included). Inputs must
// be valid (validate() them first); rethrows the first exception a flight threw (the first in
// the order flown). Lanes share a trajectory, so the flights are flown grouped by trajectory (equal
// waypoints), each group in the order of its first flight and its flights in their own order;
// where all share one, in the order given.
std::vector<RolloutResult> fly_flights(const FlightCommon& common,
                                       const std::vector<FlightCase>& flights, int threads);

}  // namespace quadtune
