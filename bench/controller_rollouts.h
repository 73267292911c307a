// The batch rollout of each law of --controller against the seed's: the speed target of the
// other laws (no more than 10 % slower than the seed's) as `quadtune bench` measures it.
//
// Each law flies the bench's flight (bench/benchmark_flight.h) with its default gains, in
// batches as the tuner flies them, on both plants. Within a repetition the laws take turns back
// to back (in forward order on even repetitions, reversed on odd ones), and each law's ratio to
// the seed's is taken within the repetition before the median over repetitions, so that a drift
// of the machine's speed (a shared core) cancels from the ratio.
#pragma once

#include <vector>

#include "core/controllers/controller_kind.h"

namespace quadtune {

struct ControllerRolloutTimes {
  ControllerKind controller = ControllerKind::kSeed;
  double rollout_ms_crazys = 0;  // A 65 s flight, amortised over a batch: median (thread CPU).
  double rollout_ms_design = 0;
  double over_seed_crazys = 0;  // Median over repetitions of this law's time / the seed's.
  double over_seed_design = 0;
};

// Every law, the seed's first; `batch_flights` a multiple of the batch width. Throws
// std::runtime_error if a law's bench flight does not fly to its end (its time would not be a
// whole flight's).
std::vector<ControllerRolloutTimes> time_controller_rollouts(int repetitions, int batch_flights);

}  // namespace quadtune
