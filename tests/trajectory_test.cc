#include "core/trajectory.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace quadtune {
namespace {

// The seed's construction (IV.A): solve [A(t_a); A(t_b)] c = [n_a, 0, 0, n_b, 0, 0] for the six
// coefficients of (t - t_a)^5 ... 1 and evaluate. An independent check of the closed form.
Eigen::Vector3d seed_quintic(double ta, double tb, double na, double nb, double t) {
  auto rows = [](double tau) {
    Eigen::Matrix<double, 3, 6> a;
    a << std::pow(tau, 5), std::pow(tau, 4), std::pow(tau, 3), tau * tau, tau, 1,
        5 * std::pow(tau, 4), 4 * std::pow(tau, 3), 3 * tau * tau, 2 * tau, 1, 0,
        20 * std::pow(tau, 3), 12 * tau * tau, 6 * tau, 2, 0, 0;
    return a;
  };
  Eigen::Matrix<double, 6, 6> m;
  m << rows(0.0), rows(tb - ta);
  Eigen::Matrix<double, 6, 1> rhs;
  rhs << na, 0, 0, nb, 0, 0;
  const Eigen::Matrix<double, 6, 1> c = m.fullPivLu().solve(rhs);
  return rows(t - ta) * c;
}

TEST(Trajectory, DefaultFlightHasTheHandoutsWaypoints) {
  const QuinticTrajectory traj = default_trajectory();
  ASSERT_EQ(traj.waypoints().size(), 6u);
  EXPECT_EQ(traj.start_time(), 0.0);
  EXPECT_EQ(traj.end_time(), 65.0);
  EXPECT_EQ(traj.waypoints()[3].position_m, Eigen::Vector3d(1, 1, 1));
}

TEST(Trajectory, BoundaryValuesAtEveryWaypoint) {
  const QuinticTrajectory traj = default_trajectory();
  for (const Waypoint& w : traj.waypoints()) {
    const ReferencePoint r = traj.sample(w.time_s);
    EXPECT_LT((r.position_m - w.position_m).norm(), 1e-15) << "t = " << w.time_s;
    EXPECT_LT(r.velocity_m_s.norm(), 1e-15) << "t = " << w.time_s;
    EXPECT_LT(r.acceleration_m_s2.norm(), 1e-15) << "t = " << w.time_s;
  }
}

TEST(Trajectory, ContinuousAcrossWaypoints) {
  const QuinticTrajectory traj = default_trajectory();
  constexpr double kEps = 1e-7;
  for (std::size_t i = 1; i + 1 < traj.waypoints().size(); ++i) {
    const double t = traj.waypoints()[i].time_s;
    const ReferencePoint before = traj.sample(t - kEps), after = traj.sample(t + kEps);
    EXPECT_LT((before.position_m - after.position_m).norm(), 1e-12);
    EXPECT_LT((before.velocity_m_s - after.velocity_m_s).norm(), 1e-9);
    EXPECT_LT((before.acceleration_m_s2 - after.acceleration_m_s2).norm(), 1e-5);
  }
}

TEST(Trajectory, MatchesTheSeedsLinearSystem) {
  const QuinticTrajectory traj({{2.0, {0.5, -1.0, 0.0}}, {9.0, {2.0, 3.0, 1.5}}});
  for (double t = 2.0; t <= 9.0; t += 0.37) {
    const ReferencePoint r = traj.sample(t);
    for (int axis = 0; axis < 3; ++axis) {
      const Eigen::Vector3d expect = seed_quintic(2.0, 9.0, traj.waypoints()[0].position_m[axis],
                                                  traj.waypoints()[1].position_m[axis], t);
      EXPECT_NEAR(r.position_m[axis], expect[0], 1e-12) << "t " << t << " axis " << axis;
      EXPECT_NEAR(r.velocity_m_s[axis], expect[1], 1e-12) << "t " << t << " axis " << axis;
      EXPECT_NEAR(r.acceleration_m_s2[axis], expect[2], 1e-11) << "t " << t << " axis " << axis;
    }
  }
}

TEST(Trajectory, DerivativesAreConsistent) {
  const QuinticTrajectory traj = default_trajectory();
  constexpr double kH = 1e-5;
  for (double t = 0.3; t < 65.0; t += 1.7) {
    const ReferencePoint lo = traj.sample(t - kH), hi = traj.sample(t + kH), mid = traj.sample(t);
    EXPECT_LT(((hi.position_m - lo.position_m) / (2 * kH) - mid.velocity_m_s).norm(), 1e-8);
    EXPECT_LT(((hi.velocity_m_s - lo.velocity_m_s) / (2 * kH) - mid.acceleration_m_s2).norm(),
              1e-7);
  }
}

TEST(Trajectory, HoldsBeforeStartAndAfterEnd) {
  const QuinticTrajectory traj = default_trajectory();
  const ReferencePoint after = traj.sample(70.0);
  EXPECT_EQ(after.position_m, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(after.velocity_m_s, Eigen::Vector3d::Zero());
  EXPECT_EQ(traj.sample(-1.0).position_m, Eigen::Vector3d::Zero());
}

// The cursor carries its segment; it must give sample()'s bits at rising times (across every
// waypoint, as a rollout samples), at a time earlier than the last, and outside the waypoints.
TEST(Trajectory, CursorGivesSamplesBits) {
  const QuinticTrajectory traj = default_trajectory();
  QuinticTrajectory::Cursor cursor(traj);
  auto same = [&](double t) {
    const ReferencePoint a = cursor.sample(t), b = traj.sample(t);
    EXPECT_EQ(a.position_m, b.position_m) << "t = " << t;
    EXPECT_EQ(a.velocity_m_s, b.velocity_m_s) << "t = " << t;
    EXPECT_EQ(a.acceleration_m_s2, b.acceleration_m_s2) << "t = " << t;
  };
  for (long k = 0; k <= 70000; ++k) same(k * 1e-3);
  for (const double t : {64.999, 20.0, 19.999, 5.0, 4.0, -1.0, 35.5, 35.0, 50.0, 49.0, 70.0, 0.5})
    same(t);
  for (const Waypoint& w : traj.waypoints()) same(std::nextafter(w.time_s, -1.0));
}

// A turn and a turn back; the second waypoint's yaw is a full turn, taken as written.
QuinticTrajectory turning() {
  return QuinticTrajectory(
      {{0.0, {0, 0, 0}, 0.0}, {4.0, {0, 0, 1}, 6.2832}, {7.0, {1, 0, 1}, -0.5}});
}

TEST(Trajectory, YawFollowsTheQuinticBetweenWaypointYaws) {
  const QuinticTrajectory traj = turning();
  EXPECT_TRUE(traj.has_yaw());
  EXPECT_FALSE(default_trajectory().has_yaw());
  for (const Waypoint& w : traj.waypoints()) {
    const ReferencePoint r = traj.sample(w.time_s);
    EXPECT_NEAR(r.yaw_rad, w.yaw_rad, 1e-15) << "t = " << w.time_s;
    EXPECT_NEAR(r.yaw_rate_rad_s, 0.0, 1e-15) << "t = " << w.time_s;
    EXPECT_NEAR(r.yaw_acceleration_rad_s2, 0.0, 1e-14) << "t = " << w.time_s;
  }
  // Not wrapped: half-way through the first segment the reference has turned half of 6.2832.
  EXPECT_NEAR(traj.sample(2.0).yaw_rad, 3.1416, 1e-12);
  for (double t = 0.0; t <= 7.0; t += 0.23) {
    const bool first = t < 4.0;
    const Eigen::Vector3d expect =
        first ? seed_quintic(0.0, 4.0, 0.0, 6.2832, t) : seed_quintic(4.0, 7.0, 6.2832, -0.5, t);
    const ReferencePoint r = traj.sample(t);
    EXPECT_NEAR(r.yaw_rad, expect[0], 1e-12) << "t " << t;
    EXPECT_NEAR(r.yaw_rate_rad_s, expect[1], 1e-12) << "t " << t;
    EXPECT_NEAR(r.yaw_acceleration_rad_s2, expect[2], 1e-11) << "t " << t;
  }
  EXPECT_EQ(traj.sample(-1.0).yaw_rad, 0.0);
  EXPECT_EQ(traj.sample(9.0).yaw_rad, -0.5);
  EXPECT_EQ(traj.sample(9.0).yaw_rate_rad_s, 0.0);
}

// Every trajectory without yaws (all of them before yaw existed) gives +0 for the yaw reference
// at every time, so the controller's branch on it flies the seed's law.
TEST(Trajectory, WithoutYawsTheYawReferenceIsPositiveZero) {
  const QuinticTrajectory traj = default_trajectory();
  QuinticTrajectory::Cursor cursor(traj);
  for (long k = 0; k <= 70000; k += 7) {
    const ReferencePoint r = cursor.sample(k * 1e-3);
    ASSERT_EQ(r.yaw_rad, 0.0);
    ASSERT_FALSE(std::signbit(r.yaw_rad)) << k;
    ASSERT_EQ(r.yaw_rate_rad_s, 0.0);
    ASSERT_EQ(r.yaw_acceleration_rad_s2, 0.0);
  }
}

TEST(Trajectory, CursorGivesSamplesYawBits) {
  const QuinticTrajectory traj = turning();
  QuinticTrajectory::Cursor cursor(traj);
  for (const double t : {0.0, 0.5, 3.999, 4.0, 6.1, 2.0, 7.0, 8.0}) {
    const ReferencePoint a = cursor.sample(t), b = traj.sample(t);
    EXPECT_EQ(a.yaw_rad, b.yaw_rad) << "t = " << t;
    EXPECT_EQ(a.yaw_rate_rad_s, b.yaw_rate_rad_s) << "t = " << t;
    EXPECT_EQ(a.yaw_acceleration_rad_s2, b.yaw_acceleration_rad_s2) << "t = " << t;
  }
}

TEST(Trajectory, TimeScaleMultipliesTheTimesAlone) {
  const QuinticTrajectory traj = turning();
  const QuinticTrajectory fast = time_scaled(traj, 0.5);
  ASSERT_EQ(fast.waypoints().size(), traj.waypoints().size());
  for (std::size_t i = 0; i < traj.waypoints().size(); ++i) {
    EXPECT_EQ(fast.waypoints()[i].time_s, 0.5 * traj.waypoints()[i].time_s);
    EXPECT_EQ(fast.waypoints()[i].position_m, traj.waypoints()[i].position_m);
    EXPECT_EQ(fast.waypoints()[i].yaw_rad, traj.waypoints()[i].yaw_rad);
  }
  // Twice as fast: the same place at half the time, twice the speed, four times the acceleration.
  const ReferencePoint slow = traj.sample(5.0), quick = fast.sample(2.5);
  EXPECT_LT((quick.position_m - slow.position_m).norm(), 1e-15);
  EXPECT_LT((quick.velocity_m_s - 2.0 * slow.velocity_m_s).norm(), 1e-14);
  EXPECT_LT((quick.acceleration_m_s2 - 4.0 * slow.acceleration_m_s2).norm(), 1e-13);
  EXPECT_NEAR(quick.yaw_rate_rad_s, 2.0 * slow.yaw_rate_rad_s, 1e-13);
  EXPECT_TRUE(same_waypoints(time_scaled(traj, 1.0), traj));
  EXPECT_FALSE(same_waypoints(fast, traj));
  for (const double bad : {0.0, -1.0, double(NAN), double(INFINITY)}) {
    EXPECT_THROW(time_scaled(traj, bad), std::invalid_argument) << bad;
  }
}

TEST(Trajectory, SameWaypointsComparesYawsToo) {
  const QuinticTrajectory a({{0.0, {0, 0, 0}}, {1.0, {0, 0, 1}}});
  const QuinticTrajectory b({{0.0, {0, 0, 0}}, {1.0, {0, 0, 1}, 0.1}});
  EXPECT_TRUE(same_waypoints(a, QuinticTrajectory(a.waypoints())));
  EXPECT_FALSE(same_waypoints(a, b));
}

TEST(Trajectory, RejectsBadWaypoints) {
  EXPECT_THROW(QuinticTrajectory({{0.0, {0, 0, 0}}, {5.0, {0, 0, 1}, NAN}}), std::invalid_argument);
  EXPECT_THROW(QuinticTrajectory({{0.0, {0, 0, 0}}}), std::invalid_argument);
  EXPECT_THROW(QuinticTrajectory({{0.0, {0, 0, 0}}, {0.0, {1, 0, 0}}}), std::invalid_argument);
  EXPECT_THROW(QuinticTrajectory({{0.0, {0, 0, 0}}, {5.0, {1, 0, 0}}, {4.0, {1, 1, 0}}}),
               std::invalid_argument);
  EXPECT_THROW(QuinticTrajectory({{0.0, {0, 0, 0}}, {5.0, {NAN, 0, 0}}}), std::invalid_argument);
  // A segment so short (a subnormal duration) that 1 / duration overflows.
  EXPECT_THROW(QuinticTrajectory({{0.0, {0, 0, 0}}, {1e-310, {1, 0, 0}}}), std::invalid_argument);
  try {
    QuinticTrajectory({{0.0, {0, 0, 0}}, {5.0, {1, 0, 0}}, {4.0, {1, 1, 0}}});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("waypoint 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace quadtune
