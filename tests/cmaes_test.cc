#include "tuner/cmaes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "core/random.h"
#include "tuner/test_functions.h"

namespace quadtune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Strategy parameters

// Table 1 of Hansen's tutorial written out again, independently of cmaes.cc: the active weights
// (49)-(53), c_sigma and d_sigma (55), c_c (56), c_1 (57), c_mu (58), and
// E|N(0,I)| = sqrt(2) Gamma((n+1)/2) / Gamma(n/2) through std::tgamma.
struct Table1 {
  std::vector<double> w;
  double mu_eff, mu_eff_minus, c_sigma, d_sigma, c_c, c_1, c_mu, chi_n;
};

Table1 tutorial_table1(int n_int, int lambda) {
  const double n = n_int;
  const int mu = lambda / 2;
  std::vector<double> wp;
  for (int i = 1; i <= lambda; ++i) wp.push_back(std::log((lambda + 1.0) / 2.0) - std::log(i));
  double sp = 0, sp2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < mu; ++i) sp += wp[i], sp2 += wp[i] * wp[i];
  for (int i = mu; i < lambda; ++i) sn += wp[i], sn2 += wp[i] * wp[i];
  Table1 t;
  t.mu_eff = sp * sp / sp2;
  t.mu_eff_minus = sn * sn / sn2;
  t.c_sigma = (t.mu_eff + 2) / (n + t.mu_eff + 5);
  t.d_sigma = 1 + 2 * std::max(0.0, std::sqrt((t.mu_eff - 1) / (n + 1)) - 1) + t.c_sigma;
  t.c_c = (4 + t.mu_eff / n) / (n + 4 + 2 * t.mu_eff / n);
  const double alpha_cov = 2;
  t.c_1 = alpha_cov / (std::pow(n + 1.3, 2) + t.mu_eff);
  t.c_mu = std::min(1 - t.c_1, alpha_cov * (t.mu_eff - 2 + 1 / t.mu_eff) /
                                   (std::pow(n + 2, 2) + alpha_cov * t.mu_eff / 2));
  const double alpha_mu_minus = 1 + t.c_1 / t.c_mu;
  const double alpha_mueff_minus = 1 + 2 * t.mu_eff_minus / (t.mu_eff + 2);
  const double alpha_posdef_minus = (1 - t.c_1 - t.c_mu) / (n * t.c_mu);
  const double alpha = std::min({alpha_mu_minus, alpha_mueff_minus, alpha_posdef_minus});
  double sum_pos = 0, sum_neg = 0;
  for (double v : wp) (v >= 0 ? sum_pos : sum_neg) += std::abs(v);
  for (double v : wp) t.w.push_back(v >= 0 ? v / sum_pos : alpha * v / sum_neg);
  t.chi_n = std::sqrt(2.0) * std::tgamma((n + 1) / 2) / std::tgamma(n / 2);
  return t;
}

void expect_matches_table1(int n, int lambda) {
  SCOPED_TRACE(testing::Message() << "n = " << n << ", lambda = " << lambda);
  constexpr double kRel = 1e-13;
  const CmaesParameters p = cmaes_parameters(n, lambda);
  const Table1 t = tutorial_table1(n, lambda);
  EXPECT_EQ(p.dimension, n);
  EXPECT_EQ(p.lambda, lambda);
  EXPECT_EQ(p.mu, lambda / 2);
  ASSERT_EQ(p.weights.size(), lambda);
  for (int i = 0; i < lambda; ++i) EXPECT_NEAR(p.weights[i], t.w[i], kRel) << "w_" << i + 1;
  EXPECT_NEAR(p.mu_eff, t.mu_eff, kRel * t.mu_eff);
  EXPECT_NEAR(p.mu_eff_minus, t.mu_eff_minus, kRel * t.mu_eff_minus);
  EXPECT_NEAR(p.c_sigma, t.c_sigma, kRel);
  EXPECT_NEAR(p.d_sigma, t.d_sigma, kRel);
  EXPECT_NEAR(p.c_c, t.c_c, kRel);
  EXPECT_NEAR(p.c_1, t.c_1, kRel);
  EXPECT_NEAR(p.c_mu, t.c_mu, kRel);
  EXPECT_EQ(p.c_m, 1.0);
  EXPECT_NEAR(p.chi_n, t.chi_n, kRel * t.chi_n);
}

