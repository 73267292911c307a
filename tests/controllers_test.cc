// The laws beside the seed's (core/controllers/reaching_laws.h): each reduces to the seed's law at
// its neutral gains, keeps the sliding condition on the design plant, super-twisting converges
// in finite time within its Lyapunov bound, and pinned flights of each law on both plants.
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/smc_controller.h"
#include "sim/design_plant.h"
#include "sim/rollout.h"

namespace quadtune {
namespace {

struct RowRecorder : TraceSink {
  std::vector<TraceRow> rows;
  void record(const TraceRow& row) override { rows.push_back(row); }
};

Gains with_law(Gains gains, ControllerKind kind, const std::array<double, kMaxExtraGains>& extra) {
  gains.controller = kind;
  gains.extra = extra;
  return gains;
}

RolloutResult fly_on(PlantKind plant, const Gains& gains, TraceSink* trace = nullptr,
                     const QuinticTrajectory& trajectory = default_trajectory()) {
  const VehicleParams model = crazyflie2();
  Scenario scenario;
  scenario.plant = plant;
  const SimulationOptions options;
  return fly({model, gains, trajectory, scenario, options, {}}, trace);
}

// Bit for bit: every row of the trace (state, reference, wrench, commands, surfaces).
void expect_same_bits(const std::vector<TraceRow>& a, const std::vector<TraceRow>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto same = [](const auto& x, const auto& y) {
      return std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0;
    };
    ASSERT_TRUE(same(a[k].position_m, b[k].position_m) && same(a[k].euler_rad, b[k].euler_rad) &&
                same(a[k].wrench, b[k].wrench) &&
                same(a[k].rotor_command_rad_s, b[k].rotor_command_rad_s) &&
                same(a[k].surface, b[k].surface))
        << "row " << k;
  }
}

// The design plant needs more x/y damping than the published kd = 1 (reference sheet).
Gains base_gains(PlantKind plant) {
  Gains g = published_gains();
  if (plant == PlantKind::kDesign) g.kd = 5.0;
  return g;
}

class NeutralReduction : public ::testing::TestWithParam<PlantKind> {};

TEST_P(NeutralReduction, EveryLawIsTheSeedBitForBit) {
  const Gains seed = base_gains(GetParam());
  RowRecorder reference;
  const RolloutResult r = fly_on(GetParam(), seed, &reference);
  ASSERT_EQ(r.status, RolloutStatus::kOk);
  for (const ControllerKind kind :
       {ControllerKind::kSigmoid, ControllerKind::kSuperTwisting, ControllerKind::kSmooth}) {
    RowRecorder flown;
    fly_on(GetParam(), with_law(seed, kind, neutral_extra_gains(kind)), &flown);
    SCOPED_TRACE(std::string(to_string(kind)));
    expect_same_bits(reference.rows, flown.rows);
  }
}

// With a yaw reference the yaw law carries its desired acceleration (LawTerm::kDesired), which
// every law must pass through unchanged at neutral gains.
TEST_P(NeutralReduction, EveryLawIsTheSeedBitForBitOnATurningTrajectory) {
  const Gains seed = base_gains(GetParam());
  const QuinticTrajectory turning =
      QuinticTrajectory({{0.0, {0, 0, 0}}, {5.0, {0, 0, 1}, 0.5}, {12.0, {0.5, 0.5, 1}, -0.5}});
  RowRecorder reference;
  const RolloutResult r = fly_on(GetParam(), seed, &reference, turning);
  ASSERT_EQ(r.status, RolloutStatus::kOk);
  for (const ControllerKind kind :
       {ControllerKind::kSigmoid, ControllerKind::kSuperTwisting, ControllerKind::kSmooth}) {
    RowRecorder flown;
    fly_on(GetParam(), with_law(seed, kind, neutral_extra_gains(kind)), &flown, turning);
    SCOPED_TRACE(std::string(to_string(kind)));
    expect_same_bits(reference.rows, flown.rows);
  }
}

INSTANTIATE_TEST_SUITE_P(BothPlants, NeutralReduction,
                         ::testing::Values(PlantKind::kCrazyS, PlantKind::kDesign));

TEST(SmoothLaw, IsAContinuouslyDifferentiableSaturation) {
  const double eps = 0.3;
  Gains g = with_law(published_gains(), ControllerKind::kSmooth, {eps, eps, eps, eps});
  const Gains* each[1] = {&g};
  const SmoothLaw<double> law(each, {1, 1, 1, 1}, 1e-3);
  auto sigma = [&](double x) { return law.switching(0, x, 1.0); };
  auto slope = [&](double x) { return (sigma(x + 1e-7) - sigma(x - 1e-7)) / 2e-7; };
  double previous = -2.0;
  for (double x = -4.0; x <= 4.0; x += 1.0 / 64) {
    const double v = sigma(x);
    EXPECT_EQ(v, -sigma(-x)) << x;  // Odd.
    EXPECT_LE(std::abs(v), 1.0);
    EXPECT_GE(v, previous) << x;  // Increasing.
    previous = v;
    const double sat = std::clamp(x, -1.0, 1.0);
    // The seed's sat outside the arc, within eps / 4 of it on the arc (the gap at |x| = 1).
    if (std::abs(std::abs(x) - 1.0) >= eps) {
      EXPECT_EQ(v, sat) << x;
    }
    EXPECT_LE(std::abs(v - sat), eps / 4 + 1e-15) << x;
  }
  EXPECT_NEAR(std::abs(sigma(1.0) - 1.0), eps / 4, 1e-15);
  // The slope: 1 at 0 and up to the arc, continuous where the arc meets the line and the
  // ceiling (the seed's sat jumps from 1 to 0 at |x| = 1), 1/2 half-way along the arc.
  EXPECT_NEAR(slope(0.0), 1.0, 1e-9);
  for (const double x : {1.0 - eps, 1.0 + eps}) {
    EXPECT_NEAR(slope(x - 1e-5), slope(x + 1e-5), 1e-4) << x;
  }
  EXPECT_NEAR(slope(1.0), 0.5, 1e-6);
  EXPECT_NEAR(slope(-1.0), 0.5, 1e-6);
}

TEST(SigmoidLaw, WeightsATermBySg) {
  // S_g(a) = 1 + c (2 - |c|), c = clamp(a / 2, -1, 1); with t = 1, p = 0 and sat = -1 the
  // argument of a term T is a = T, so weighted(T) / T is S_g(T).
  Gains g = with_law(published_gains(), ControllerKind::kSigmoid,
                     default_extra_gains(ControllerKind::kSigmoid));
  for (double& x : g.extra) x = 0.0;
  g.extra[0] = 1.0;  // tl1.
  const Gains* each[1] = {&g};
  const SigmoidLaw<double> law(each, {1, 1, 1, 1}, 1e-3);
  auto sg = [&](double a) { return law.weighted(0, LawTerm::kSlope, a, -1.0) / a; };
  EXPECT_EQ(sg(1.0), 1.75);
  EXPECT_EQ(sg(-1.0), 0.25);
  EXPECT_EQ(sg(2.0), 2.0);
  EXPECT_EQ(sg(-3.0), 0.0);
  EXPECT_EQ(sg(5.0), 2.0);
  // Slope 1 at 0: the central difference over +-h is 1 - h / 4.
  EXPECT_NEAR((sg(1e-6) - sg(-1e-6)) / 2e-6, 1.0 - 0.25e-6, 1e-9);
  double previous = -1.0;
  for (double a = -3.0; a <= 3.0; a += 1.0 / 32) {
    if (a == 0.0) continue;
    EXPECT_GE(sg(a), previous) << a;
    EXPECT_EQ(sg(a) > 1.0, a > 0.0) << a;  // The sign of S_g - 1 is the sign of a.
    previous = sg(a);
  }
}

// The sliding condition of eq (9) on the design plant for every law, as in
// smc_controller_test.cc: at each control instant outside the boundary layer with no rotor
// clamped, s_dot from eqs (1)-(6) against what the law promises, less the known residual of the
// Omega feedback (the previous command's Omega), which the check allows.
//   seed, sigmoid (p = 0): s s_dot <= -k |s| (sigmoid: sum_n T_n (S_n - 1) sat(s) <= 0 on top);
//   smooth: s s_dot = -k |s| sigma_eps(|s| / b) < 0;
//   super-twisting: s (s_dot - v) <= -k |s| - alpha |s|^(3/2), v the integral term.
struct SlidingCount {
  int outside[4] = {0, 0, 0, 0};
  int violations = 0;
  std::string first_violation;
  double final_error_m = 0.0;

