#include "pareto/moo_search.h"

#include <algorithm>
#include <memory>
#include <random>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/moead.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/algorithms/nspso.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/generic.hpp>
#include <pagmo/utils/multi_objective.hpp>

#include "core/random.h"
#include "tuner/cmaes.h"

namespace quadtune {

namespace {

// Tags mixed with the run seed for pagmo's two engines: the initial population's draws and the
// algorithm's.
constexpr std::uint64_t kPopulationStream = 1, kAlgorithmStream = 2;
// And the CMA-ES runs of the weighted-sum family, one seed per member.
constexpr std::uint64_t kFamilyStream = 3;

unsigned pagmo_seed(std::uint64_t seed, std::uint64_t stream) {
  return static_cast<unsigned>(derive_seed({seed, stream}) & 0xffffffffULL);
}

// What every copy of the pagmo problem shares: pagmo copies its problem into each population, so
// the evaluation count and the replay position live here, in one place.
struct Evaluations {
  const BatchFitness* objective = nullptr;
  int objectives = 0;
  Box bounds;
  const MooReplay* replay = nullptr;
  long count = 0;

  std::vector<std::vector<double>> evaluate(const std::vector<Eigen::VectorXd>& points) {
    std::vector<std::vector<double>> fitness(points.size());
    std::vector<Eigen::VectorXd> fresh;
    std::size_t replayed = 0;
    const long logged = static_cast<long>(replay->fitness.size());
    for (; replayed < points.size() && count + static_cast<long>(replayed) < logged; ++replayed) {
      const long index = count + static_cast<long>(replayed);
      if (!replay->matches || !replay->matches(index, points[replayed])) {
        throw MooReplayMismatch(fmt::format(
            "evaluation {}: the search asked for another point than the log holds", index));
      }
      fitness[replayed] = replay->fitness[index];
    }
    if (replayed > 0 && replay->on_replayed) {
      replay->on_replayed(count, static_cast<long>(replayed));
    }
    fresh.assign(points.begin() + static_cast<long>(replayed), points.end());
    if (!fresh.empty()) {
      std::vector<std::vector<double>> computed =
          (*objective)(fresh, count + static_cast<long>(replayed));
      if (computed.size() != fresh.size()) {
        throw std::logic_error("the batch objective returned another number of points");
      }
      for (std::size_t i = 0; i < fresh.size(); ++i) {
        if (static_cast<int>(computed[i].size()) != objectives) {
          throw std::logic_error("the batch objective returned another number of objectives");
        }
        fitness[replayed + i] = std::move(computed[i]);
      }
    }
    count += static_cast<long>(points.size());
    return fitness;
  }
};

// The objective as a pagmo user-defined problem. batch_fitness is what member_bfe calls; fitness
// (one point) is what MOEA/D calls. Not thread-safe: pagmo must not call it from its own threads
// (it does not with member_bfe), our evaluator runs the parallel part.
class BatchProblem {
 public:
  BatchProblem() = default;
  explicit BatchProblem(std::shared_ptr<Evaluations> evaluations)
      : evaluations_(std::move(evaluations)) {}

  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return batch_fitness(x); }

  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    const std::size_t dim = evaluations_->bounds.lower.size();
    std::vector<Eigen::VectorXd> points(dvs.size() / dim);
    for (std::size_t p = 0; p < points.size(); ++p) {
      points[p] = Eigen::Map<const Eigen::VectorXd>(dvs.data() + p * dim, static_cast<long>(dim));
    }
    pagmo::vector_double out;
    out.reserve(points.size() * static_cast<std::size_t>(evaluations_->objectives));
    for (const std::vector<double>& f : evaluations_->evaluate(points)) {
      out.insert(out.end(), f.begin(), f.end());
    }
    return out;
  }

  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    if (!evaluations_) return {{0.0}, {1.0}};
    const Box& b = evaluations_->bounds;
    return {pagmo::vector_double(b.lower.data(), b.lower.data() + b.lower.size()),
            pagmo::vector_double(b.upper.data(), b.upper.data() + b.upper.size())};
  }
  pagmo::vector_double::size_type get_nobj() const {
    return evaluations_ ? static_cast<pagmo::vector_double::size_type>(evaluations_->objectives)
                        : 2u;
  }
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::none; }
  std::string get_name() const { return "quadtune batch objective"; }

 private:
  std::shared_ptr<Evaluations> evaluations_;
};

