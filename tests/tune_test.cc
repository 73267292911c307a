// Whole tuning runs on the CrazyS plant: they beat the published set, and they are the same run
// whatever the thread count.
#include "tuner/tune.h"

#include <gtest/gtest.h>

#include "cli/flight_options.h"

namespace quadtune {
namespace {

struct Recorder : TuneObserver {
  std::vector<Evaluation> evaluations;
  void on_evaluation(long index, const Gains&, const Evaluation& e) override {
    EXPECT_EQ(index, static_cast<long>(evaluations.size()));
    evaluations.push_back(e);
  }
};

TuningProblem default_problem(int scenarios) {
  TuningProblem p;
  Scenario base;
  base.disturbances.noise = crazyflie_sensor_noise();
  p.scenarios = make_scenarios(base, scenarios, 1, {});
  return p;
}

SearchSpace full_space() {
  std::array<bool, kGainCount> free;
  free.fill(true);
  return SearchSpace(default_gain_bounds(), free, true, published_gains());
}

// The gains the default tune found before the commanded-tilt constraint: kp = 385 and a wide
// roll/pitch boundary layer (b2 = 33.9) turn the outer loop into a bang-bang tilt command pinned
// at the asin clamp (90 deg in 54 % of control steps) that the soft inner loop filters. It tracks
// better than the published set, and must rank below it.
Gains pinned_at_the_asin_clamp() {
  Gains g;
  g.kp = 384.9669395462196;
  g.kd = 0.5592968751789982;
  g.k = {4.123003201526992, 95.18640911945818, 95.18640911945818, 7.481089816704828};
  g.lambda = {4.228919620442744, 29.130154071958042, 29.130154071958042, 15.379800895111583};
  g.b = {0.9752275103854399, 33.851479109379696, 33.851479109379696, 0.4866232695887401};
  return g;
}

TEST(Tune, ACandidatePinnedAtTheAsinClampRanksBelowASaneOne) {
  TuningProblem problem;
  problem.scenarios = {Scenario{}};  // The nominal CrazyS plant as the seed flew it.
  Evaluator evaluator(problem, 2);
  const std::vector<Evaluation> e =
      evaluator.evaluate({pinned_at_the_asin_clamp(), published_gains()}, 0);
  const Evaluation &pinned = e[0], &sane = e[1];
  ASSERT_EQ(pinned.failed_flights, 0);
  EXPECT_LT(pinned.metrics.rms_position_error_m, sane.metrics.rms_position_error_m);
  EXPECT_LT(pinned.terms.performance(), sane.terms.performance());
  EXPECT_GT(pinned.metrics.commanded_tilt_over_limit_fraction, 0.5);
  EXPECT_EQ(pinned.violating_flights, 1);
  EXPECT_EQ(sane.violating_flights, 0);
  EXPECT_GT(pinned.cost, sane.cost);
}

TEST(Tune, AFewHundredRolloutsBeatThePublishedSet) {
  const TuningProblem problem = default_problem(1);
  Evaluator evaluator(problem, 2);
  const double published = evaluator.evaluate({published_gains()}, -1).front().cost;
  TuneSettings settings;
  settings.budget_rollouts = 300;
  Recorder recorder;
  const TuneOutcome out = run_tune(evaluator, full_space(), settings, recorder);
  EXPECT_EQ(out.rollouts, 300);
  EXPECT_EQ(recorder.evaluations.size(), 300u);
  EXPECT_LT(out.best.cost, 0.8 * published) << "published " << published;
  EXPECT_EQ(out.best.failed_flights, 0);
}

TEST(Tune, OneAndTwoThreadsGiveTheSameHistory) {
  const TuningProblem problem = default_problem(2);
  TuneSettings settings;
  settings.budget_rollouts = 60;
  std::vector<Evaluation> histories[2];
  for (int threads = 1; threads <= 2; ++threads) {
    Evaluator evaluator(problem, threads);
    Recorder recorder;
    run_tune(evaluator, full_space(), settings, recorder);
    histories[threads - 1] = recorder.evaluations;
  }
  ASSERT_EQ(histories[0].size(), 30u);
  ASSERT_EQ(histories[0].size(), histories[1].size());
  for (std::size_t i = 0; i < histories[0].size(); ++i) {
    EXPECT_EQ(histories[0][i].cost, histories[1][i].cost) << "evaluation " << i;
    EXPECT_EQ(histories[0][i].gains, histories[1][i].gains) << "evaluation " << i;
  }
}

TEST(Tune, PerCandidateStreamsAreAlsoThreadIndependent) {
  TuningProblem problem = default_problem(1);
  problem.streams = NoiseStreams::kPerCandidate;
  std::vector<double> costs[2];
  for (int threads = 1; threads <= 2; ++threads) {
    Evaluator evaluator(problem, threads);
    const auto e =
        evaluator.evaluate({published_gains(), published_gains(), published_gains()}, 10);
    for (const Evaluation& x : e) costs[threads - 1].push_back(x.cost);
  }
  EXPECT_EQ(costs[0], costs[1]);
  EXPECT_NE(costs[0][0], costs[0][1]);  // Fresh noise for each candidate.
}

TEST(Tune, PolishHonoursItsShareAndNeverWorsens) {
  const TuningProblem problem = default_problem(1);
  Evaluator evaluator(problem, 2);
  TuneSettings settings;
  settings.budget_rollouts = 150;
  settings.polish = true;
  settings.polish_share = 0.4;
  Recorder recorder;
  const TuneOutcome out = run_tune(evaluator, full_space(), settings, recorder);
  ASSERT_TRUE(out.polish.has_value());
  EXPECT_LE(out.rollouts, 150);
  EXPECT_GT(out.polish->rollouts, 0);
  EXPECT_EQ(static_cast<long>(recorder.evaluations.size()), out.rollouts);
  double best = 1e300;
  for (const Evaluation& e : recorder.evaluations) best = std::min(best, e.cost);
  EXPECT_EQ(out.best.cost, best);
}

TEST(Tune, RejectsABudgetBelowOneEvaluation) {
  const TuningProblem problem = default_problem(4);
  Evaluator evaluator(problem, 1);
  TuneSettings settings;
  settings.budget_rollouts = 3;
  Recorder recorder;
  EXPECT_THROW(run_tune(evaluator, full_space(), settings, recorder), std::invalid_argument);
}

}  // namespace
}  // namespace quadtune
