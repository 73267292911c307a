// Whole tuning runs on the CrazyS plant: they beat the published set, and they are the same run
// whatever the thread count.
#include "tuner/tune.h"

#include <gtest/gtest.h>

#include "io/flight_options.h"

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

// On the nominal plant without noise, where the published set keeps every constraint, so that the
// comparison is of performance and not of a penalty the published set pays.
TEST(Tune, AFewHundredRolloutsBeatThePublishedSet) {
  TuningProblem problem;
  problem.scenarios = {Scenario{}};
  Evaluator evaluator(problem, 2);
  const double published = evaluator.evaluate({published_gains()}, -1).front().cost;
  TuneSettings settings;
  settings.budget_rollouts = 300;
  Recorder recorder;
  const TuneOutcome out = run_tune(evaluator, full_space(), settings, recorder);
  EXPECT_EQ(out.rollouts, 300);
  EXPECT_EQ(recorder.evaluations.size(), 300u);
  ASSERT_EQ(evaluator.evaluate({published_gains()}, -1).front().violating_flights, 0);
  EXPECT_LT(out.best.cost, 0.8 * published) << "published " << published;
  EXPECT_EQ(out.best.failed_flights, 0);
  EXPECT_EQ(out.best.violating_flights, 0);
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

// The refinement spends its share from the global search's best, and the global search is
// answered the cost without the nominal budget: with a budget every flight breaks (a limit of
// 0), a search that saw the whole cost would be answered the same ranking plus a term that
// differs between candidates, and its history would differ from one without the budget only in
// that term; the refinement then starts from the search's best by that ranking.
TEST(Tune, TheRefinementStartsFromTheSearchesBestAndPricesTheNominalBudget) {
  TuningProblem problem = default_problem(1);
  TuningProblem unbudgeted = problem;
  problem.weights.nominal_saturation_limit = 0.0;
  unbudgeted.weights.nominal_saturation_limit = 1.0;
  TuneSettings settings;
  settings.budget_rollouts = 120;
  settings.refine_algorithm = "sbplx";
  settings.refine_share = 0.25;
  Evaluator with_budget(problem, 2), without_budget(unbudgeted, 2);
  Recorder a, b;
  const TuneOutcome out = run_tune(with_budget, full_space(), settings, a);
  run_tune(without_budget, full_space(), settings, b);
  ASSERT_TRUE(out.refine.has_value());
  EXPECT_EQ(out.search.evaluations, 90);  // (120 - 30) rollouts of one scenario.
  EXPECT_GT(out.refine->evaluations, 0);
  EXPECT_LE(out.rollouts, 120);
  ASSERT_EQ(a.evaluations.size(), b.evaluations.size());
  // The global search asked for the same candidates with and without the budget.
  for (long i = 0; i < out.search.evaluations; ++i) {
    EXPECT_EQ(a.evaluations[i].gains, b.evaluations[i].gains) << i;
  }
  // Every cost holds the budget's part, and the best is the lowest of them.
  double best = 1e300;
  bool priced = false;
  for (const Evaluation& e : a.evaluations) {
    best = std::min(best, e.cost);
    priced = priced || e.nominal_excess > 0.0;
  }
  EXPECT_TRUE(priced);
  EXPECT_EQ(out.best.cost, best);
}

// A 6 s flight (a 1 m climb and a step aside, then a 2 s hold) and three searched gains: the
// polish's batches are small and quick, with a Jacobian of 2 n + 1 = 7 flights.
TuningProblem short_problem() {
  TuningProblem p = default_problem(1);
  p.trajectory =
      QuinticTrajectory({{0.0, {0.0, 0.0, 0.0}}, {2.0, {0.0, 0.0, 1.0}}, {4.0, {0.5, 0.0, 1.0}}});
  p.options.hold_s = 2.0;
  return p;
}
constexpr long kShortJacobian = 7;

SearchSpace outer_loop_space() {
  std::array<bool, kGainCount> free{};
  free[gain_index("kp")] = free[gain_index("kd")] = free[gain_index("k1")] = true;
  return SearchSpace(default_gain_bounds(), free, true, published_gains());
}

// Every evaluation of a tune on `threads` threads, in order; its outcome in `out`.
std::vector<Evaluation> tune_history(const TuningProblem& problem, const SearchSpace& space,
                                     const TuneSettings& settings, int threads, TuneOutcome& out) {
  Evaluator evaluator(problem, threads);
  Recorder recorder;
  out = run_tune(evaluator, space, settings, recorder);
  return recorder.evaluations;
}

// `size` evaluations each, the same candidates and costs.
void expect_same_history(const std::vector<Evaluation>& a, const std::vector<Evaluation>& b,
                         std::size_t size) {
  ASSERT_EQ(a.size(), size);
  ASSERT_EQ(b.size(), size);
  for (std::size_t i = 0; i < size; ++i) {
    EXPECT_EQ(a[i].cost, b[i].cost) << "evaluation " << i;
    EXPECT_EQ(a[i].gains, b[i].gains) << "evaluation " << i;
  }
}

// The CMA-ES refinement (the parallel one): whole generations of the tune's population, all near
// the search's best (its step is kCmaesRefineStep, a fifteenth of the search's), on the whole
// cost; the same run on one thread and on two.
TEST(Tune, ACmaesRefinementAsksForWholeGenerationsNearTheSearchesBest) {
  const TuningProblem problem = short_problem();
  const SearchSpace space = outer_loop_space();
  TuneSettings settings;
  settings.budget_rollouts = 80;
  settings.refine_algorithm = "cmaes";
  settings.refine_share = 0.4;  // 32 evaluations: two generations of 16.
  TuneOutcome out;
  const std::vector<Evaluation> histories[2] = {tune_history(problem, space, settings, 1, out),
                                                tune_history(problem, space, settings, 2, out)};
  expect_same_history(histories[0], histories[1], 80);
  ASSERT_TRUE(out.refine.has_value());
  EXPECT_EQ(out.search.evaluations, 48);
  EXPECT_EQ(out.refine->evaluations, 32);
  EXPECT_EQ(out.refine_step_fraction, kCmaesRefineStep);
  // The search's best, by the cost it was answered (without the nominal budget).
  std::size_t search_best = 0;
  for (std::size_t i = 1; i < 48; ++i) {
    if (histories[0][i].terms.total() < histories[0][search_best].terms.total()) search_best = i;
  }
  const Eigen::VectorXd centre = space.to_coordinates(histories[0][search_best].gains);
  double farthest_refined = 0.0, farthest_searched = 0.0;
  for (std::size_t i = 0; i < 80; ++i) {
    const double d = (space.to_coordinates(histories[0][i].gains) - centre).cwiseAbs().maxCoeff();
    double& farthest = i < 48 ? farthest_searched : farthest_refined;
    farthest = std::max(farthest, d);
  }
  // Within six steps of the centre on every coordinate, where the search roamed far wider.
  EXPECT_LT(farthest_refined, 6 * kCmaesRefineStep);
  EXPECT_GT(farthest_searched, 10 * kCmaesRefineStep);
  // The refinement draws from a stream of its own: its first candidate is not the search's first
  // one moved to the new centre and scaled to the new step, as the run's own seed would give.
  const Eigen::VectorXd start = space.start_coordinates();
  const Eigen::VectorXd searched = space.to_coordinates(histories[0][0].gains) - start;
  const Eigen::VectorXd refined = space.to_coordinates(histories[0][48].gains) - centre;
  EXPECT_GT((refined / kCmaesRefineStep - searched / settings.initial_step_fraction).norm(), 0.1);
}

// An NLopt refinement starts with the search's step unless told otherwise.
TEST(Tune, AnNloptRefinementStartsWithTheSearchesStepUnlessGivenOne) {
  const TuningProblem problem = short_problem();
  TuneSettings settings;
  settings.budget_rollouts = 40;
  settings.refine_share = 0.25;
  for (const double step : {0.0, 0.05}) {
    settings.refine_step_fraction = step;
    Evaluator evaluator(problem, 2);
    Recorder recorder;
    const TuneOutcome out = run_tune(evaluator, outer_loop_space(), settings, recorder);
    ASSERT_TRUE(out.refine.has_value());
    EXPECT_EQ(out.refine_step_fraction, step > 0.0 ? step : settings.initial_step_fraction);
  }
}

// Two NLopt refinement runs side by side (the default): both from the search's best, the second
// with twice the step, their candidates in pairs, run 1's first; the better run is the
// refinement's; the same on one thread and on two; one run is the single refinement.
TEST(Tune, TwoRefinementRunsFlyTheirCandidatesInPairsAndTheBetterIsKept) {
  const TuningProblem problem = short_problem();
  const SearchSpace space = outer_loop_space();
  TuneSettings settings;
  settings.budget_rollouts = 60;
  settings.refine_share = 0.4;  // 24 evaluations, 12 a run.
  ASSERT_EQ(settings.refine_runs, 2);
  TuneOutcome out;
  const std::vector<Evaluation> histories[2] = {tune_history(problem, space, settings, 1, out),
                                                tune_history(problem, space, settings, 2, out)};
  expect_same_history(histories[0], histories[1], 60);
  ASSERT_EQ(out.search.evaluations, 36);
  ASSERT_EQ(out.refine_runs.size(), 2u);
  EXPECT_EQ(out.refine_runs[0].step_fraction, settings.initial_step_fraction);
  EXPECT_EQ(out.refine_runs[1].step_fraction, 2 * settings.initial_step_fraction);
  EXPECT_EQ(out.refine_runs[0].result.evaluations, 12);
  EXPECT_EQ(out.refine_runs[1].result.evaluations, 12);
  ASSERT_TRUE(out.refine.has_value());
  EXPECT_EQ(out.refine->evaluations, 24);
  const double best =
      std::min(out.refine_runs[0].result.best_cost, out.refine_runs[1].result.best_cost);
  EXPECT_EQ(out.refine->best_cost, best);

  // Each run's first candidate is its start, the search's best; its second, a step along one
  // coordinate, twice as far for run 2.
  const std::vector<Evaluation>& h = histories[0];
  std::size_t search_best = 0;
  for (std::size_t i = 1; i < 36; ++i) {
    if (h[i].terms.total() < h[search_best].terms.total()) search_best = i;
  }
  EXPECT_EQ(h[36].gains, h[search_best].gains);
  EXPECT_EQ(h[37].gains, h[search_best].gains);
  const Eigen::VectorXd centre = space.to_coordinates(h[search_best].gains);
  const Eigen::VectorXd first_step = space.to_coordinates(h[38].gains) - centre;
  const Eigen::VectorXd second_step = space.to_coordinates(h[39].gains) - centre;
  EXPECT_NEAR(first_step.cwiseAbs().maxCoeff(), settings.initial_step_fraction, 1e-12);
  EXPECT_NEAR((second_step - 2 * first_step).norm(), 0.0, 1e-12);
  // Each run's best is among its own candidates: run 1's are the even ones after the search.
  for (std::size_t k = 0; k < 2; ++k) {
    double lowest = 1e300;
    for (std::size_t i = 36 + k; i < 60; i += 2) lowest = std::min(lowest, h[i].cost);
    EXPECT_EQ(out.refine_runs[k].result.best_cost, lowest) << "run " << k + 1;
  }

  settings.refine_runs = 1;
  Evaluator evaluator(problem, 2);
  Recorder recorder;
  const TuneOutcome one = run_tune(evaluator, space, settings, recorder);
  EXPECT_TRUE(one.refine_runs.empty());
  EXPECT_EQ(one.refine->evaluations, 24);
  EXPECT_NE(recorder.evaluations[37].gains, recorder.evaluations[36].gains);  // Not a pair.
}

// Past the whole range the steps halve instead, so that no two runs fly alike; never more runs
// than evaluations.
TEST(Tune, RefinementRunsNeverShareAStepAndEachFliesAtLeastOnce) {
  const TuningProblem problem = short_problem();
  TuneSettings settings;
  settings.budget_rollouts = 60;
  settings.refine_share = 0.4;
  settings.refine_step_fraction = 0.3;
  settings.refine_runs = 4;
  Evaluator evaluator(problem, 2);
  Recorder recorder;
  const TuneOutcome out = run_tune(evaluator, outer_loop_space(), settings, recorder);
  ASSERT_EQ(out.refine_runs.size(), 4u);
  const double steps[] = {0.3, 0.6, 0.15, 0.075};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(out.refine_runs[k].step_fraction, steps[k]) << "run " << k + 1;
    EXPECT_EQ(out.refine_runs[k].result.evaluations, 6) << "run " << k + 1;
  }

  settings.budget_rollouts = 11;
  settings.refine_share = 0.1;  // One evaluation: one run.
  Recorder one;
  const TuneOutcome single = run_tune(evaluator, outer_loop_space(), settings, one);
  EXPECT_TRUE(single.refine_runs.empty());
  ASSERT_TRUE(single.refine.has_value());
  EXPECT_EQ(single.refine->evaluations, 1);
}

