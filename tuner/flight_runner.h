// Where a batch of independent rollouts is flown: on this process's OpenMP threads, or spread
// over the processes of an MPI job (cluster/mpi_flight_runner.h). The Evaluator and the sweep's
// flights come here, so the optimisers and the commands do not know how many processes fly.
//
// Determinism: a rollout's result depends only on its inputs (its scenario carries its seed, and
// lanes are bit-identical to single flights), and every runner returns results[i] for inputs[i].
// So the results are bit-identical for every number of processes and threads.
#pragma once

#include <cstddef>

#include "sim/rollout.h"

namespace quadtune {

class FlightRunner {
 public:
  virtual ~FlightRunner() = default;
  // results[i] = inputs[i] flown, for i < count. Neighbours that can share lanes (kBatchWidth)
  // should be neighbours in `inputs`. `threads` >= 1 is the OpenMP threads of each process.
  // Inputs must be valid; throws what a flight threw (the first in input order).
  virtual void fly(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results,
                   int threads) = 0;
};

// Flies in this process: groups of kBatchWidth neighbours in lanes on `threads` OpenMP threads,
// the calling thread included, scheduled dynamically (flights that fail end early, so groups are
// uneven). Rethrows the first exception a group threw, in input order.
void fly_here(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results,
              int threads);

// The runner every batch of the process goes to: one installed by the program (an MPI job's,
// installed by main for the whole run, since the layout of processes is a property of the launch
// rather than of a command), else fly_here.
void install_flight_runner(FlightRunner* runner);  // nullptr: fly_here again.
void fly_rollouts(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results,
                  int threads);

}  // namespace quadtune