TEST(CmaesParameters, MatchTheTutorialsTable1ForOneDimension) {
  expect_matches_table1(1, 4);   // The default population for n = 1.
  expect_matches_table1(1, 7);   // Odd lambda: w'_4 = 0 is a zero positive weight.
  expect_matches_table1(1, 20);  // Large lambda relative to n: c_mu is capped by 1 - c_1.
}

TEST(CmaesParameters, MatchTheTutorialsTable1ForOtherDimensions) {
  expect_matches_table1(2, 6);
  expect_matches_table1(10, 10);
  expect_matches_table1(10, 40);
  expect_matches_table1(14, 11);
}

// n = 1, lambda = 4, worked by hand (values to 13 significant digits):
//   w' = ln 2.5 - ln i = 0.9162907318742, 0.2231435513142, -0.1823215567940, -0.4700036292457
//   mu_eff = (1.1394342831884)^2 / (0.8395887053 + 0.0497930449) = 1.459789888853
//   mu_eff^- = (-0.6523251860397)^2 / (0.0332411 + 0.2209034) = 1.674354728282
//   c_sigma = 3.459789888853 / 7.459789888853 = 0.4637918681896
//   d_sigma = 1 + 2 max(0, sqrt(0.2299) - 1) + c_sigma = 1.4637918681896
//   c_c = (4 + 1.4598) / (5 + 2.9196) = 0.6894039888610
//   c_1 = 2 / (2.3^2 + 1.4598) = 2 / 6.749789888853 = 0.2963055195693
//   c_mu = 2 (1.4598 - 2 + 0.68503) / (9 + 1.4598) = 0.02769080088919
//   alpha_mu^- = 11.7005, alpha_mueff^- = 1 + 2 (1.67435) / 3.45979 = 1.967893879149,
//   alpha_posdef^- = 24.41 -> alpha = 1.967893879149
//   w = 0.9162907/1.1394343 = 0.8041628599327, 0.1958371400673,
//       -1.9678938791 (0.1823216 / 0.6523252) = -0.5500162853285, -1.417877593821
//   E|N(0,1)| = sqrt(2 / pi) = 0.7978845608029
TEST(CmaesParameters, MatchHandComputedValuesForOneDimensionLambdaFour) {
  const CmaesParameters p = cmaes_parameters(1, 0);
  ASSERT_EQ(p.lambda, 4);
  EXPECT_EQ(p.mu, 2);
  constexpr double kTol = 1e-12;
  EXPECT_NEAR(p.weights[0], 0.8041628599327, kTol);
  EXPECT_NEAR(p.weights[1], 0.1958371400673, kTol);
  EXPECT_NEAR(p.weights[2], -0.5500162853285, kTol);
  EXPECT_NEAR(p.weights[3], -1.417877593821, kTol);
  EXPECT_NEAR(p.mu_eff, 1.459789888853, kTol);
  EXPECT_NEAR(p.mu_eff_minus, 1.674354728282, kTol);
  EXPECT_NEAR(p.c_sigma, 0.4637918681896, kTol);
  EXPECT_NEAR(p.d_sigma, 1.4637918681896, kTol);
  EXPECT_NEAR(p.c_c, 0.6894039888610, kTol);
  EXPECT_NEAR(p.c_1, 0.2963055195693, kTol);
  EXPECT_NEAR(p.c_mu, 0.02769080088919, kTol);
  EXPECT_NEAR(p.chi_n, 0.7978845608029, kTol);
}

TEST(CmaesParameters, PositiveWeightsAreTheClassicLogWeights) {
  const CmaesParameters p = cmaes_parameters(5, 9, CmaesWeights::kPositive);
  EXPECT_NEAR(p.weights.head(p.mu).sum(), 1.0, 1e-15);
  for (int i = p.mu; i < p.lambda; ++i) EXPECT_EQ(p.weights[i], 0.0) << i;
  for (int i = 1; i < p.mu; ++i) EXPECT_LT(p.weights[i], p.weights[i - 1]);
  // Only the negative weights differ from the active variant.
  const CmaesParameters active = cmaes_parameters(5, 9);
  EXPECT_EQ(active.weights.head(active.mu), p.weights.head(p.mu));
  EXPECT_EQ(active.weights[active.mu], 0.0);  // w'_5 = ln 5 - ln 5 for lambda = 9.
  EXPECT_LT(active.weights.tail(active.lambda - active.mu - 1).maxCoeff(), 0.0);
}

