// Flies the seed's published gains on the CrazyS plant through the installed library and prints
// the status, the RMS position error and the cost as `quadtune simulate --json` names them; exits
// 0 when the flight is ok and the shipped crazys preset (quadtune::io) is the model it flew.
#include <fmt/format.h>

#include "core/gains.h"
#include "core/trajectory.h"
#include "core/vehicle.h"
#include "io/plant_file.h"
#include "sim/rollout.h"
#include "tuner/cost.h"
#include "tuner/evaluator.h"

int main() {
  using namespace quadtune;
  const VehicleParams model = crazyflie2();
  const Gains gains = published_gains();
  const QuinticTrajectory trajectory = default_trajectory();
  const Scenario scenario;  // CrazyS, no mismatch, wind or noise, seed 0.
  const SimulationOptions options;
  const RolloutResult result = fly({model, gains, trajectory, scenario, options});
  // Priced as tune prices the nominal flight, with its default weights and constraints (the
  // nominal saturation budget included).
  const Evaluation cost = judge(gains, {&result, 1}, CostWeights{}, Aggregate::kMean, 1.0);
  fmt::print("\"status\": \"{}\"\n\"rms_position_error_m\": {}\n\"cost\": {}\n",
             to_string(result.status), result.metrics.rms_position_error_m, cost.cost);
  const PlantDescription preset = plant_preset("crazys");
  const bool preset_is_model = preset.vehicle.mass_kg == model.mass_kg &&
                               preset.vehicle.thrust_coefficient == model.thrust_coefficient &&
                               preset.vehicle.moment_coefficient_m == model.moment_coefficient_m;
  if (!preset_is_model) fmt::print(stderr, "the crazys preset is not crazyflie2()\n");
  return result.status == RolloutStatus::kOk && preset_is_model ? 0 : 1;
}
