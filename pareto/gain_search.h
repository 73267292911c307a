// The gains as a multi-objective problem: each point of the search space (tuner/search_space.h)
// flown on every training plant by the tuner's Evaluator, judged as the cost judges it, and turned
// into the objectives and the penalised fitness of pareto/gain_objectives.h.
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

}  // namespace quadtune
