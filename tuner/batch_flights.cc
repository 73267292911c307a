#include "tuner/batch_flights.h"

#include <stdexcept>

#include "tuner/flight_runner.h"

namespace quadtune {

std::vector<RolloutResult> fly_flights(const FlightCommon& common,
                                       const std::vector<FlightCase>& flights, int threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  const long n = static_cast<long>(flights.size());
  std::vector<RolloutResult> results(n);
  std::vector<RolloutInputs> inputs;
  inputs.reserve(n);
  for (const FlightCase& f : flights) {
    inputs.push_back({common.model, f.gains, common.trajectory, f.scenario, f.options,
                      common.crazys, common.plant_vehicle});
  }
  std::vector<const RolloutInputs*> pointers(n);
  for (long i = 0; i < n; ++i) pointers[i] = &inputs[i];
  // Neighbours share lanes where they share the plant kind and the simulation options.
  fly_rollouts(pointers.data(), pointers.size(), results.data(), threads);
  return results;
}

}  // namespace quadtune
