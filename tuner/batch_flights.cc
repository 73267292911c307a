#include "tuner/batch_flights.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "tuner/flight_runner.h"

namespace quadtune {

namespace {

// The order to fly `flights` in: grouped by trajectory, each group where its first flight is.
std::vector<std::size_t> order_by_trajectory(const FlightCommon& common,
                                             const std::vector<FlightCase>& flights) {
  std::vector<const QuinticTrajectory*> distinct;  // One of each trajectory, in order of first use.
  std::vector<std::size_t> group(flights.size());
  for (std::size_t i = 0; i < flights.size(); ++i) {
    const QuinticTrajectory& t = flights[i].trajectory ? *flights[i].trajectory : common.trajectory;
    std::size_t g = 0;
    while (g < distinct.size() && !same_waypoints(*distinct[g], t)) ++g;
    if (g == distinct.size()) distinct.push_back(&t);
    group[i] = g;
  }
  std::vector<std::size_t> order(flights.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return group[a] < group[b]; });
  return order;
}

}  // namespace

std::vector<RolloutResult> fly_flights(const FlightCommon& common,
                                       const std::vector<FlightCase>& flights, int threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  const std::size_t n = flights.size();
  const std::vector<std::size_t> order = order_by_trajectory(common, flights);
  std::vector<RolloutInputs> inputs;
  inputs.reserve(n);
  for (const std::size_t i : order) {
    const FlightCase& f = flights[i];
    inputs.push_back({common.model, f.gains, f.trajectory ? *f.trajectory : common.trajectory,
                      f.scenario, f.options, common.crazys, common.plant_vehicle});
  }
  std::vector<const RolloutInputs*> pointers(n);
  for (std::size_t k = 0; k < n; ++k) pointers[k] = &inputs[k];
  // Neighbours share lanes where they share the plant kind, the simulation options and the
  // trajectory.
  std::vector<RolloutResult> flown(n);
  fly_rollouts(pointers.data(), pointers.size(), flown.data(), threads);
  std::vector<RolloutResult> results(n);
  for (std::size_t k = 0; k < n; ++k) results[order[k]] = flown[k];
  return results;
}

}  // namespace quadtune
