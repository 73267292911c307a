// The front of a trade-off search over the gains as it grows (pareto/gain_search.h's records):
// pagmo's sorting over the front so far and each batch (pareto/front.h), the records of its
// members only, the counts of every evaluation by feasibility, and its hypervolume. What
// `quadtune pareto` writes as front.csv and quadtune.Pareto returns as its front.
#pragma once

#include <cstddef>
#include <map>
#include <vector>

#include "pareto/front.h"
#include "pareto/gain_search.h"

namespace quadtune {

// The front so far and the counts of every evaluation by feasibility.
struct FrontState {
  ParetoArchive archive;
  std::map<long, ParetoRecord> records;
  long feasible = 0, violating = 0, failed = 0;

  void add(const std::vector<ParetoRecord>& batch);
  // pagmo's hypervolume of the front up to `reference`; 0 while no point is feasible.
  double hypervolume(const FitnessVector& reference) const;
  // The front's records in index order (feasible ones only when there are any: every feasible
  // point dominates every penalised one).
  std::vector<const ParetoRecord*> front() const;
};

// Whether a search keeps the front's hypervolume after every generation: pagmo's exact
// hypervolume is cheap for the fronts of up to four objectives seen here; beyond, its cost grows
// fast, so only the final value is computed.
inline bool hypervolume_by_generation(std::size_t objectives) { return objectives <= 4; }

}  // namespace quadtune