TEST(Tune, RejectsFewerThanOneRefinementRun) {
  const TuningProblem problem = short_problem();
  Evaluator evaluator(problem, 1);
  TuneSettings settings;
  settings.budget_rollouts = 20;
  settings.refine_runs = 0;
  Recorder recorder;
  EXPECT_THROW(run_tune(evaluator, outer_loop_space(), settings, recorder), std::invalid_argument);
}

// Records when progress is reported: the evaluations so far at each call.
struct ProgressRecorder : Recorder {
  std::vector<long> progress;
  void on_progress(long evaluations, const Evaluation&) override {
    progress.push_back(evaluations);
  }
};

// A tune of the short problem with a polish of `share` of `budget`.
TuneOutcome short_polished_tune(long budget, double share, TuneObserver& observer) {
  const TuningProblem problem = short_problem();
  Evaluator evaluator(problem, 2);
  TuneSettings settings;
  settings.budget_rollouts = budget;
  settings.refine_algorithm = "";  // The polish straight after the search.
  settings.polish = true;
  settings.polish_share = share;
  return run_tune(evaluator, outer_loop_space(), settings, observer);
}

TEST(Tune, ThePolishReportsProgressAfterEveryBatchSoThatCheckpointsGoOn) {
  ProgressRecorder recorder;
  // 100 search evaluations, 100 polish flights.
  const TuneOutcome out = short_polished_tune(200, 0.5, recorder);
  ASSERT_TRUE(out.polish.has_value());
  ASSERT_TRUE(out.polish->ran);
  std::vector<long> polish_progress;
  for (long evaluations : recorder.progress) {
    if (evaluations > 100) polish_progress.push_back(evaluations);
  }
  // A report after each of the polish's batches: no batch is larger than one Jacobian, so the
  // rows a checkpoint has to wait for stay bounded.
  ASSERT_GE(polish_progress.size(), 5u);
  long previous = 100;
  for (long evaluations : polish_progress) {
    EXPECT_GE(evaluations, previous);
    EXPECT_LE(evaluations - previous, kShortJacobian);
    previous = evaluations;
  }
  EXPECT_EQ(recorder.progress.back(), out.evaluations);
}

