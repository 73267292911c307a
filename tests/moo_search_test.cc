// The pagmo2 layer (pareto/moo_search.h, pareto/front.h): a known front reached through our
// wrapper, determinism, replay, and the front utilities against brute force.
#include "pareto/moo_search.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <pagmo/problem.hpp>
#include <pagmo/problems/zdt.hpp>

#include "pareto/front.h"

namespace quadtune {
namespace {

// ZDT1 (Zitzler, Deb, Thiele 2000), 30 variables in [0, 1]: f1 = x1, f2 = g (1 - sqrt(f1 / g)),
// g = 1 + 9 mean(x2..x30); the front is f2 = 1 - sqrt(f1), g = 1. Its hypervolume up to the
// reference (1, 1) is 1 - integral_0^1 (1 - sqrt(f)) df = 2/3.
constexpr double kZdt1TrueHypervolume = 2.0 / 3.0;

BatchFitness zdt1(long* calls = nullptr) {
  return [calls](const std::vector<Eigen::VectorXd>& points, long) {
    static const pagmo::problem problem{pagmo::zdt(1u, 30u)};
    if (calls) ++*calls;
    std::vector<std::vector<double>> out;
    for (const Eigen::VectorXd& x : points) {
      out.push_back(problem.fitness(pagmo::vector_double(x.data(), x.data() + x.size())));
    }
    return out;
  };
}

Box unit_box(int n) { return {Eigen::VectorXd::Zero(n), Eigen::VectorXd::Ones(n)}; }

// A run of `algorithm` on ZDT1 with 100 individuals for 250 generations from seed 1.
MooResult zdt1_run(const std::string& algorithm, long& calls) {
  MooSettings s;
  s.algorithm = algorithm;
  s.population = 100;
  s.generations = 250;
  s.seed = 1;
  return run_moo(zdt1(&calls), 2, unit_box(30), s);
}

double front_hypervolume(const MooResult& r) {
  std::vector<FitnessVector> front;
  for (const std::size_t k : non_dominated(r.fitness)) front.push_back(r.fitness[k]);
  return hypervolume(front, {1.0, 1.0});
}

// NSGA-II with 100 individuals for 250 generations (25,100 evaluations) reaches 0.6586 from seed
// 1 (0.6586 to 0.6597 over seeds 1-4): 1.2 % below the true front's volume; the margin is 2 %.
TEST(MooSearch, Nsga2ReachesTheZdt1FrontWithinTwoPercentOfItsHypervolume) {
  long calls = 0;
  const MooResult r = zdt1_run("nsga2", calls);
  EXPECT_EQ(r.evaluations, 100 * 251);
  EXPECT_EQ(r.generations, 250);
  // One batch per generation: the children of a generation reach the objective together (bfe).
  EXPECT_EQ(calls, 251);
  const double hv = front_hypervolume(r);
  EXPECT_LE(hv, kZdt1TrueHypervolume);
  EXPECT_GT(hv, 0.98 * kZdt1TrueHypervolume) << hv;
}

// MOEA/D breeds one child at a time (steady state): one point per call. At the same 25,100
// evaluations it reaches 0.6477 from seed 1 (0.6213 to 0.6487 over seeds 1-4; 0.6546 after 400
// generations): 2.8 % below; the margin is 4 %.
TEST(MooSearch, MoeadReachesTheZdt1FrontWithinFourPercentOfItsHypervolume) {
  long calls = 0;
  const MooResult r = zdt1_run("moead", calls);
  EXPECT_EQ(calls, 1 + 100 * 250);
  const double hv = front_hypervolume(r);
  EXPECT_LE(hv, kZdt1TrueHypervolume);
  EXPECT_GT(hv, 0.96 * kZdt1TrueHypervolume) << hv;
}

TEST(MooSearch, SameSeedSameRunOtherSeedOtherRun) {
  for (const std::string& algorithm : moo_algorithm_names()) {
    MooSettings s;
    s.algorithm = algorithm;
    s.population = 20;
    s.generations = 10;
    s.seed = 7;
    const MooResult a = run_moo(zdt1(), 2, unit_box(30), s);
    const MooResult b = run_moo(zdt1(), 2, unit_box(30), s);
    EXPECT_EQ(a.fitness, b.fitness) << algorithm;
    s.seed = 8;
    const MooResult c = run_moo(zdt1(), 2, unit_box(30), s);
    EXPECT_NE(a.fitness, c.fitness) << algorithm;
  }
}

TEST(MooSearch, InitialPointsComeFirstAndTheStopRequestEndsBetweenGenerations) {
  MooSettings s;
  s.population = 8;
  s.generations = 10;
  s.initial_points = {Eigen::VectorXd::Constant(30, 0.25)};
  std::vector<Eigen::VectorXd> seen;
  const BatchFitness f = [&](const std::vector<Eigen::VectorXd>& points, long first) {
    if (first == 0) seen = points;
    return zdt1()(points, first);
  };
  int generations_seen = 0;
  s.stop_requested = [&] { return generations_seen == 3; };
  const MooResult r =
      run_moo(f, 2, unit_box(30), s, [&](int g, const MooResult&) { generations_seen = g; });
  ASSERT_EQ(seen.size(), 8u);
  EXPECT_EQ(seen[0], s.initial_points[0]);
  EXPECT_TRUE(r.stopped_early);
  EXPECT_EQ(r.generations, 3);
  EXPECT_EQ(r.evaluations, 8 * 4);
}

// A run answered from the log of its first half goes on exactly as the uninterrupted run.
TEST(MooSearch, ReplayOfAnInterruptedRunEndsLikeTheUninterruptedRun) {
  for (const std::string& algorithm : moo_algorithm_names()) {
    MooSettings s;
    s.algorithm = algorithm;
    s.population = 12;
    s.generations = 6;
    std::vector<Eigen::VectorXd> points;
    std::vector<std::vector<double>> fitness;
    const BatchFitness logged = [&](const std::vector<Eigen::VectorXd>& p, long first) {
      auto f = zdt1()(p, first);
      points.insert(points.end(), p.begin(), p.end());
      fitness.insert(fitness.end(), f.begin(), f.end());
      return f;
    };
    const MooResult full = run_moo(logged, 2, unit_box(30), s);
    MooSettings resumed = s;
    resumed.replay.fitness.assign(fitness.begin(), fitness.begin() + 40);
    resumed.replay.matches = [&](long i, const Eigen::VectorXd& u) { return u == points[i]; };
    long fresh = 0;
    const BatchFitness counted = [&](const std::vector<Eigen::VectorXd>& p, long first) {
      EXPECT_GE(first, 40);
      fresh += static_cast<long>(p.size());
      return zdt1()(p, first);
    };
    const MooResult again = run_moo(counted, 2, unit_box(30), resumed);
    EXPECT_EQ(again.fitness, full.fitness) << algorithm;
    EXPECT_EQ(fresh, full.evaluations - 40) << algorithm;
    // A log of another run is refused at the first point that differs.
    resumed.replay.matches = [](long i, const Eigen::VectorXd&) { return i < 5; };
    EXPECT_THROW(run_moo(counted, 2, unit_box(30), resumed), MooReplayMismatch) << algorithm;
  }
}

TEST(MooSearch, RejectsPopulationsTheAlgorithmCannotUse) {
  MooSettings s;
  s.population = 10;  // NSGA-II breeds by fours.
  EXPECT_THROW(run_moo(zdt1(), 2, unit_box(30), s), std::invalid_argument);
  EXPECT_NE(population_problem("nsga2", 10), "");
  EXPECT_EQ(population_problem("nsga2", 12), "");
  EXPECT_THROW(run_moo(zdt1(), 1, unit_box(30), MooSettings{}), std::invalid_argument);
}

TEST(Front, NonDominatedAgreesWithBruteForceAndKeepsOneOfEqualPoints) {
  std::mt19937 engine(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<FitnessVector> points;
    for (int i = 0; i < 60; ++i) points.push_back({u(engine), u(engine), u(engine)});
    points.push_back(points[5]);  // A copy: not dominated by its original, but not kept twice.
    std::vector<std::size_t> expected;
    for (std::size_t i = 0; i < points.size(); ++i) {
      bool dominated = false;
      for (std::size_t j = 0; j < points.size(); ++j) {
        bool no_worse = true, better = false;
        for (int k = 0; k < 3; ++k) {
          no_worse = no_worse && points[j][k] <= points[i][k];
          better = better || points[j][k] < points[i][k];
        }
        dominated = dominated || (no_worse && better);
      }
      if (!dominated && !(i == 60)) expected.push_back(i);
    }
    EXPECT_EQ(non_dominated(points), expected);
    // The archive fed in pieces keeps the same front.
    ParetoArchive archive;
    for (std::size_t start = 0; start < points.size(); start += 7) {
      const std::size_t end = std::min(points.size(), start + 7);
      std::vector<long> ids;
      for (std::size_t i = start; i < end; ++i) ids.push_back(static_cast<long>(i));
      archive.add({points.begin() + start, points.begin() + end}, ids);
    }
    EXPECT_EQ(archive.ids(), std::vector<long>(expected.begin(), expected.end()));
  }
}

TEST(Front, HypervolumeOfKnownSetsAndTheKnee) {
  // Two points (1, 3) and (3, 1) up to (4, 4): two 3 x 1 boxes that share a 1 x 1 corner: 5.
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {3, 1}}, {4, 4}), 5.0);
  // A point beyond the reference counts nothing.
  EXPECT_DOUBLE_EQ(hypervolume({{1, 3}, {3, 1}, {5, 0}}, {4, 4}), 5.0);
  EXPECT_DOUBLE_EQ(hypervolume({{5, 0}}, {4, 4}), 0.0);
  // Scaled to [0, 1]: (0, 1), (0.2, 0.2), (1, 0); the middle one is nearest the ideal point.
  EXPECT_EQ(knee_index({{0, 10}, {1, 2}, {5, 0}}), 1u);
  EXPECT_EQ(knee_index({{2, 2}}), 0u);
}

}  // namespace
}  // namespace quadtune