TEST(CmaesParameters, DefaultPopulationIsFourPlusThreeLogN) {
  EXPECT_EQ(default_population_size(1), 4);
  EXPECT_EQ(default_population_size(2), 6);    // 3 ln 2 = 2.08
  EXPECT_EQ(default_population_size(10), 10);  // 3 ln 10 = 6.91
  EXPECT_EQ(default_population_size(14), 11);  // 3 ln 14 = 7.92
  EXPECT_EQ(default_population_size(21), 13);  // 3 ln 21 = 9.13
  EXPECT_EQ(cmaes_parameters(14).lambda, 11);
}

TEST(CmaesParameters, ExpectedNormOfStandardNormal) {
  EXPECT_NEAR(expected_norm_of_standard_normal(1), std::sqrt(2.0 / std::numbers::pi), 1e-15);
  EXPECT_NEAR(expected_norm_of_standard_normal(2), std::sqrt(std::numbers::pi / 2.0), 1e-15);
  EXPECT_NEAR(expected_norm_of_standard_normal(3), 2.0 * std::sqrt(2.0 / std::numbers::pi), 1e-15);
  for (int n : {4, 10, 14, 51, 100}) {
    const double exact = std::sqrt(2.0) * std::tgamma((n + 1) / 2.0) / std::tgamma(n / 2.0);
    EXPECT_NEAR(expected_norm_of_standard_normal(n), exact, 1e-13 * exact) << n;
    // The tutorial's approximation is good to O(n^-3.5).
    const double approx = std::sqrt(n) * (1 - 1.0 / (4 * n) + 1.0 / (21.0 * n * n));
    EXPECT_NEAR(expected_norm_of_standard_normal(n), approx, 2e-3 * exact) << n;
  }
}

