#include "pareto/gain_front.h"

namespace quadtune {

void FrontState::add(const std::vector<ParetoRecord>& batch) {
  std::vector<FitnessVector> fitness;
  std::vector<long> ids;
  for (const ParetoRecord& r : batch) {
    fitness.push_back(r.point.fitness);
    ids.push_back(r.point.index);
    records.emplace(r.point.index, r);
    switch (feasibility(r.point.evaluation)) {
      case Feasibility::kFeasible:
        ++feasible;
        break;
      case Feasibility::kViolating:
        ++violating;
        break;
      case Feasibility::kFailed:
        ++failed;
        break;
    }
  }
  archive.add(fitness, ids);
  std::map<long, ParetoRecord> kept;
  for (const long id : archive.ids()) kept.emplace(id, records.at(id));
  records = std::move(kept);
}

double FrontState::hypervolume(const FitnessVector& reference) const {
  return feasible > 0 ? quadtune::hypervolume(archive.fitness(), reference) : 0.0;
}

std::vector<const ParetoRecord*> FrontState::front() const {
  std::vector<const ParetoRecord*> out;
  for (const auto& [id, r] : records) out.push_back(&r);
  return out;
}

}  // namespace quadtune
