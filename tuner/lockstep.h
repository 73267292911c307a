// Several optimisers side by side, their requests pooled into one objective call per round.
//
// Contract: K sequential optimisers (NLopt's Sbplx, Nelder-Mead, BOBYQA, ...; each asks for one
// point per call) run in rounds; in each round every run still going posts its request, the
// objective is called once from the calling thread with the requests in run order, and each run
// gets its costs back. So the objective's calls are fixed by the runs' own sequences:
// bit-identical for every thread count and schedule, and where a cost depends on the point alone
// every run sees the costs it would see alone. A run that ends (budget, convergence) drops out,
// its unspent budget with it. Why: one point of a tune's objective is a few flights, too few to
// fill the lanes of two threads; K points a round fill them.
//
// Each optimiser runs on a thread of its own only to hold its place (NLopt's algorithms are
// callback loops that cannot be suspended otherwise); the objective never runs there, so an MPI
// job that lets only its main thread call MPI (MPI_THREAD_FUNNELED) can fly the rounds.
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