TEST(Tune, ThePolishSpendsItsBudgetOnIterationsAndSaysWhatCeresDid) {
  Recorder recorder;
  const TuneOutcome out = short_polished_tune(200, 0.5, recorder);
  ASSERT_TRUE(out.polish.has_value());
  const PolishResult& p = *out.polish;
  ASSERT_TRUE(p.ran);
  constexpr long kJacobian = kShortJacobian;
  // The budget ends the polish between iterations, never inside one (Ceres' FAILURE), and each
  // iteration after the first Jacobian costs at most a Jacobian: no line search spends it.
  EXPECT_NE(p.termination, "FAILURE") << p.message;
  EXPECT_LE(p.rollouts, 100);
  if (p.termination == "USER_SUCCESS") {
    EXPECT_GT(p.rollouts + kJacobian, 100) << p.message;
  }
  EXPECT_GE(p.iterations, (p.rollouts - kJacobian) / kJacobian) << p.report;
  EXPECT_GE(p.iterations, p.successful_steps);
  EXPECT_EQ(p.cost_before, out.search.best_cost);
  EXPECT_EQ(p.cost_after, out.best.cost);
  EXPECT_EQ(p.improved, p.cost_after < p.cost_before);
  EXPECT_GT(p.ceres_initial_cost, 0.0);
  EXPECT_LE(p.ceres_final_cost, p.ceres_initial_cost);
  EXPECT_FALSE(p.message.empty());
}

