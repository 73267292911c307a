#include "core/desaturation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/lanes.h"

namespace quadtune {
namespace {

// The wrench a set of rotor w^2 gives, through the mixer (the allocation's exact inverse).
Eigen::Vector4d wrench_of(const VehicleParams& p, const Eigen::Vector4d& q) {
  return Mixer(p).wrench(q);
}

struct Fixture {
  VehicleParams p = crazyflie2();
  Allocation allocation{p};
  double top = p.max_rotor_speed_rad_s * p.max_rotor_speed_rad_s;
  double hover_thrust = p.mass_kg * p.gravity_m_s2;
  Desaturation desaturation{allocation, 0.0, top, 0.0};
  bool within(const Eigen::Vector4d& q) const {
    return q.minCoeff() >= -1e-6 * top && q.maxCoeff() <= top * (1.0 + 1e-12);
  }
};

TEST(Desaturation, AWrenchWithinReachIsAllocatedExactly) {
  const Fixture f;
  const Eigen::Vector4d u(f.hover_thrust, 2e-4, -3e-4, 5e-5);
  const Eigen::Vector4d q = f.allocation.squared_speeds(u);
  ASSERT_TRUE(f.within(q));
  EXPECT_EQ(f.desaturation.squared_speeds(u), q);  // The same bits: every pass moves by 0.
}

// PX4's gain: the least step (or 0) plus the largest (or 0) over the rotors outside the limits.
TEST(Desaturation, TheGainIsTheLeastPlusTheLargestStepBack) {
  const Fixture f;
  const double c = f.allocation.magnitude(0);  // Thrust column: +c on every rotor.
  // One rotor 0.2 top above the top, another 0.1 top below zero: steps -0.2 top / c and
  // +0.1 top / c; their sum is the compromise.
  const Eigen::Vector4d q(1.2 * f.top, 0.5 * f.top, -0.1 * f.top, 0.5 * f.top);
  EXPECT_NEAR(f.desaturation.gain(q, 0, f.top), (-0.2 + 0.1) * f.top / c, 1e-9 * f.top / c);
  // Only above: the step that brings the highest back.
  const Eigen::Vector4d above(1.1 * f.top, 1.3 * f.top, 0.9 * f.top, 0.5 * f.top);
  EXPECT_NEAR(f.desaturation.gain(above, 0, f.top), -0.3 * f.top / c, 1e-9 * f.top / c);
  const Eigen::Vector4d inside = Eigen::Vector4d::Constant(0.5 * f.top);
  EXPECT_EQ(f.desaturation.gain(inside, 0, f.top), 0.0);
}

// Thrust, roll and pitch fit, the yaw torque does not: the thrust, roll and pitch are delivered
// exactly and the yaw is cut back to what the rotors have left (a rotor at its limit).
TEST(Desaturation, YawIsGivenUpFirst) {
  const Fixture f;
  const double yaw = -5e-3;  // About ten times what the rotors can give at hover.
  const Eigen::Vector4d u(f.hover_thrust, 1e-4, 2e-4, yaw);
  ASSERT_FALSE(f.within(f.allocation.squared_speeds(u)));
  const Eigen::Vector4d q = f.desaturation.squared_speeds(u);
  EXPECT_TRUE(f.within(q)) << q.transpose();
  const Eigen::Vector4d achieved = wrench_of(f.p, q);
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(achieved[axis], u[axis], 1e-9 * std::abs(u[axis])) << "axis " << axis;
  }
  EXPECT_LT(achieved[3], 0.0);  // Yaw the way asked, less of it.
  EXPECT_GT(achieved[3], yaw);
  // Cut back exactly to a limit: some rotor at the top or at zero.
  const double slack = std::min(q.minCoeff(), f.top - q.maxCoeff());
  EXPECT_NEAR(slack, 0.0, 1e-6 * f.top);
}

// Above the top with roll and pitch within reach of the rotors' range: the thrust is lowered,
// never raised, and roll and pitch are kept.
TEST(Desaturation, ThrustIsLoweredToKeepRollAndPitch) {
  const Fixture f;
  const Eigen::Vector4d u(1.2 * f.hover_thrust, 1.5e-3, 1.0e-3, 0.0);
  const Eigen::Vector4d raw = f.allocation.squared_speeds(u);
  ASSERT_GT(raw.maxCoeff(), f.top);
  ASSERT_GT(raw.minCoeff(), 0.0);
  const Eigen::Vector4d q = f.desaturation.squared_speeds(u);
  EXPECT_TRUE(f.within(q)) << q.transpose();
  const Eigen::Vector4d achieved = wrench_of(f.p, q);
  EXPECT_LT(achieved[0], u[0]);
  EXPECT_NEAR(achieved[1], u[1], 1e-9 * u[1]);
  EXPECT_NEAR(achieved[2], u[2], 1e-9 * u[2]);
}

// Below zero (a roll torque larger than the hover thrust can pivot on): the thrust is not
// raised (airmode off), so roll gives way, thrust kept.
TEST(Desaturation, ThrustIsNeverRaisedSoRollGivesWay) {
  const Fixture f;
  const Eigen::Vector4d u(0.3 * f.hover_thrust, 4e-3, 0.0, 0.0);
  ASSERT_LT(f.allocation.squared_speeds(u).minCoeff(), 0.0);
  const Eigen::Vector4d q = f.desaturation.squared_speeds(u);
  EXPECT_TRUE(f.within(q)) << q.transpose();
  const Eigen::Vector4d achieved = wrench_of(f.p, q);
  EXPECT_NEAR(achieved[0], u[0], 1e-9 * u[0]);
  EXPECT_GT(achieved[1], 0.0);
  EXPECT_LT(achieved[1], u[1]);
}

// The yaw margin lets yaw push the top up by a share of the range and pays for it in thrust.
TEST(Desaturation, AYawMarginIsPaidForInThrust) {
  const Fixture f;
  const Desaturation margin(f.allocation, 0.0, f.top, 0.15);
  const Eigen::Vector4d u(f.hover_thrust, 1e-4, 2e-4, -5e-3);
  const Eigen::Vector4d none = wrench_of(f.p, f.desaturation.squared_speeds(u));
  const Eigen::Vector4d some = wrench_of(f.p, margin.squared_speeds(u));
  EXPECT_LT(some[3], none[3]);  // More yaw torque (both negative) ...
  EXPECT_LT(some[0], none[0]);  // ... for less thrust.
}

// Lanes are desaturated one by one: each lane of a batch gets what it gets alone.
TEST(Desaturation, LanesMatchLoneWrenches) {
  const Fixture f;
  using L = Lanes<4>;
  const Eigen::Vector4d wrenches[4] = {{f.hover_thrust, 1e-4, 2e-4, -5e-3},
                                       {1.2 * f.hover_thrust, 1.5e-3, 1e-3, 0.0},
                                       {0.3 * f.hover_thrust, 4e-3, 0.0, 0.0},
                                       {f.hover_thrust, 0.0, 0.0, 0.0}};
  Vec4<L> u;
  for (int l = 0; l < 4; ++l) {
    for (int i = 0; i < 4; ++i) lane(u[i], l) = wrenches[l][i];
  }
  const Vec4<L> q = f.desaturation.squared_speeds(u);
  for (int l = 0; l < 4; ++l) {
    const Eigen::Vector4d alone = f.desaturation.squared_speeds(wrenches[l]);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(lane(q[i], l), alone[i]) << "lane " << l;
  }
}

}  // namespace
}  // namespace quadtune
