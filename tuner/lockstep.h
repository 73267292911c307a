// Several optimisers side by side, their requests pooled into one objective call per round.
//
// A sequential algorithm (Sbplx, Nelder-Mead, BOBYQA) asks for one point per call. A tune's
// objective flies each point on every training plant, eight flights, which on two threads fill
// two half-empty four-lane groups: each step takes almost as long as if the two threads had a
// full group each (README, `bench`: the 2-thread scaling). K optimisers in lockstep ask for K
// points per round, which fill the lanes again.
//
// Each optimiser keeps its own state on a thread of its own, since NLopt's algorithms are
// callback loops that cannot be suspended any other way. Those threads only hold their place:
// one round at a time, each run that is still going posts its request and waits; the objective is
// then called once, from the calling thread, with every request in run order, and each run gets
// its costs back. The sequence of objective calls is fixed by the runs' own sequences:
// bit-identical for every thread count and schedule. Where a cost depends on the point alone (a
// tune's common random numbers; not its per-candidate streams, which are seeded by the
// evaluation's index), every run sees exactly the costs it would see alone. A run that ends
// (budget, convergence) drops out of the rounds, its unspent budget with it; the others go on.
// The objective never runs on the runs' threads, so an MPI job that lets only its main thread
// call MPI (MPI_THREAD_FUNNELED) can fly the rounds.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "tuner/optimizer.h"

namespace quadtune {

struct LockstepRun {
  std::unique_ptr<Optimizer> optimizer;
  Eigen::VectorXd start;
  // The run's own budget, seed and step. Its stop_requested and on_new_best are replaced: the
  // stop request is polled by the rounds (below) and new bests are not reported.
  OptimizerSettings settings;
};

// Minimises with every run at once and returns their results in run order. `stop_requested`
// (may be empty) is polled from the calling thread at most once a round, when a run asks whether
// to stop before it asks for more points, as a run alone would poll it: so a request that comes
// after every run's last points ends none of them. Once it has returned true, every run still
// going ends with StopReason::kStopRequested instead of asking for more. If the objective throws,
// every run is unwound and the exception rethrown; if a run throws (bad settings), the others are
// unwound and its exception rethrown, the first run's first.
std::vector<OptimizerResult> minimize_in_lockstep(const BatchObjective& objective,
                                                  const Box& bounds, std::vector<LockstepRun> runs,
                                                  const std::function<bool()>& stop_requested);

}  // namespace quadtune
