// A multi-objective search over a box on pagmo2: NSGA-II, MOEA/D or NSPSO evolving a population
// whose fitness comes from a caller's batch objective, one generation at a time.
//
// The objective is handed to pagmo as a user-defined problem with batch_fitness, and pagmo's
// member_bfe (batch fitness evaluation) hook calls it: NSGA-II and NSPSO pass a whole generation's
// children in one call, so the caller flies them in parallel (for the tuner: lanes of four
// flights, OpenMP over the batches). MOEA/D in pagmo is steady-state (each child replaces its
// neighbours before the next is bred) and has no bfe hook: it asks for one point at a time, and
// only the flights of that point (the training plants) run in parallel.
//
// Determinism. pagmo's algorithms and its random initial population take explicit seeds (derived
// here from the run seed), and the objective sees points in one order whatever the thread count,
// so the same seed gives the same evaluations and the same final population. The search evolves
// one generation per pagmo evolve() call on one algorithm object (its random engine carries over
// between calls; NSPSO with its memory on), so a stop between generations is the only place a
// run can end early and the sequence of evaluations does not depend on when checkpoints happen.
//
// Replay. `replay` answers the first evaluations from a log instead of calling the objective:
// pagmo asks for the same points again (same seed), each is checked bit for bit against the
// logged point, and the logged fitness is returned. That continues an interrupted run exactly.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "tuner/optimizer.h"

namespace quadtune {

// One fitness vector (to minimise) per point, in the order of the points; `first_index` is the
// evaluation index of points[0]. Every value must be finite.
using BatchFitness = std::function<std::vector<std::vector<double>>(
    const std::vector<Eigen::VectorXd>& points, long first_index)>;

// The evaluations of an earlier run with the same settings, to answer the first requests from:
// `matches(index, point)` says whether the point asked for is the one logged at that index (the
// caller compares what it logged, e.g. the gains the point maps to, bit for bit).
struct MooReplay {
  std::vector<std::vector<double>> fitness;
  std::function<bool(long index, const Eigen::VectorXd& point)> matches;
  // Told of the logged evaluations [first_index, first_index + count) once they have answered a
  // request, in the order the run makes them, so that the caller can follow the replayed run as
  // it followed the fresh one (its front after each generation, say).
  std::function<void(long first_index, long count)> on_replayed;
};

struct MooSettings {
  std::string algorithm = "nsga2";  // moo_algorithm_names()
  int population = 32;
  int generations = 50;  // After the initial population.
  std::uint64_t seed = 1;
  // Points placed in the initial population before the random ones (e.g. the start gains).
  std::vector<Eigen::VectorXd> initial_points;
  std::function<bool()> stop_requested;  // Polled between generations.
  MooReplay replay;
};

struct MooResult {
  std::vector<Eigen::VectorXd> points;  // The final population.
  std::vector<std::vector<double>> fitness;
  long evaluations = 0;
  int generations = 0;  // Completed after the initial population.
  bool stopped_early = false;
};

// A replayed run asked for a point other than the log's.
struct MooReplayMismatch : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// "nsga2", "moead", "nspso".
std::vector<std::string> moo_algorithm_names();

// "" when `population` suits `algorithm`, else what is allowed ("must be a multiple of 4 ...").
std::string population_problem(const std::string& algorithm, int population);

// Evaluations a run of these settings makes: population x (generations + 1).
long planned_evaluations(const MooSettings& settings);

// Called after the initial population and after every generation, with the population then.
using GenerationObserver = std::function<void(int generation, const MooResult& state)>;

// Throws std::invalid_argument for bad settings (unknown algorithm, population, bounds, objective
// count < 2), MooReplayMismatch, and rethrows what the objective throws.
MooResult run_moo(const BatchFitness& objective, int objectives, const Box& bounds,
                  const MooSettings& settings, const GenerationObserver& observer = nullptr);

}  // namespace quadtune
