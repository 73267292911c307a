// Non-dominated sets, hypervolume and the knee, on fitness vectors to minimise, through pagmo's
// own utilities (fast_non_dominated_sorting, hypervolume).
//
// A point a dominates b when a is no worse in every objective and better in one (pagmo's
// pareto_dominance). Equal vectors do not dominate each other; a front keeps the first of them.
#pragma once

#include <cstddef>
#include <vector>

namespace quadtune {

using FitnessVector = std::vector<double>;

bool dominates(const FitnessVector& a, const FitnessVector& b);

// Indices (ascending) of the points no other point dominates, one per distinct vector.
std::vector<std::size_t> non_dominated(const std::vector<FitnessVector>& points);

// The non-dominated set of everything ever added, kept as it grows: the front of (front so far +
// new points) is the front of all points, since a point dominated by a dropped point is dominated
// by whatever dropped it.
class ParetoArchive {
 public:
  void add(const std::vector<FitnessVector>& fitness, const std::vector<long>& ids);
  const std::vector<FitnessVector>& fitness() const { return fitness_; }
  const std::vector<long>& ids() const { return ids_; }  // Ascending.

 private:
  std::vector<FitnessVector> fitness_;
  std::vector<long> ids_;
};

// The volume the points dominate within the box up to `reference` (pagmo's hypervolume), counting
// only points strictly better than the reference in every objective; 0 when none is.
double hypervolume(const std::vector<FitnessVector>& points, const FitnessVector& reference);

// The knee: the point nearest (Euclidean) to the ideal point after each objective is scaled to
// [0, 1] over the points (an objective all points share counts 0); ties to the lowest index.
// Throws std::invalid_argument for no points.
std::size_t knee_index(const std::vector<FitnessVector>& points);

}  // namespace quadtune
