// A batch of rollouts as bytes, for another process of the same binary (an MPI rank), and the
// results back. The pieces flights share by reference (the controller's model, the trajectory)
// travel once per batch; each flight carries its gains, scenario, simulation options and CrazyS
// constants. Values travel as their bytes: the processes of a job run one binary on one kind of
// machine, and a value copied byte for byte flies bit for bit the same.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/gains.h"
#include "core/trajectory.h"
#include "core/vehicle.h"
#include "sim/rollout.h"

namespace quadtune {

std::vector<char> encode_flights(const RolloutInputs* const* inputs, std::size_t count);

// The flights of encode_flights' bytes, owned here; inputs()[i] is flight i.
class DecodedFlights {
 public:
  // Throws std::runtime_error when the bytes are not a whole batch.
  explicit DecodedFlights(std::span<const char> bytes);
  DecodedFlights(const DecodedFlights&) = delete;
  DecodedFlights& operator=(const DecodedFlights&) = delete;

  const RolloutInputs* const* inputs() const { return pointers_.data(); }
  std::size_t size() const { return pointers_.size(); }

  struct Flight {
    Gains gains;
    Scenario scenario;
    SimulationOptions options;
    CrazySExtras crazys;
    std::uint32_t model = 0, trajectory = 0;  // Indices into the shared pieces.
    // Index of the plant's vehicle among the batch's plant vehicles; kModelPlant: the model.
    std::uint32_t plant = kModelPlant;
  };
  static constexpr std::uint32_t kModelPlant = 0xffffffffu;

 private:
  std::vector<VehicleParams> models_;
  std::vector<VehicleParams> plants_;
  std::vector<QuinticTrajectory> trajectories_;
  std::vector<Flight> flights_;
  std::vector<RolloutInputs> inputs_;
  std::vector<const RolloutInputs*> pointers_;
};

// Results as bytes and back (decode throws std::runtime_error unless `bytes` holds `count`).
std::vector<char> encode_results(std::span<const RolloutResult> results);
void decode_results(std::span<const char> bytes, RolloutResult* results, std::size_t count);

}  // namespace quadtune
