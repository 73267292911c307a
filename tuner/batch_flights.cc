#include "tuner/batch_flights.h"

#include <algorithm>
#include <exception>
#include <stdexcept>

#include <omp.h>

namespace quadtune {

std::vector<RolloutResult> fly_flights(const FlightCommon& common,
                                       const std::vector<FlightCase>& flights, int threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  const long n = static_cast<long>(flights.size());
  std::vector<RolloutResult> results(n);
  std::vector<std::exception_ptr> errors(n);
  std::vector<RolloutInputs> inputs;
  inputs.reserve(n);
  for (const FlightCase& f : flights) {
    inputs.push_back({common.model, f.gains, common.trajectory, f.scenario, f.options,
                      common.crazys, common.plant_vehicle});
  }
  std::vector<const RolloutInputs*> pointers(n);
  for (long i = 0; i < n; ++i) pointers[i] = &inputs[i];
  // Groups of kBatchWidth neighbours are flown in lanes where they share the plant kind and the
  // simulation options (fly_batch flies the others one by one, with identical results); dynamic
  // scheduling balances groups whose flights end early. Every flight writes only its own slot.
  const long width = static_cast<long>(kBatchWidth);
  const long groups = (n + width - 1) / width;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long g = 0; g < groups; ++g) {
    const long begin = g * width, count = std::min(width, n - begin);
    try {
      fly_batch(&pointers[begin], static_cast<std::size_t>(count), &results[begin]);
    } catch (...) {
      errors[begin] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return results;
}

}  // namespace quadtune
