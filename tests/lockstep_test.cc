#include "tuner/lockstep.h"

#include <bit>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tuner/cmaes.h"
#include "tuner/nlopt_optimizer.h"
#include "tuner/test_functions.h"

namespace quadtune {
namespace {

const Box kBox{Eigen::VectorXd::Constant(4, -2.0), Eigen::VectorXd::Constant(4, 2.0)};

using Batches = std::vector<std::vector<Eigen::VectorXd>>;

// Rosenbrock point by point, every batch kept.
BatchObjective recording(Batches& batches) {
  return [&batches](const std::vector<Eigen::VectorXd>& points, std::vector<double>& costs) {
    batches.push_back(points);
    for (std::size_t i = 0; i < points.size(); ++i) costs[i] = rosenbrock(points[i]);
  };
}

// Three different optimisers, starts and budgets: Sbplx and Nelder-Mead ask for one point a
// call, CMA-ES for a generation.
std::vector<LockstepRun> three_runs() {
  std::vector<LockstepRun> runs;
  auto add = [&](std::unique_ptr<Optimizer> optimizer, Eigen::Vector4d start, long budget,
                 double step, std::uint64_t seed) {
    OptimizerSettings settings;
    settings.max_evaluations = budget;
    settings.initial_step_fraction = step;
    settings.seed = seed;
    runs.push_back({std::move(optimizer), start, settings});
  };
  add(std::make_unique<NloptOptimizer>("sbplx"), {-1.2, 1.0, 0.5, -0.5}, 150, 0.2, 1);
  add(std::make_unique<NloptOptimizer>("neldermead"), {0.3, -0.7, 1.1, 0.2}, 90, 0.1, 2);
  CmaesOptions options;
  options.population_size = 6;
  add(std::make_unique<CmaesOptimizer>(options), {0.0, 0.0, 0.0, 0.0}, 120, 0.3, 3);
  return runs;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void expect_same_result(const OptimizerResult& a, const OptimizerResult& b, std::size_t run) {
  EXPECT_TRUE(same_bits(a.best_cost, b.best_cost)) << "run " << run;
  EXPECT_EQ(a.best_point, b.best_point) << "run " << run;
  EXPECT_EQ(a.evaluations, b.evaluations) << "run " << run;
  EXPECT_EQ(a.stop_reason, b.stop_reason) << "run " << run;
  EXPECT_EQ(a.detail, b.detail) << "run " << run;
}

TEST(Lockstep, EachRunSeesWhatItWouldSeeAloneAndEachRoundHoldsEveryRunStillGoing) {
  // Each run alone: its results and its batches.
  std::vector<OptimizerResult> alone;
  std::vector<Batches> alone_batches;
  for (LockstepRun& run : three_runs()) {
    Batches batches;
    alone.push_back(run.optimizer->minimize(recording(batches), run.start, kBox, run.settings));
    alone_batches.push_back(batches);
  }
  Batches pooled;
  const std::vector<OptimizerResult> together =
      minimize_in_lockstep(recording(pooled), kBox, three_runs(), nullptr);

  ASSERT_EQ(together.size(), alone.size());
  for (std::size_t k = 0; k < alone.size(); ++k) expect_same_result(together[k], alone[k], k);
  // Round r is every run's r-th batch, in run order, for the runs that have one.
  std::size_t rounds = 0;
  for (const Batches& b : alone_batches) rounds = std::max(rounds, b.size());
  ASSERT_EQ(pooled.size(), rounds);
  for (std::size_t r = 0; r < rounds; ++r) {
    std::vector<Eigen::VectorXd> expected;
    for (const Batches& b : alone_batches) {
      if (r < b.size()) expected.insert(expected.end(), b[r].begin(), b[r].end());
    }
    ASSERT_EQ(pooled[r], expected) << "round " << r;
  }
  // The runs end at different rounds, so that the rounds after the first's end are checked too.
  EXPECT_NE(alone_batches[0].size(), alone_batches[1].size());
}

TEST(Lockstep, TheSameBitsEveryTime) {
  Batches first, second;
  const auto a = minimize_in_lockstep(recording(first), kBox, three_runs(), nullptr);
  const auto b = minimize_in_lockstep(recording(second), kBox, three_runs(), nullptr);
  EXPECT_EQ(first, second);
  for (std::size_t k = 0; k < a.size(); ++k) expect_same_result(a[k], b[k], k);
}

TEST(Lockstep, AStopRequestEndsEveryRunBeforeItsNextRound) {
  Batches batches;
  int polls = 0;
  // Polled before each round: true at the third poll, before the third round.
  const auto results =
      minimize_in_lockstep(recording(batches), kBox, three_runs(), [&] { return ++polls >= 3; });
  EXPECT_EQ(polls, 3);
  EXPECT_EQ(batches.size(), 2u);
  for (std::size_t k = 0; k < results.size(); ++k) {
    EXPECT_EQ(results[k].stop_reason, StopReason::kStopRequested) << "run " << k;
  }
  EXPECT_EQ(results[0].evaluations, 2);      // Sbplx: a point a round.
  EXPECT_EQ(results[2].evaluations, 2 * 6);  // CMA-ES: a generation a round.
}

// As for a run alone: once every run has spent its budget, nothing polls the stop request, so one
// that comes after the last round ends no run early and is not seen (a tune interrupted in its
// last batch ends complete).
TEST(Lockstep, AStopRequestAfterTheLastRoundEndsNoRun) {
  std::vector<LockstepRun> runs;
  for (const long budget : {10L, 14L}) {
    OptimizerSettings settings;
    settings.max_evaluations = budget;
    runs.push_back(
        {std::make_unique<NloptOptimizer>("sbplx"), Eigen::Vector4d(1.5, -1, 1, 0), settings});
  }
  Batches batches;
  int polls_after_the_last_round = 0;
  const auto results = minimize_in_lockstep(recording(batches), kBox, std::move(runs), [&] {
    polls_after_the_last_round += batches.size() == 14;
    return batches.size() == 14;
  });
  ASSERT_EQ(batches.size(), 14u);
  // Not even polled: the poll is the caller's record of an interruption (run_tune's stopped).
  EXPECT_EQ(polls_after_the_last_round, 0);
  EXPECT_EQ(results[0].stop_reason, StopReason::kBudget);
  EXPECT_EQ(results[1].stop_reason, StopReason::kBudget);
  EXPECT_EQ(results[1].evaluations, 14);
}

TEST(Lockstep, AnObjectiveThatThrowsUnwindsEveryRunAndIsRethrown) {
  int calls = 0;
  const BatchObjective failing = [&](const std::vector<Eigen::VectorXd>& points,
                                     std::vector<double>& costs) {
    if (++calls == 5) throw std::runtime_error("rotor model failed");
    for (std::size_t i = 0; i < points.size(); ++i) costs[i] = sphere(points[i]);
  };
  try {
    minimize_in_lockstep(failing, kBox, three_runs(), nullptr);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "rotor model failed");
  }
  EXPECT_EQ(calls, 5);
}

TEST(Lockstep, ARunWithBadSettingsIsRethrownAndTheOthersUnwound) {
  std::vector<LockstepRun> runs = three_runs();
  runs[1].settings.max_evaluations = 0;
  Batches batches;
  EXPECT_THROW(minimize_in_lockstep(recording(batches), kBox, std::move(runs), nullptr),
               std::invalid_argument);
  EXPECT_TRUE(batches.empty());  // No round without every run.
}

// PRAXIS draws from NLopt's generator: two runs with seeds of their own, whose threads run at once
// between rounds, each fly what they fly alone only if the generator's state is the thread's.
TEST(Lockstep, RunsThatDrawFromNloptsGeneratorDrawFromTheirOwn) {
  auto praxis_runs = [] {
    std::vector<LockstepRun> runs;
    for (const std::uint64_t seed : {11u, 12u}) {
      OptimizerSettings settings;
      settings.max_evaluations = 300;
      settings.seed = seed;
      runs.push_back({std::make_unique<NloptOptimizer>("praxis"),
                      Eigen::Vector4d(-1.2, 1.0, 0.5, -0.5), settings});
    }
    return runs;
  };
  std::vector<Batches> alone(2);
  std::vector<OptimizerResult> alone_results;
  std::vector<LockstepRun> runs = praxis_runs();
  for (std::size_t k = 0; k < runs.size(); ++k) {
    alone_results.push_back(
        runs[k].optimizer->minimize(recording(alone[k]), runs[k].start, kBox, runs[k].settings));
  }
  ASSERT_NE(alone[0], alone[1]);  // The seeds matter.
  for (int repeat = 0; repeat < 5; ++repeat) {
    Batches pooled;
    const auto together = minimize_in_lockstep(recording(pooled), kBox, praxis_runs(), nullptr);
    for (std::size_t k = 0; k < 2; ++k) expect_same_result(together[k], alone_results[k], k);
  }
}

TEST(Lockstep, NoRunsNoRounds) {
  Batches batches;
  EXPECT_TRUE(minimize_in_lockstep(recording(batches), kBox, {}, nullptr).empty());
  EXPECT_TRUE(batches.empty());
}

}  // namespace
}  // namespace quadtune