// Why Ceres stopped, in words: our budget callback's stop is not "USER_SUCCESS (User callback
// returned SOLVER_TERMINATE_SUCCESSFULLY.)".
TEST(Tune, ThePolishLineSaysWhyCeresStoppedInWords) {
  PolishResult p;
  p.ran = true;
  p.iterations = 3;
  p.successful_steps = 2;
  p.termination = "USER_SUCCESS";
  p.message = "User callback returned SOLVER_TERMINATE_SUCCESSFULLY.";
  p.rollouts = 98;
  const std::string budget = polish_summary_line(p);
  EXPECT_EQ(budget.find("USER_SUCCESS"), std::string::npos) << budget;
  EXPECT_EQ(budget.find("User callback"), std::string::npos) << budget;
  EXPECT_NE(budget.find("3 iterations (2 accepted), stopped by its budget: one more step would "
                        "fly more rollouts than it has left; cost"),
            std::string::npos)
      << budget;
  p.stopped_on_request = true;
  EXPECT_NE(polish_summary_line(p).find(", stopped on request; cost"), std::string::npos);
  p.termination = "CONVERGENCE";
  p.message = "Function tolerance reached. |cost_change|/cost: 1e-07 <= 1e-06";
  EXPECT_NE(polish_summary_line(p).find(", converged (Function tolerance reached."),
            std::string::npos);
}

TEST(Tune, APolishBudgetBelowAJacobianAndAStepIsSkippedAndSaysSo) {
  Recorder recorder;
  const TuneOutcome out = short_polished_tune(100, 0.13, recorder);  // 13 flights < 2 x 7.
  ASSERT_TRUE(out.polish.has_value());
  EXPECT_FALSE(out.polish->ran);
  EXPECT_EQ(out.polish->termination, "SKIPPED");
  EXPECT_EQ(out.polish->rollouts, 0);
  EXPECT_NE(out.polish->message.find("less than a Jacobian and one step (14 rollouts)"),
            std::string::npos)
      << out.polish->message;
  EXPECT_EQ(polish_summary_line(*out.polish).rfind("polish: skipped, ", 0), 0u);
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
