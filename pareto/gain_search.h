// The gains as a multi-objective problem: each point of the search space (tuner/search_space.h)
// flown on every training plant by the tuner's Evaluator, judged as the cost judges it, and turned
// into the objectives and the penalised fitness of pareto/gain_objectives.h; and the trade-off
// search over it that `quadtune pareto` and quadtune.Pareto run (run_gain_search).
#pragma once

#include <functional>
#include <vector>

#include "pareto/gain_objectives.h"
#include "pareto/moo_search.h"
#include "tuner/evaluator.h"
#include "tuner/search_space.h"

namespace quadtune {

// One evaluated candidate.
struct GainPoint {
  long index = 0;
  Evaluation evaluation;
  double worst_tracking_m = 0.0;  // The largest RMS position error over the training plants.
  double cvar_tracking_m = 0.0;   // The mean of the cvar_count(alpha, n) largest.
  std::vector<double> values;     // The objectives' physical values, in objective order.
  std::vector<double> fitness;    // What the search minimises.
};

// Every flight of a batch of points goes through one Evaluator::fly_batch call (lanes and OpenMP
// over candidates x plants); `sink` receives the batch's points in index order.
BatchFitness gain_fitness(Evaluator& evaluator, const SearchSpace& space,
                          const std::vector<GainObjective>& objectives,
                          std::function<void(const std::vector<GainPoint>&)> sink);

// The GainPoint of gains already flown (the published set, say) as gain_fitness makes it.
GainPoint gain_point(const Evaluator& evaluator, const std::vector<GainObjective>& objectives,
                     const Gains& gains, const std::vector<RolloutResult>& flights, long index);

// An evaluated candidate and the generation that bred it: 0 for the initial population, g for
// generation g (for weighted-cmaes, the CMA-ES batch: run_moo's observer calls).
struct ParetoRecord {
  GainPoint point;
  int generation = 0;
};

// Receives each evaluated batch's records, in index order.
using ParetoRecordSink = std::function<void(const std::vector<ParetoRecord>&)>;

// The trade-off search over `space`: run_moo with `settings` (its algorithm, population,
// generations, seed, stop request and replay) over the unit box, the start gains' coordinates
// first in the initial population, each batch flown by gain_fitness. `sink` receives every
// evaluated batch (replayed ones excepted: settings.replay.on_replayed hears of those) before
// `observer` hears of the generation it ends. Throws what run_moo throws.
MooResult run_gain_search(Evaluator& evaluator, const SearchSpace& space,
                          const std::vector<GainObjective>& objectives, MooSettings settings,
                          const ParetoRecordSink& sink, const GenerationObserver& observer);

}  // namespace quadtune
