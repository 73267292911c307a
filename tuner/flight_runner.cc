#include "tuner/flight_runner.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <stdexcept>
#include <vector>

#include <omp.h>

namespace quadtune {

namespace {

std::atomic<FlightRunner*> g_runner{nullptr};

}  // namespace

void fly_here(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results,
              int threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  const long n = static_cast<long>(count);
  const long width = static_cast<long>(kBatchWidth);
  const long groups = (n + width - 1) / width;
  std::vector<std::exception_ptr> errors(groups);
  // Every group writes only its own slots.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (long g = 0; g < groups; ++g) {
    const long begin = g * width;
    try {
      fly_batch(inputs + begin, static_cast<std::size_t>(std::min(width, n - begin)),
                results + begin);
    } catch (...) {
      errors[g] = std::current_exception();
    }
  }
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

void install_flight_runner(FlightRunner* runner) { g_runner.store(runner); }

void fly_rollouts(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results,
                  int threads) {
  if (FlightRunner* runner = g_runner.load()) {
    runner->fly(inputs, count, results, threads);
  } else {
    fly_here(inputs, count, results, threads);
  }
}

}  // namespace quadtune
