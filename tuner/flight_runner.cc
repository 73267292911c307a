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

std::size_t groups_of(std::size_t count, std::size_t width) { return (count + width - 1) / width; }

}  // namespace

std::size_t lane_group_width(std::size_t count, long workers) {
  const std::size_t n_workers = static_cast<std::size_t>(std::max(1L, workers));
  if (groups_of(count, kBatchWidth) >= n_workers) return kBatchWidth;
  if (count <= n_workers) return 1;
  if (groups_of(count, kNarrowBatchWidth) <= n_workers) return kNarrowBatchWidth;
  // More half-width groups than workers: some would fly two, longer than one full group.
  return kBatchWidth;
}

std::vector<std::size_t> block_bounds(std::size_t count, int parts, int threads) {
  if (parts < 1 || threads < 1) throw std::invalid_argument("parts and threads must be >= 1");
  const std::size_t width = lane_group_width(count, static_cast<long>(parts) * threads);
  const std::size_t groups = groups_of(count, width);
  std::vector<std::size_t> bounds(parts + 1);
  for (int p = 0; p <= parts; ++p) {
    bounds[p] = std::min(count, groups * static_cast<std::size_t>(p) / parts * width);
  }
  return bounds;
}

void fly_here(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results,
              int threads) {
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
  const long n = static_cast<long>(count);
  const long width = static_cast<long>(lane_group_width(count, threads));
  const long groups = (n + width - 1) / width;
  std::vector<std::exception_ptr> errors(groups);
  // No more threads than groups: a thread with nothing to fly would only spin at the region's
  // end, on a core the flying thread or another process could use; one group flies on the
  // calling thread alone. Every group writes only its own slots, so the team's size changes no
  // result.
  const int team = static_cast<int>(std::min<long>(threads, groups));
#pragma omp parallel for schedule(dynamic, 1) num_threads(team) if (team > 1)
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