// Evenly spaced weights for two objectives; beyond, low-discrepancy ones (pagmo's).
const char* weight_generation(int objectives) {
  return objectives == 2 ? "grid" : "low discrepancy";
}

// MOEA/D's neighbourhood: pagmo's default of 20 where the population allows it.
unsigned moead_neighbours(int population) {
  return static_cast<unsigned>(std::min(20, population - 1));
}

pagmo::algorithm make_algorithm(const MooSettings& s, int objectives) {
  const unsigned seed = pagmo_seed(s.seed, kAlgorithmStream);
  const pagmo::bfe batch{pagmo::member_bfe{}};
  if (s.algorithm == "nsga2") {
    // pagmo's defaults: crossover 0.95 (SBX, eta 10), mutation 0.01 (polynomial, eta 50).
    pagmo::nsga2 a(1u, 0.95, 10.0, 0.01, 50.0, seed);
    a.set_bfe(batch);
    return pagmo::algorithm{a};
  }
  if (s.algorithm == "moead") {
    // Evenly spaced weights for two objectives (the grid, which takes any population then);
    // beyond, low-discrepancy weights (Halton), which suit any population where the grid asks
    // for a simplex-lattice count.
    return pagmo::algorithm{pagmo::moead(1u, weight_generation(objectives), "tchebycheff",
                                         moead_neighbours(s.population), 1.0, 0.5, 20.0, 0.9, 2u,
                                         true, seed)};
  }
  if (s.algorithm == "nspso") {
    // memory: the velocities and the best positions carry over between evolve() calls, so one
    // generation per call is one long run.
    pagmo::nspso a(1u, 0.6, 2.0, 2.0, 1.0, 0.5, 2u, "crowding distance", true, seed);
    a.set_bfe(batch);
    return pagmo::algorithm{a};
  }
  throw std::invalid_argument(fmt::format("algorithm '{}': must be one of {}", s.algorithm,
                                          fmt::join(moo_algorithm_names(), ", ")));
}

MooResult snapshot(const pagmo::population& pop, long evaluations, int generations) {
  MooResult r;
  for (const pagmo::vector_double& x : pop.get_x()) {
    r.points.push_back(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<long>(x.size())));
  }
  r.fitness = pop.get_f();
  r.evaluations = evaluations;
  r.generations = generations;
  return r;
}

// The weighted-sum family: 2 x objectives CMA-ES runs (tuner/cmaes.h, IPOP restarts, the
// population as CMA-ES's lambda), each minimising one weighting sum_i w_i f_i of the fitness with
// an equal share of the evaluations, the weights pagmo's decomposition weights (summing to 1). A
// penalised point, the penalty in every objective, scalarises to its penalty, so every member
// ranks the classes as the cost does. Each objective call is a "generation" for the observer.
MooResult run_weighted_family(Evaluations& evaluations, int objectives, const Box& bounds,
                              const MooSettings& s, const GenerationObserver& observer) {
  const int members = 2 * objectives;
  std::mt19937 engine(pagmo_seed(s.seed, kAlgorithmStream));
  const std::vector<pagmo::vector_double> weights = pagmo::decomposition_weights(
      static_cast<unsigned>(objectives), static_cast<unsigned>(members),
      weight_generation(objectives), engine);
  const Eigen::VectorXd start =
      s.initial_points.empty()
          ? Eigen::VectorXd(0.5 * (bounds.lower + bounds.upper))
          : Eigen::VectorXd(s.initial_points.front().cwiseMax(bounds.lower).cwiseMin(bounds.upper));
  const long total = planned_evaluations(s);
  MooResult state;
  for (int k = 0; k < members && !state.stopped_early; ++k) {
    CmaesOptions options;
    options.population_size = s.population;
    CmaesOptimizer cmaes(options);
    OptimizerSettings os;
    os.max_evaluations = total / members + (k < total % members ? 1 : 0);
    if (os.max_evaluations < 1) continue;
    os.seed = derive_seed({s.seed, kFamilyStream, static_cast<std::uint64_t>(k)});
    os.initial_step_fraction = 0.15;  // The tune's.
    os.stop_requested = s.stop_requested;
    const BatchObjective scalarised = [&](const std::vector<Eigen::VectorXd>& points,
                                          std::vector<double>& costs) {
      std::vector<std::vector<double>> fitness = evaluations.evaluate(points);
      for (std::size_t i = 0; i < points.size(); ++i) {
        costs[i] = 0.0;
        for (int j = 0; j < objectives; ++j) costs[i] += weights[k][j] * fitness[i][j];
      }
      state.points = points;
      state.fitness = std::move(fitness);
      state.evaluations = evaluations.count;
      if (observer) observer(state.generations, state);
      ++state.generations;
    };
    const OptimizerResult r = cmaes.minimize(scalarised, start, bounds, os);
    state.stopped_early = r.stop_reason == StopReason::kStopRequested;
  }
  state.evaluations = evaluations.count;
  return state;
}

}  // namespace

