// The flight every benchmark times, in `quadtune bench` and in the Google Benchmark target alike:
// the handout's trajectory without the hold (65 s), 1 kHz control, 1 ms RK4 steps, the published
// gains, with kd = 5 on the design plant (where the published kd diverges, reference sheet);
// noise-free, or with the odometry noise a tune assumes.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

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

// `count` copies of one flight, copy i on noise seed 1 + i (a candidate's plants, a validation:
// each lane draws its own deviates), with the inputs that fly them.
struct OwnSeedFlights {
  std::vector<BenchmarkFlight> flights;
  std::vector<RolloutInputs> inputs;
  std::vector<const RolloutInputs*> batch;

  OwnSeedFlights(const BenchmarkFlight& flight, std::size_t count) : flights(count, flight) {
    for (std::size_t i = 0; i < count; ++i) flights[i].scenario.seed = 1 + i;
    for (const BenchmarkFlight& f : flights) inputs.push_back(f.inputs());
    for (const RolloutInputs& in : inputs) batch.push_back(&in);
  }
  OwnSeedFlights(const OwnSeedFlights&) = delete;  // batch points into inputs, inputs into flights.
  OwnSeedFlights& operator=(const OwnSeedFlights&) = delete;
};

}  // namespace quadtune