TEST(CmaesParameters, RejectsBadSizes) {
  EXPECT_THROW(cmaes_parameters(0), std::invalid_argument);
  EXPECT_THROW(cmaes_parameters(3, 1), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The ask/tell state

TEST(CmaesState, AskIsIdempotentAndTellChecksItsInput) {
  CmaesState state(cmaes_parameters(3), Eigen::VectorXd::Ones(3), 0.5, 1);
  EXPECT_THROW(state.tell(std::vector<double>(state.parameters().lambda, 1.0)), std::logic_error);
  const std::vector<Eigen::VectorXd> first = state.ask();
  EXPECT_EQ(state.ask(), first);
  EXPECT_EQ(static_cast<int>(first.size()), state.parameters().lambda);
  EXPECT_THROW(state.tell({1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(CmaesState(cmaes_parameters(3), Eigen::VectorXd::Ones(2), 0.5, 1),
               std::invalid_argument);
  EXPECT_THROW(CmaesState(cmaes_parameters(3), Eigen::VectorXd::Ones(3), 0.0, 1),
               std::invalid_argument);
}

// Runs ask/tell on f until a criterion ends the run or max_generations pass.
template <typename F>
CmaesState run_state(F f, Eigen::VectorXd mean, double sigma, CmaesTermination termination,
                     long max_generations = 100000) {
  CmaesState state(cmaes_parameters(static_cast<int>(mean.size())), mean, sigma, 7, termination);
  std::vector<double> costs;
  while (state.criterion() == CmaesCriterion::kNone && state.generation() < max_generations) {
    costs.clear();
    for (const Eigen::VectorXd& x : state.ask()) costs.push_back(f(x));
    state.tell(costs);
  }
  return state;
}

TEST(CmaesState, ConvergesOnTheSphereAndKeepsCovarianceSymmetricPositiveDefinite) {
  CmaesTermination off;
  off.tol_fun = off.tol_fun_hist = 0.0;
  const CmaesState state = run_state(sphere, Eigen::VectorXd::Constant(6, 3.0), 1.0, off, 300);
  EXPECT_LT(sphere(state.mean()), 1e-12);
  const Eigen::MatrixXd& C = state.covariance();
  EXPECT_EQ(C, C.transpose());
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C).eigenvalues().minCoeff(), 0.0);
  // On the sphere C stays close to isotropic.
  EXPECT_LT(state.condition(), 10.0);
}

TEST(CmaesState, FlatFunctionEndsByTolFun) {
  const CmaesState state =
      run_state([](const Eigen::VectorXd&) { return 1.0; }, Eigen::VectorXd::Zero(4), 1.0, {});
  EXPECT_EQ(state.criterion(), CmaesCriterion::kTolFun);
  EXPECT_EQ(state.generation(), 2);  // The first generation at which tolfun is checked.
}

TEST(CmaesState, TolFunHistSeesTheBestCostsOnly) {
  // Costs spread widely within each generation but the best is always 0: tolfun never holds,
  // tolfunhist does once its history is full.
  CmaesTermination only_hist;
  only_hist.tol_fun = 0.0;
  const CmaesState state =
      run_state([](const Eigen::VectorXd& x) { return x[0] < 0.0 ? 0.0 : 1.0; },
                Eigen::VectorXd::Zero(2), 1.0, only_hist);
  EXPECT_EQ(state.criterion(), CmaesCriterion::kTolFunHist);
  EXPECT_EQ(state.generation(), 10 + std::ceil(30.0 * 2 / 6));
}

TEST(CmaesState, ConvergedSphereEndsByTolX) {
  CmaesTermination t;
  t.tol_fun = t.tol_fun_hist = 0.0;
  const CmaesState state = run_state(sphere, Eigen::VectorXd::Constant(3, 1.0), 1.0, t);
  EXPECT_EQ(state.criterion(), CmaesCriterion::kTolX);
  EXPECT_LT(state.sigma() * std::sqrt(state.covariance().diagonal().maxCoeff()), 1e-11);
}

TEST(CmaesState, IllConditionedFunctionEndsByConditionCov) {
  CmaesTermination t;
  t.tol_fun = t.tol_fun_hist = t.tol_x = 0.0;
  const CmaesState state = run_state(
      [](const Eigen::VectorXd& x) { return x[0] * x[0] + 1e16 * x[1] * x[1] + 1e8 * x[2] * x[2]; },
      Eigen::VectorXd::Constant(3, 1.0), 1.0, t);
  EXPECT_EQ(state.criterion(), CmaesCriterion::kConditionCov);
  EXPECT_GT(state.condition(), 1e14);
}

TEST(CmaesState, MeanTooLargeForTheStepEndsByNoEffectAxisOrCoord) {
  // At |m| = 1e20 a step of order 1 does not change m in double precision.
  const auto linear = [](const Eigen::VectorXd& x) { return x.sum(); };
  const CmaesState axis = run_state(linear, Eigen::VectorXd::Constant(3, 1e20), 1.0, {});
  EXPECT_EQ(axis.criterion(), CmaesCriterion::kNoEffectAxis);
  EXPECT_EQ(axis.generation(), 1);
  CmaesTermination no_axis;
  no_axis.no_effect_axis = false;
  const CmaesState coord = run_state(linear, Eigen::VectorXd::Constant(3, 1e20), 1.0, no_axis);
  EXPECT_EQ(coord.criterion(), CmaesCriterion::kNoEffectCoord);
}

TEST(CmaesState, NoiseEndsByStagnation) {
  // Pure noise: neither the best nor the median cost improves over the generations.
  RandomEngine engine(derive_seed({99}));
  NormalSampler normal;
  CmaesTermination t;
  const CmaesState state = run_state([&](const Eigen::VectorXd&) { return normal(engine); },
                                     Eigen::VectorXd::Zero(2), 1.0, t);
  EXPECT_EQ(state.criterion(), CmaesCriterion::kStagnation);
  EXPECT_GE(state.generation(), 120 + 30 * 2 / 6);
}

TEST(CmaesState, LinearFunctionEndsByTolUpSigma) {
  // sigma grows geometrically on a slope; a low threshold makes the test quick.
  CmaesTermination t;
  t.tol_up_sigma = 1e3;
  const CmaesState state =
      run_state([](const Eigen::VectorXd& x) { return x[0]; }, Eigen::VectorXd::Zero(2), 1.0, t);
  EXPECT_EQ(state.criterion(), CmaesCriterion::kTolUpSigma);
}

// ---------------------------------------------------------------------------------------------
// The box transform

TEST(PeriodicBoxTransform, IsTheIdentityInsideAndSmoothAndPeriodicOutside) {
  const Box box{Eigen::Vector2d(-2.0, 10.0), Eigen::Vector2d(3.0, 11.0)};
  const double a = 0.05;
  const PeriodicBoxTransform t(box, a);
  auto map1 = [&](double u) { return t.to_box(Eigen::Vector2d(u, 0.5))[0]; };
  // Identity on [a, 1 - a] in normalised units: x = lower + width u.
  for (double u : {0.05, 0.2, 0.5, 0.77, 0.95}) EXPECT_NEAR(map1(u), -2.0 + 5.0 * u, 1e-14) << u;
  // Bounds at -a and 1 + a, reached with zero slope.
  EXPECT_NEAR(map1(-a), -2.0, 1e-14);
  EXPECT_NEAR(map1(1.0 + a), 3.0, 1e-14);
  // C^1: one-sided difference quotients agree at the joints a and 1 - a and at the mirrors.
  const double h = 1e-6;
  for (double joint : {-a, a, 1.0 - a, 1.0 + a}) {
    const double left = (map1(joint) - map1(joint - h)) / h;
    const double right = (map1(joint + h) - map1(joint)) / h;
    EXPECT_NEAR(left, right, 1e-4) << joint;
  }
  // Periodic with period 2 (1 + 2a), and inside the box everywhere.
  const double period = 2.0 * (1.0 + 2.0 * a);
  for (double u = -7.3; u < 7.3; u += 0.173) {
    EXPECT_NEAR(map1(u), map1(u + period), 1e-12) << u;
    const Eigen::VectorXd x = t.to_box(Eigen::Vector2d(u, -u * 1e6));
    EXPECT_TRUE((x.array() >= box.lower.array()).all() && (x.array() <= box.upper.array()).all());
  }
}

TEST(PeriodicBoxTransform, ToGenotypeInvertsToBox) {
  const Box box{Eigen::Vector3d(0.0, -1.0, 100.0), Eigen::Vector3d(1.0, 1.0, 1000.0)};
  const PeriodicBoxTransform t(box);
  for (const Eigen::Vector3d& x :
       {Eigen::Vector3d(0.0, -1.0, 100.0), Eigen::Vector3d(1, 1, 1000),
        Eigen::Vector3d(0.01, 0.95, 120.0), Eigen::Vector3d(0.5, 0.0, 555.5)}) {
    const Eigen::VectorXd u = t.to_genotype(x);
    EXPECT_TRUE((u.array() >= -0.05 - 1e-15).all() && (u.array() <= 1.05 + 1e-15).all());
    EXPECT_LT((t.to_box(u) - x).cwiseQuotient(box.upper - box.lower).cwiseAbs().maxCoeff(), 1e-12);
  }
  EXPECT_THROW(PeriodicBoxTransform(box, 0.0), std::invalid_argument);
  EXPECT_THROW(PeriodicBoxTransform(box, 0.6), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// The optimiser

struct Recorder {
  std::vector<Eigen::VectorXd> points;
  std::vector<std::size_t> batch_sizes;
};

BatchObjective recording(TestFunction f, Recorder& recorder, Eigen::VectorXd shift = {}) {
  return [f, &recorder, shift](const std::vector<Eigen::VectorXd>& points,
                               std::vector<double>& costs) {
    recorder.batch_sizes.push_back(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      recorder.points.push_back(points[i]);
      costs[i] = evaluate(f, shift.size() > 0 ? Eigen::VectorXd(points[i] - shift) : points[i]);
    }
  };
}

Box cube(int n, double half_width) {
  return {Eigen::VectorXd::Constant(n, -half_width), Eigen::VectorXd::Constant(n, half_width)};
}

// Evaluations to reach f <= 1e-10 in 10-D from a start uniform in [-4, 4]^10, box [-5, 5]^10,
// sigma0 = 2 (the optbench setup). The limits below are about 1.4 times the slowest of 11 seeds
// measured with this implementation (sphere 1834, ellipsoid 4807, Rosenbrock median 5534), which
// is in line with pycma's own check of 10-D Rosenbrock (< 6500 evaluations, "typically < 5500",
// cma/sigma_adaptation.py). They would catch a learning rate or damping off by a factor of two:
// halving c_sigma / d_sigma fails the sphere, dropping the active update fails the ellipsoid,
// dropping the rank-one update fails Rosenbrock.
long evaluations_to_target(TestFunction f, std::uint64_t seed, long budget) {
  const int n = 10;
  RandomEngine engine(derive_seed({seed, 1234}));
  Eigen::VectorXd start(n);
  for (int i = 0; i < n; ++i)
    start[i] = -4.0 + 8.0 * static_cast<double>(engine() >> 11) * 0x1.0p-53;
  OptimizerSettings settings;
  settings.seed = seed;
  settings.max_evaluations = budget;
  settings.target_value = 1e-10;
  settings.initial_step_fraction = 0.2;
  CmaesOptimizer cmaes;
  Recorder recorder;
  const OptimizerResult r = cmaes.minimize(recording(f, recorder), start, cube(n, 5.0), settings);
  EXPECT_EQ(r.stop_reason, StopReason::kTarget)
      << to_string(f) << " seed " << seed << ": " << r.detail;
  EXPECT_LE(r.best_cost, 1e-10);
  EXPECT_EQ(r.evaluations, static_cast<long>(recorder.points.size()));
  return r.evaluations;
}

TEST(CmaesOptimizer, ReachesTargetOnTenDimensionalSphere) {
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    EXPECT_LE(evaluations_to_target(TestFunction::kSphere, seed, 20000), 2500) << seed;
  }
}

TEST(CmaesOptimizer, ReachesTargetOnTenDimensionalEllipsoid) {
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    EXPECT_LE(evaluations_to_target(TestFunction::kEllipsoid, seed, 50000), 7000) << seed;
  }
}

TEST(CmaesOptimizer, ReachesTargetOnTenDimensionalRosenbrock) {
  // About one run in five ends in Rosenbrock's local minimum near x_1 = -1 and needs a restart,
  // so the single-run limit applies to the median and the others get the restart's budget.
  std::vector<long> evaluations;
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    evaluations.push_back(evaluations_to_target(TestFunction::kRosenbrock, seed, 100000));
  }
  std::sort(evaluations.begin(), evaluations.end());
  EXPECT_LE(evaluations[2], 8000);
  EXPECT_LE(evaluations[4], 40000);
}

TEST(CmaesOptimizer, HonoursBoundsAndFindsAMinimiserOnTheBoundary) {
  // Sphere centred at (3, 0.5, -3, 0) in [-1, 1]^4: the constrained minimiser is (1, 0.5, -1, 0).
  const Eigen::Vector4d centre(3.0, 0.5, -3.0, 0.0);
  const Eigen::Vector4d expected(1.0, 0.5, -1.0, 0.0);
  const Box box = cube(4, 1.0);
  Recorder recorder;
  OptimizerSettings settings;
  settings.max_evaluations = 3000;
  const OptimizerResult r = CmaesOptimizer().minimize(
      recording(TestFunction::kSphere, recorder, centre), Eigen::VectorXd::Zero(4), box, settings);
  for (const Eigen::VectorXd& x : recorder.points) {
    ASSERT_TRUE((x.array() >= box.lower.array()).all() && (x.array() <= box.upper.array()).all());
  }
  EXPECT_LT((r.best_point - expected).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(r.best_cost, (expected - centre).squaredNorm(), 1e-10);
}

TEST(CmaesOptimizer, UsesExactlyTheBudgetCuttingTheLastGeneration) {
  Recorder recorder;
  OptimizerSettings settings;
  settings.max_evaluations = 1003;  // lambda = 10: 100 generations and 3 points.
  const OptimizerResult r =
      CmaesOptimizer().minimize(recording(TestFunction::kRosenbrock, recorder),
                                Eigen::VectorXd::Zero(10), cube(10, 5.0), settings);
  EXPECT_EQ(r.stop_reason, StopReason::kBudget);
  EXPECT_EQ(r.evaluations, 1003);
  EXPECT_EQ(recorder.points.size(), 1003u);
  EXPECT_EQ(recorder.batch_sizes.back(), 3u);
  EXPECT_EQ(recorder.batch_sizes.front(), 10u);
  double best = kInf;
  for (const Eigen::VectorXd& x : recorder.points) best = std::min(best, rosenbrock(x));
  EXPECT_EQ(r.best_cost, best);
}

TEST(CmaesOptimizer, SameSeedGivesTheSameSequenceOfPoints) {
  auto run = [](std::uint64_t seed) {
    Recorder recorder;
    OptimizerSettings settings;
    settings.seed = seed;
    settings.max_evaluations = 3000;  // Enough for a restart on Rastrigin.
    CmaesOptimizer cmaes;
    cmaes.minimize(recording(TestFunction::kRastrigin, recorder), Eigen::VectorXd::Zero(3),
                   cube(3, 5.12), settings);
    EXPECT_GE(cmaes.run_log().size(), 2u);
    return recorder.points;
  };
  const std::vector<Eigen::VectorXd> a = run(42);
  const std::vector<Eigen::VectorXd> b = run(42);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "point " << i;
  EXPECT_NE(run(43)[0], a[0]);
}

TEST(CmaesOptimizer, IpopRestartsWithDoubledPopulationOnRastrigin) {
  // Rastrigin in 5-D from the corner region: the default population nearly always ends in a local
  // minimum; IPOP's larger populations smooth the landscape out.
  OptimizerSettings settings;
  settings.seed = 3;
  settings.max_evaluations = 200000;
  settings.target_value = 1e-8;
  settings.initial_step_fraction = 0.2;
  CmaesOptimizer cmaes;
  Recorder recorder;
  const OptimizerResult r =
      cmaes.minimize(recording(TestFunction::kRastrigin, recorder),
                     Eigen::VectorXd::Constant(5, 4.0), cube(5, 5.12), settings);
  const std::vector<CmaesRunRecord>& log = cmaes.run_log();
  ASSERT_GE(log.size(), 2u) << r.detail;
  long total = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    EXPECT_EQ(log[i].restart, static_cast<int>(i));
    EXPECT_EQ(log[i].lambda, default_population_size(5) << i);
    if (i + 1 < log.size()) {
      EXPECT_NE(log[i].criterion, CmaesCriterion::kNone) << i;
    }
    total += log[i].evaluations;
  }
  EXPECT_EQ(total, r.evaluations);
  EXPECT_GT(log.front().best_cost, 1e-8);  // The first run alone did not succeed...
  EXPECT_EQ(r.stop_reason, StopReason::kTarget) << r.detail;  // ... the restarts did.
  // The restarts start elsewhere: the first point of run 1 is not near the start.
  const std::size_t first_of_run1 = static_cast<std::size_t>(log[0].evaluations);
  EXPECT_GT((recorder.points[first_of_run1] - Eigen::VectorXd::Constant(5, 4.0)).norm(), 1.0);
}

TEST(CmaesOptimizer, RestartMeansAreUniformInTheBoxNotInTheUnitBox) {
  // A constant cost ends every run by tolfun after two generations, so each restart costs
  // 2 lambda points; growth 1 keeps lambda fixed. The box is neither [0, 1]^n nor centred on 0,
  // so a mean drawn in [0, 1]^n and read as a point of the box would pile up on its lower face.
  CmaesOptions options;
  options.max_restarts = 60;
  options.population_growth = 1;
  CmaesOptimizer cmaes(options);
  const Box box{Eigen::Vector3d(10.0, -7.0, -1000.0), Eigen::Vector3d(30.0, -3.0, 1000.0)};
  const BatchObjective flat = [](const std::vector<Eigen::VectorXd>& points,
                                 std::vector<double>& costs) {
    std::fill(costs.begin(), costs.begin() + static_cast<long>(points.size()), 1.0);
  };
  OptimizerSettings settings;
  settings.max_evaluations = 100000;
  cmaes.minimize(flat, Eigen::Vector3d(20.0, -5.0, 0.0), box, settings);
  const std::vector<CmaesRunRecord>& log = cmaes.run_log();
  ASSERT_EQ(log.size(), 61u);
  EXPECT_EQ(log[0].start_mean, Eigen::Vector3d(20.0, -5.0, 0.0));
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE(testing::Message() << "coordinate " << i);
    const double width = box.upper[i] - box.lower[i];
    double lowest = kInf, highest = -kInf, sum = 0.0;
    for (std::size_t r = 1; r < log.size(); ++r) {
      const double s = (log[r].start_mean[i] - box.lower[i]) / width;  // In [0, 1].
      ASSERT_GE(s, 0.0);
      ASSERT_LE(s, 1.0);
      lowest = std::min(lowest, s);
      highest = std::max(highest, s);
      sum += s;
    }
    // 60 uniform draws: the extremes lie within 10 % of the faces unless p = 2 * 0.9^60 = 0.4 %,
    // and the mean within 0.15 of 1/2 (more than 4 standard deviations, 0.037).
    EXPECT_LT(lowest, 0.1);
    EXPECT_GT(highest, 0.9);
    EXPECT_NEAR(sum / 60.0, 0.5, 0.15);
  }
}

TEST(CmaesOptimizer, MaxRestartsEndsTheRunAsConverged) {
  CmaesOptions options;
  options.max_restarts = 0;
  CmaesOptimizer cmaes(options);
  OptimizerSettings settings;
  settings.max_evaluations = 100000;
  const OptimizerResult r =
      cmaes.minimize(batch_objective(TestFunction::kSphere), Eigen::VectorXd::Constant(2, 1.0),
                     cube(2, 2.0), settings);
  EXPECT_EQ(r.stop_reason, StopReason::kConverged);
  ASSERT_EQ(cmaes.run_log().size(), 1u);
  EXPECT_NE(cmaes.run_log()[0].criterion, CmaesCriterion::kNone);
  EXPECT_LT(r.evaluations, settings.max_evaluations);
  EXPECT_LT(r.best_cost, 1e-12);
}

TEST(CmaesOptimizer, StopRequestEndsTheRunBetweenBatches) {
  int polls = 0;
  OptimizerSettings settings;
  settings.stop_requested = [&polls] { return ++polls > 3; };
  const OptimizerResult r =
      CmaesOptimizer().minimize(batch_objective(TestFunction::kSphere),
                                Eigen::VectorXd::Constant(4, 1.0), cube(4, 2.0), settings);
  EXPECT_EQ(r.stop_reason, StopReason::kStopRequested);
  EXPECT_EQ(r.evaluations, 3 * default_population_size(4));
  EXPECT_EQ(r.best_cost, sphere(r.best_point));
}

TEST(CmaesOptimizer, ObjectiveExceptionIsRethrownAndTheBestWasReported) {
  struct Boom {};
  int calls = 0;
  double best_seen = kInf;
  double best_reported = kInf;
  const BatchObjective objective = [&](const std::vector<Eigen::VectorXd>& points,
                                       std::vector<double>& costs) {
    if (++calls == 5) throw Boom{};
    for (std::size_t i = 0; i < points.size(); ++i) {
      costs[i] = sphere(points[i]);
      best_seen = std::min(best_seen, costs[i]);
    }
  };
  OptimizerSettings settings;
  settings.on_new_best = [&](const Eigen::VectorXd& x, double cost, long) {
    EXPECT_EQ(cost, sphere(x));
    best_reported = cost;
  };
  EXPECT_THROW(CmaesOptimizer().minimize(objective, Eigen::VectorXd::Constant(3, 1.0), cube(3, 2.0),
                                         settings),
               Boom);
  EXPECT_EQ(calls, 5);
  EXPECT_EQ(best_reported, best_seen);
}

TEST(CmaesOptimizer, RejectsBadProblemsAndOptions) {
  OptimizerSettings settings;
  CmaesOptimizer cmaes;
  const auto f = batch_objective(TestFunction::kSphere);
  EXPECT_THROW(cmaes.minimize(f, Eigen::VectorXd::Zero(2), cube(3, 1.0), settings),
               std::invalid_argument);
  EXPECT_THROW(cmaes.minimize(f, Eigen::VectorXd::Constant(2, 2.0), cube(2, 1.0), settings),
               std::invalid_argument);
  Box inverted = cube(2, 1.0);
  std::swap(inverted.lower, inverted.upper);
  EXPECT_THROW(cmaes.minimize(f, Eigen::VectorXd::Zero(2), inverted, settings),
               std::invalid_argument);
  settings.max_evaluations = 0;
  EXPECT_THROW(cmaes.minimize(f, Eigen::VectorXd::Zero(2), cube(2, 1.0), settings),
               std::invalid_argument);
  CmaesOptions options;
  options.max_restarts = -1;
  EXPECT_THROW(CmaesOptimizer{options}, std::invalid_argument);
}

}  // namespace
}  // namespace quadtune