std::vector<std::string> moo_algorithm_names() {
  return {"nsga2", "moead", "nspso", "weighted-cmaes"};
}

std::string population_problem(const std::string& algorithm, int population) {
  if (algorithm == "nsga2" && (population < 8 || population % 4 != 0)) {
    return "must be a multiple of 4 and at least 8 for nsga2 (pagmo's NSGA-II breeds by fours)";
  }
  if (algorithm == "moead" && population < 4) return "must be at least 4 for moead";
  if (population < 2) return "must be at least 2";
  return "";
}

long planned_evaluations(const MooSettings& s) {
  return static_cast<long>(s.population) * (static_cast<long>(s.generations) + 1);
}

MooResult run_moo(const BatchFitness& objective, int objectives, const Box& bounds,
                  const MooSettings& settings, const GenerationObserver& observer) {
  if (objectives < 2) throw std::invalid_argument("a multi-objective search needs 2 objectives");
  if (const std::string problem = population_problem(settings.algorithm, settings.population);
      !problem.empty()) {
    throw std::invalid_argument(fmt::format("population {}: {}", settings.population, problem));
  }
  if (settings.generations < 0) throw std::invalid_argument("generations must be >= 0");
  validate_problem(bounds.lower, bounds, {});
  if (settings.algorithm == "moead" && settings.population < objectives) {
    throw std::invalid_argument(fmt::format(
        "population {}: must be at least the number of objectives ({}) for moead's weights",
        settings.population, objectives));
  }
  auto evaluations = std::make_shared<Evaluations>();
  evaluations->objective = &objective;
  evaluations->objectives = objectives;
  evaluations->bounds = bounds;
  evaluations->replay = &settings.replay;
  if (settings.algorithm == "weighted-cmaes") {
    return run_weighted_family(*evaluations, objectives, bounds, settings, observer);
  }
  pagmo::algorithm algorithm = make_algorithm(settings, objectives);
  const pagmo::problem problem{BatchProblem{evaluations}};

  // The initial population: the caller's points (clamped into the box), then pagmo's uniform
  // random decision vectors from a seeded engine, evaluated in one batch.
  std::vector<Eigen::VectorXd> initial;
  for (const Eigen::VectorXd& x : settings.initial_points) {
    if (static_cast<int>(initial.size()) == settings.population) break;
    initial.push_back(x.cwiseMax(bounds.lower).cwiseMin(bounds.upper));
  }
  std::mt19937 engine(pagmo_seed(settings.seed, kPopulationStream));
  while (static_cast<int>(initial.size()) < settings.population) {
    const pagmo::vector_double x = pagmo::random_decision_vector(problem, engine);
    initial.push_back(Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<long>(x.size())));
  }
  pagmo::population pop(problem, 0u, pagmo_seed(settings.seed, kPopulationStream));
  {
    const std::vector<std::vector<double>> fitness = evaluations->evaluate(initial);
    for (std::size_t i = 0; i < initial.size(); ++i) {
      pop.push_back(pagmo::vector_double(initial[i].data(), initial[i].data() + initial[i].size()),
                    fitness[i]);
    }
  }
  // pop now holds its own copy of the problem, sharing `evaluations`.
  int generation = 0;
  if (observer) observer(0, snapshot(pop, evaluations->count, 0));
  bool stopped = false;
  while (generation < settings.generations) {
    if (settings.stop_requested && settings.stop_requested()) {
      stopped = true;
      break;
    }
    pop = algorithm.evolve(pop);
    ++generation;
    if (observer) observer(generation, snapshot(pop, evaluations->count, generation));
  }
  MooResult result = snapshot(pop, evaluations->count, generation);
  result.stopped_early = stopped;
  return result;
}

}  // namespace quadtune
