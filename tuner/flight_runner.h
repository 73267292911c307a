// Where a batch of independent rollouts is flown: on this process's OpenMP threads, or spread
// over the processes of an MPI job (cluster/mpi_flight_runner.h). The Evaluator and the sweep's
// flights come here, so the optimisers and the commands do not know how many processes fly.
//
// Determinism: a rollout's result depends only on its inputs (its scenario carries its seed, and
// lanes are bit-identical to single flights), and every runner returns results[i] for inputs[i].
// So the results are bit-identical for every number of processes and threads.
#pragma once

#include <cstddef>
#include <vector>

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

// How many neighbours of a batch of `count` flights on `workers` (threads, or ranks x threads)
// fly together in lanes: kBatchWidth, unless that leaves workers idle. A narrower group flies in
// less time but at fewer flights per second, so a batch with fewer full groups than workers (a
// sequential optimiser's one candidate on the training plants) is cut into the narrowest groups
// that still give no worker more than one: one flight each when there are workers enough, else
// kNarrowBatchWidth. That cuts the batch's wall time
// and never lengthens it. Results do not depend on it (lanes are bit-identical to lone flights).
std::size_t lane_group_width(std::size_t count, long workers);

// The contiguous blocks of a batch of `count` flights for `parts` processes of `threads` each:
// part p flies [bounds[p], bounds[p + 1]), whole lane groups of lane_group_width(count,
// parts x threads), the group counts within one of each other (static blocks: see README, Many
// processes).
std::vector<std::size_t> block_bounds(std::size_t count, int parts, int threads);

// Flies in this process: groups of lane_group_width(count, threads) neighbours in lanes on
// `threads` OpenMP threads, the calling thread included, scheduled dynamically (flights that fail
// end early, so groups are uneven); never more threads than groups (a batch of one group flies on
// the calling thread alone). Rethrows the first exception a group threw, in input order.
void fly_here(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results,
              int threads);

// The runner every batch of the process goes to: one installed by the program (an MPI job's,
// installed by main for the whole run, since the layout of processes is a property of the launch
// rather than of a command), else fly_here.
void install_flight_runner(FlightRunner* runner);  // nullptr: fly_here again.
void fly_rollouts(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results,
                  int threads);

}  // namespace quadtune