  void check(bool holds, int j, int k, double s, double reaching, double bound) {
    if (holds) return;
    if (violations++ == 0) {
      first_violation = fmt::format("surface {} at step {}: s = {}, s s_dot = {} against {}", j + 1,
                                    k, s, reaching, bound);
    }
  }
};

template <typename Law>
SlidingCount check_sliding(const Gains& gains, DesignPlant<double>::State x) {
  const VehicleParams model = crazyflie2();
  SmcController<double, Law> controller(model, gains, 1e-3);
  const DesignPlant<double> plant(model);
  const Mixer mixer(model);
  const ReferencePoint ref = {{0, 0, 1}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  const double scale[4] = {1.0, model.inertia_xx_kg_m2, model.inertia_yy_kg_m2,
                           model.inertia_zz_kg_m2};
  SlidingCount count;
  double omega_previous = 0.0;
  for (int k = 0; k < 8000; ++k) {
    double integral[4] = {0, 0, 0, 0};
    if constexpr (Law::kKind == ControllerKind::kSuperTwisting) {
      for (int j = 0; j < 4; ++j) integral[j] = controller.law().integral(j) / scale[j];
    }
    const ControlOutput<double> out = controller.update(DesignPlant<double>::measure(x), ref);
    const Eigen::Vector4d& w = out.rotor_speed_command;
    const double omega = differential_rotor_speed(w);
    const Eigen::Vector4d u = mixer.wrench(Eigen::Vector4d(w.cwiseAbs2()));
    const DesignPlant<double>::State dx = plant.derivative(x, u, omega);
    const double ip = model.rotor_inertia_kg_m2;
    const double residual[4] = {0.0,
                                -ip / model.inertia_xx_kg_m2 * (omega - omega_previous) * x[10],
                                ip / model.inertia_yy_kg_m2 * (omega - omega_previous) * x[9], 0.0};
    for (int j = 0; j < 4 && !out.saturated; ++j) {
      const double s = out.surface[j];
      if (std::abs(s) <= gains.b[j]) continue;
      ++count.outside[j];
      const double s_dot = dx[8 + j] + gains.lambda[j] * x[8 + j];
      const double slack = std::abs(s * residual[j]) + 1e-9 * gains.k[j] * std::abs(s);
      double bound = -gains.k[j] * std::abs(s);
      double reaching = s * s_dot;
      if constexpr (Law::kKind == ControllerKind::kSmooth) {
        bound = -gains.k[j] * std::abs(s) *
                controller.law().switching(j, std::abs(s), 1.0 / gains.b[j]);
        count.check(std::abs(reaching - bound) <= slack + 1e-9, j, k, s, reaching, bound);
      }
      if constexpr (Law::kKind == ControllerKind::kSuperTwisting) {
        reaching = s * (s_dot - integral[j]);
        bound -= gains.extra[j] * std::pow(std::abs(s), 1.5);
      }
      count.check(reaching <= bound + slack, j, k, s, reaching, bound);
    }
    omega_previous = omega;
    plant.step(x, w, 1e-3);
  }
  count.final_error_m = (x.head<3>() - ref.position_m).norm();
  return count;
}

// Thin layers and gentle attitude gains, so that every surface spends tens of periods outside
// its layer without clamping a rotor (smc_controller_test.cc has the reasoning).
Gains sliding_gains(ControllerKind kind, const std::array<double, kMaxExtraGains>& extra) {
  Gains g = published_gains();
  g.kd = 5.0;
  g.b = {0.2, 0.2, 0.2, 0.2};
  g.k = {15.0, 30.0, 30.0, 5.0};
  return with_law(g, kind, extra);
}

DesignPlant<double>::State perturbed_start() {
  DesignPlant<double>::State x = DesignPlant<double>::initial_state({0, 0, 0.6});
  x[8] = 2.0;  // 0.4 m low and climbing at 2 m/s: s1 < -b1.
  x.segment<3>(3) = Eigen::Vector3d(0.12, -0.1, 0.4);
  x.segment<3>(9) = Eigen::Vector3d(-0.3, 0.5, 0.2);
  return x;
}

template <typename Law>
void expect_sliding(const Gains& gains) {
  const SlidingCount c = check_sliding<Law>(gains, perturbed_start());
  for (int j = 0; j < 4; ++j) EXPECT_GT(c.outside[j], 3) << "surface " << j + 1;
  EXPECT_EQ(c.violations, 0) << c.first_violation;
  EXPECT_LT(c.final_error_m, 1e-3);
}

TEST(SlidingCondition, Seed) {
  expect_sliding<SeedLaw<double>>(sliding_gains(ControllerKind::kSeed, {}));
}

TEST(SlidingCondition, SigmoidWithoutOffsets) {
  // p = 0 and t = 0.02 on the attitude terms (a term of 50 rad/s^2 moves its sigmoid by 0.7),
  // t = 0.003 on z's: z's terms raise the thrust below the layer (S_g > 1 on +g, < 1 on
  // -lambda e_dot), and more would clamp the rotors, where nothing is checked.
  std::array<double, kMaxExtraGains> extra{};
  for (int i = 0; i < 18; i += 2) extra[i] = i < 6 ? 0.003 : 0.02;
  expect_sliding<SigmoidLaw<double>>(sliding_gains(ControllerKind::kSigmoid, extra));
}

TEST(SlidingCondition, SuperTwisting) {
  expect_sliding<SuperTwistingLaw<double>>(
      sliding_gains(ControllerKind::kSuperTwisting, {1, 3, 3, 1, 1, 10, 10, 1}));
}

TEST(SlidingCondition, Smooth) {
  expect_sliding<SmoothLaw<double>>(sliding_gains(ControllerKind::kSmooth, {0.3, 0.3, 0.3, 0.3}));
}

// A sigmoid with offsets (p != 0) gives no such guarantee; the check can tell: with a large
// offset the weighted terms overshoot and the condition fails somewhere.
TEST(SlidingCondition, TheCheckFailsForSigmoidOffsets) {
  std::array<double, kMaxExtraGains> extra{};
  for (int i = 0; i < 18; i += 2) extra[i + 1] = 1.0;  // p = 1, t = 0: S_g = 1 -+ 0.7.
  const Gains g = sliding_gains(ControllerKind::kSigmoid, extra);
  EXPECT_GT(check_sliding<SigmoidLaw<double>>(g, perturbed_start()).violations, 0);
}

// Super-twisting on a perturbed double integrator, x_dd = u + d(t), s = x_dot + lambda x,
// u = -lambda x_dot + r with r the law's term (k = 0): s_dot = r + d. With z1 = s and
// z2 = v + d, z1_dot = -alpha |z1|^(1/2) sign(z1) + z2, z2_dot = -beta sign(z1) + d_dot, and
// |d_dot| <= L. Moreno and Osorio's quadratic form (IEEE TAC 57(4), 2012) in
// zeta = (|z1|^(1/2) sign(z1), z2): zeta_dot = (A zeta + B |z1|^(1/2) d_dot) / |z1|^(1/2),
// A = [-alpha/2, 1/2; -beta, 0], B = (0, 1). If P > 0 and eps > 0 make
//   M = [A'P + PA + eps P + L^2 C'C, PB; B'P, -1] <= 0  (C = (1, 0); the S-procedure for
// |z1|^(1/2) |d_dot| <= L |zeta1|), V = zeta' P zeta obeys V_dot <= -eps V / |zeta1|
// <= -eps lambda_min(P)^(1/2) V^(1/2), so zeta reaches 0 by T = 2 V(0)^(1/2) / (eps
// lambda_min(P)^(1/2)). P and eps below were found by a grid search for alpha = 3, beta = 2,
// L = 1 (the test checks M); from s = 1, v + d = 0 the bound is 8.22 s.
struct TwistingRun {
  double reach_time_s = -1.0;  // First time |s| <= tol after which it stays there.
  double max_after_bound = 0.0;
};

TwistingRun run_twisting(double alpha, double beta, double horizon_s, double bound_s) {
  Gains g = published_gains();
  g.controller = ControllerKind::kSuperTwisting;
  g.extra = {alpha, 0, 0, 0, beta, 0, 0, 0};
  const Gains* each[1] = {&g};
  constexpr double kDt = 1e-4, kTolerance = 1e-3;
  SuperTwistingLaw<double> law(each, {1, 1, 1, 1}, kDt);
  double s = 1.0;
  TwistingRun run;
  double last_outside = 0.0;
  for (long k = 0; k * kDt < horizon_s; ++k) {
    const double t = k * kDt;
    const double d = std::sin(t);  // |d_dot| <= 1 = L.
    const double r = law.added(0, s);
    s += kDt * (r + d);
    if (std::abs(s) > kTolerance) last_outside = t + kDt;
    if (t > bound_s) run.max_after_bound = std::max(run.max_after_bound, std::abs(s));
  }
  run.reach_time_s = last_outside;
  return run;
}

TEST(SuperTwisting, ConvergesInFiniteTimeWithinTheLyapunovBound) {
  const double alpha = 3.0, beta = 2.0, L = 1.0;
  Eigen::Matrix2d p;
  p << 0.8524704073667096, -0.25, -0.25, 0.2919709587213614;
  const double eps = 0.5065387033533725;
  Eigen::Matrix2d a;
  a << -alpha / 2, 0.5, -beta, 0.0;
  const Eigen::Vector2d b(0.0, 1.0);
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  m.topLeftCorner<2, 2>() = a.transpose() * p + p * a + eps * p;
  m(0, 0) += L * L;
  m.topRightCorner<2, 1>() = p * b;
  m.bottomLeftCorner<1, 2>() = (p * b).transpose();
  m(2, 2) = -1.0;
  ASSERT_LE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues().maxCoeff(), 0.0);
  const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(p).eigenvalues()[0];
  ASSERT_GT(lambda_min, 0.0);
  const double v0 = p(0, 0);  // zeta(0) = (1, 0).
  const double bound_s = 2.0 * std::sqrt(v0) / (eps * std::sqrt(lambda_min));
  EXPECT_NEAR(bound_s, 8.22, 0.01);

  const TwistingRun run = run_twisting(alpha, beta, 3 * bound_s, bound_s);
  EXPECT_GT(run.reach_time_s, 0.1);  // It takes time: s starts at 1.
  EXPECT_LE(run.reach_time_s, bound_s);
  EXPECT_LE(run.max_after_bound, 1e-3);
}

TEST(SuperTwisting, AnIntegralGainBelowTheDisturbanceRateDoesNotConverge) {
  // beta < L: the integral term cannot follow d, and s keeps leaving the tolerance.
  const TwistingRun run = run_twisting(3.0, 0.5, 30.0, 8.22);
  EXPECT_GT(run.max_after_bound, 1e-2);
}

// Pinned flights of every law with its default extra gains (controller_kind.cc) and the
// published set (kd = 5 on the design plant). Like rollout_test's golden values, the tolerance
// (1e-6 relative) admits last-bit changes of arithmetic order, not a change of law. (The
// sigmoid's default t = 0.01 keeps its arguments small, so its pin checks the law's plumbing
// more than the shape of S_g: a change of S_g moved it by 1.3e-7. SigmoidLaw.WeightsATermBySg
// checks the shape.)
struct Golden {
  ControllerKind kind;
  PlantKind plant;
  double rms_position_error_m;
  double saturation_fraction;
  double chattering_rad_s2;
};

class Regression : public ::testing::TestWithParam<Golden> {};

TEST_P(Regression, DefaultExtraGainsFlyThePinnedFlight) {
  const Golden& want = GetParam();
  const RolloutResult r = fly_on(
      want.plant, with_law(base_gains(want.plant), want.kind, default_extra_gains(want.kind)));
  ASSERT_EQ(r.status, RolloutStatus::kOk);
  const Metrics& m = r.metrics;
  EXPECT_NEAR(m.rms_position_error_m, want.rms_position_error_m, 1e-6 * want.rms_position_error_m);
  EXPECT_NEAR(m.saturation_fraction, want.saturation_fraction, 1e-6);
  EXPECT_NEAR(m.chattering_rad_s2, want.chattering_rad_s2, 1e-6 * want.chattering_rad_s2);
}

INSTANTIATE_TEST_SUITE_P(
    EveryLaw, Regression,
    ::testing::Values(Golden{ControllerKind::kSeed, PlantKind::kCrazyS, 0.07847500363430608,
                             0.16988571428571428, 31.379875079335832},
                      Golden{ControllerKind::kSeed, PlantKind::kDesign, 1.5062229015225326e-05, 0,
                             1.5415194159329497},
                      Golden{ControllerKind::kSigmoid, PlantKind::kCrazyS, 0.07847632724155594,
                             0.1699, 31.383901659629302},
                      Golden{ControllerKind::kSigmoid, PlantKind::kDesign, 1.5061991749673469e-05,
                             0, 1.5415213253919693},
                      Golden{ControllerKind::kSuperTwisting, PlantKind::kCrazyS,
                             0.09830296993890107, 0.21484285714285714, 167.4640517696621},
                      Golden{ControllerKind::kSuperTwisting, PlantKind::kDesign,
                             1.286593903872507e-05, 0, 106.28065043829035},
                      Golden{ControllerKind::kSmooth, PlantKind::kCrazyS, 0.07926104538011658,
                             0.16885714285714284, 30.79153227180991},
                      // On the design plant no |s / b| comes within eps of 1, where the arc is:
                      // the seed's flight, bit for bit.
                      Golden{ControllerKind::kSmooth, PlantKind::kDesign, 1.5062229015225326e-05, 0,
                             1.5415194159329497}));

}  // namespace
}  // namespace quadtune
