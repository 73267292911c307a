#include "pareto/front.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <pagmo/utils/hypervolume.hpp>
#include <pagmo/utils/multi_objective.hpp>

namespace quadtune {

bool dominates(const FitnessVector& a, const FitnessVector& b) {
  return pagmo::pareto_dominance(a, b);
}

std::vector<std::size_t> non_dominated(const std::vector<FitnessVector>& points) {
  if (points.empty()) return {};
  // One point per distinct vector (pagmo would keep every copy of a non-dominated vector).
  std::map<FitnessVector, std::size_t> first;
  std::vector<std::size_t> distinct;
  std::vector<FitnessVector> unique;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (first.emplace(points[i], i).second) {
      distinct.push_back(i);
      unique.push_back(points[i]);
    }
  }
  std::vector<std::size_t> front;
  if (unique.size() == 1) {
    front = {distinct.front()};
  } else {
    const auto sorting = pagmo::fast_non_dominated_sorting(unique);
    for (const auto k : std::get<0>(sorting).front()) front.push_back(distinct[k]);
  }
  std::sort(front.begin(), front.end());
  return front;
}

void ParetoArchive::add(const std::vector<FitnessVector>& fitness, const std::vector<long>& ids) {
  std::vector<FitnessVector> all = fitness_;
  std::vector<long> all_ids = ids_;
  all.insert(all.end(), fitness.begin(), fitness.end());
  all_ids.insert(all_ids.end(), ids.begin(), ids.end());
  fitness_.clear();
  ids_.clear();
  for (const std::size_t k : non_dominated(all)) {
    fitness_.push_back(all[k]);
    ids_.push_back(all_ids[k]);
  }
}

double hypervolume(const std::vector<FitnessVector>& points, const FitnessVector& reference) {
  std::vector<FitnessVector> inside;
  for (const FitnessVector& p : points) {
    bool below = p.size() == reference.size();
    for (std::size_t i = 0; below && i < p.size(); ++i) below = p[i] < reference[i];
    if (below) inside.push_back(p);
  }
  if (inside.empty()) return 0.0;
  return pagmo::hypervolume(inside, true).compute(reference);
}

std::size_t knee_index(const std::vector<FitnessVector>& points) {
  if (points.empty()) throw std::invalid_argument("the knee of an empty front");
  if (points.size() == 1) return 0;  // pagmo's nadir() needs two points.
  const std::size_t m = points.front().size();
  const FitnessVector low = pagmo::ideal(points), high = pagmo::nadir(points);
  std::size_t best = 0;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < points.size(); ++k) {
    double d = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double span = high[i] - low[i];
      const double u = span > 0.0 ? (points[k][i] - low[i]) / span : 0.0;
      d += u * u;
    }
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return best;
}

}  // namespace quadtune
