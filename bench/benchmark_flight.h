// The flight every benchmark times, in `quadtune bench` and in the Google Benchmark target alike:
// the handout's trajectory without the hold (65 s), 1 kHz control, 1 ms RK4 steps, the published
// gains, with kd = 5 on the design plant (where the published kd diverges, reference sheet);
// noise-free, or with the odometry noise a tune assumes.
#pragma once

#include <cmath>

#include "sim/rollout.h"

namespace quadtune {

enum class BenchNoise { kNone, kTypicalOdometry };

struct BenchmarkFlight {
  VehicleParams model = crazyflie2();
  Gains gains = published_gains();
  QuinticTrajectory trajectory = default_trajectory();
  Scenario scenario;
  SimulationOptions options;

  explicit BenchmarkFlight(PlantKind plant, BenchNoise noise = BenchNoise::kNone) {
    scenario.plant = plant;
    options.hold_s = 0.0;
    if (plant == PlantKind::kDesign) gains.kd = 5.0;
    if (noise == BenchNoise::kTypicalOdometry) {
      scenario.disturbances.noise = crazyflie_sensor_noise();
    }
  }
  // Refers to this object's members: keep the flight alive while the inputs are flown.
  RolloutInputs inputs() const { return {model, gains, trajectory, scenario, options}; }
  long plant_steps() const { return std::lround(trajectory.end_time() / options.plant_step_s); }
};

}  // namespace quadtune
