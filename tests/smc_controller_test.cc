#include "core/smc_controller.h"

#include <cmath>

#include <gtest/gtest.h>

#include "sim/design_plant.h"

namespace quadtune {
namespace {

ReferencePoint hover_at(const Eigen::Vector3d& p) {
  return {p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

Measurement<double> at_rest(const Eigen::Vector3d& p) {
  return {p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
}

TEST(SmcController, HoverOnTargetCommandsHoverSpeed) {
  const VehicleParams model = crazyflie2();
  SmcController<double> controller(model, published_gains());
  const ControlOutput<double> out = controller.update(at_rest({0, 0, 1}), hover_at({0, 0, 1}));
  EXPECT_NEAR(out.wrench[0], model.mass_kg * model.gravity_m_s2, 1e-15);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(out.rotor_speed_command[i], hover_rotor_speed(model), 1e-9);
  }
  EXPECT_FALSE(out.saturated);
  EXPECT_EQ(out.surface, Eigen::Vector4d::Zero());
}

TEST(SmcController, OuterLoopTiltsTowardTheReference) {
  // Behind the reference in x: pitch forward (theta_d > 0 accelerates +x by eq (1)).
  // Behind in y: roll negative (phi_d < 0 accelerates +y by eq (2) at psi = 0).
  const VehicleParams model = crazyflie2();
  SmcController<double> controller(model, published_gains());
  const ControlOutput<double> out =
      controller.update(at_rest({-0.01, -0.01, 1}), hover_at({0, 0, 1}));
  EXPECT_GT(out.pitch_desired_rad, 0.0);
  EXPECT_LT(out.roll_desired_rad, 0.0);
  // theta_d = asin(m kp e / u1) with u1 = m g here.
  EXPECT_NEAR(out.pitch_desired_rad, std::asin(40.0 * 0.01 / model.gravity_m_s2), 1e-12);
}

TEST(SmcController, RotorCommandsAreClamped) {
  const VehicleParams model = crazyflie2();
  SmcController<double> controller(model, published_gains());
  // Far below the reference and falling: u1 asks for more than the rotors can give.
  Measurement<double> y = at_rest({0, 0, -5});
  y.velocity_m_s.z() = -5;
  const ControlOutput<double> out = controller.update(y, hover_at({0, 0, 1}));
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.rotor_speed_command.maxCoeff(), model.max_rotor_speed_rad_s);
  // Far above: negative w^2 is clamped to zero.
  y = at_rest({0, 0, 5});
  y.velocity_m_s.z() = 5;
  const ControlOutput<double> low = controller.update(y, hover_at({0, 0, 1}));
  EXPECT_TRUE(low.saturated);
  EXPECT_EQ(low.rotor_speed_command.minCoeff(), 0.0);
}

// Where the z law asks for no thrust (u1 <= 0) the seed's asin(F / u1) has no answer, and near
// it a micrometre of x/y error saturates asin at 90 deg. Below half the weight in thrust the
// outer loop divides by half the weight: continuous in u1, small for small errors, and the
// seed's formula above.
TEST(SmcController, LowThrustKeepsTheTiltCommandBounded) {
  const VehicleParams model = crazyflie2();
  const double half_weight = 0.5 * model.mass_kg * model.gravity_m_s2;
  const double kp = published_gains().kp;
  // Far above the reference and climbing: u1 < 0; a micrometre behind it in x.
  Measurement<double> y = at_rest({-1e-6, 0, 5});
  y.velocity_m_s.z() = 5;
  SmcController<double> falling(model, published_gains());
  const ControlOutput<double> out = falling.update(y, hover_at({0, 0, 1}));
  ASSERT_LT(out.wrench[0], 0.0);
  EXPECT_NEAR(out.pitch_desired_rad, std::asin(model.mass_kg * kp * 1e-6 / half_weight), 1e-15);
  EXPECT_LT(out.pitch_desired_rad, 1e-4);
  // Continuous through zero thrust: just above and just below u1 = 0 command the same tilt.
  auto pitch_at_height = [&](double z) {
    SmcController<double> c(model, published_gains());
    Measurement<double> m = at_rest({-0.01, 0, z});
    return c.update(m, hover_at({0, 0, 1})).pitch_desired_rad;
  };
  // u1 = m (g - k1 sat(s1 / b1)) with s1 = lambda1 e_z crosses 0 where k1 sat = g: the published
  // k1 = 15 saturates for e_z above b1 / lambda1, so scan the heights around the crossing.
  double previous = pitch_at_height(1.0);
  for (double z = 1.0; z < 1.2; z += 0.001) {
    const double p = pitch_at_height(z);
    EXPECT_LT(std::abs(p - previous), 0.01) << "z " << z;
    previous = p;
  }
  // Where thrust is above half the weight the law is the seed's asin(F / u1).
  SmcController<double> flying(model, published_gains());
  const ControlOutput<double> normal = flying.update(at_rest({-0.01, 0, 1}), hover_at({0, 0, 1}));
  EXPECT_NEAR(normal.pitch_desired_rad,
              std::asin(model.mass_kg * kp * 0.01 / normal.wrench[0]), 1e-15);
}

// sin^2 of the commanded tilt is 1 - cos^2(phi_d) cos^2(theta_d).
TEST(SmcController, ReportsTheCommandedTilt) {
  const VehicleParams model = crazyflie2();
  SmcController<double> controller(model, published_gains());
  const ControlOutput<double> out =
      controller.update(at_rest({-0.03, 0.02, 1}), hover_at({0, 0, 1}));
  const double c = std::cos(out.roll_desired_rad) * std::cos(out.pitch_desired_rad);
  EXPECT_NEAR(out.commanded_tilt_sin2, 1.0 - c * c, 1e-15);
  EXPECT_GT(out.commanded_tilt_sin2, 0.0);
  // Pinned at the clamp: a huge kp commands 90 deg (sin^2 = 1).
  Gains g = published_gains();
  g.kp = 1e6;
  SmcController<double> pinned(model, g);
  EXPECT_EQ(pinned.update(at_rest({-0.03, 0, 1}), hover_at({0, 0, 1})).commanded_tilt_sin2, 1.0);
}

// The clamps an optimiser could pin, and why each is or is not a loophole (docs/tune.md,
// "Constraints and loopholes"). The asin clamp is closed by the commanded-tilt constraint
// (tests/tune_test.cc) and the u1 guard by the half-weight floor (above). The tilt-cosine guard
// of the z law cannot bind in a flight that is still flying: it acts beyond 89.9999 deg of tilt,
// and the rollout has failed at --max-tilt (80 deg by default, at most 90) long before.
TEST(SmcController, TheTiltCosineGuardBindsOnlyOnItsSide) {
  const VehicleParams model = crazyflie2();
  SmcController<double> controller(model, published_gains());
  Measurement<double> y = at_rest({0, 0, 1});
  y.euler_rad = {1.3962634015954636, 0, 0};  // 80 deg of roll: the default failure limit.
  const ControlOutput<double> tilted = controller.update(y, hover_at({0, 0, 1}));
  // u1 = m g / cos(80 deg): the guard is far away and the law is the seed's.
  EXPECT_NEAR(tilted.wrench[0], model.mass_kg * model.gravity_m_s2 / std::cos(1.3962634015954636),
              1e-12);
  EXPECT_GT(std::cos(89.999 * M_PI / 180), 1e-6);
}

// The rotor clamp at zero is no loophole: a command clamped at 0 rad/s is saturation, which the
// cost prices (and --max-saturation-fraction can forbid), exactly as one at the top.
TEST(SmcController, ARotorClampedAtZeroCountsAsSaturated) {
  const VehicleParams model = crazyflie2();
  SmcController<double> controller(model, published_gains());
  // 5 cm above the reference (the z law asks for half the weight) and rolling at 12 rad/s: the
  // roll law's torque needs w^2 < 0 on one side.
  Measurement<double> y = at_rest({0, 0, 1.05});
  y.euler_rate_rad_s = {12, 0, 0};
  const ControlOutput<double> out = controller.update(y, hover_at({0, 0, 1}));
  ASSERT_EQ(out.rotor_speed_command.minCoeff(), 0.0);
  EXPECT_LT(out.rotor_speed_command.maxCoeff(), model.max_rotor_speed_rad_s);
  EXPECT_TRUE(out.saturated);
}

// A boundary layer wider than any surface value makes the law linear, s_dot = -(k / b) s: no
// loophole either, since the seed's law is linear inside its layer by design and the cost
// judges the flight, not the law. What a very wide layer gives up is the sliding-mode
// robustness outside it, which held-out validation measures. Inside the layer the switching
// term is exactly linear in s:
TEST(SmcController, InsideAWideBoundaryLayerTheLawIsLinear) {
  const VehicleParams model = crazyflie2();
  Gains wide = published_gains();
  wide.b = {1e3, 1e3, 1e3, 1e3};
  auto u2_for_roll = [&](double roll) {
    SmcController<double> c(model, wide);
    Measurement<double> y = at_rest({0, 0, 1});
    y.euler_rad = {roll, 0, 0};
    return c.update(y, hover_at({0, 0, 1})).wrench[1];
  };
  // s2 = lambda2 roll here; u2 = -Ix k2 sat(s2 / b2) = -Ix k2 lambda2 roll / b2.
  const double expected = -model.inertia_xx_kg_m2 * wide.k[1] * wide.lambda[1] * 0.1 / wide.b[1];
  EXPECT_NEAR(u2_for_roll(0.1), expected, 1e-15);
  EXPECT_NEAR(u2_for_roll(0.2), 2 * expected, 1e-15);
}

TEST(SmcController, AnglesWrapIntoTheSurface) {
  const VehicleParams model = crazyflie2();
  SmcController<double> controller(model, published_gains());
  Measurement<double> y = at_rest({0, 0, 1});
  y.euler_rad.z() = 2 * M_PI - 0.1;  // The same heading as -0.1 rad.
  const ControlOutput<double> out = controller.update(y, hover_at({0, 0, 1}));
  EXPECT_NEAR(out.surface[3], 5.0 * -0.1, 1e-12);
}

ReferencePoint facing(const Eigen::Vector3d& p, double yaw, double rate, double acceleration) {
  ReferencePoint r = hover_at(p);
  r.yaw_rad = yaw;
  r.yaw_rate_rad_s = rate;
  r.yaw_acceleration_rad_s2 = acceleration;
  return r;
}

TEST(SmcController, TheYawLawFliesTheReferencesYaw) {
  const VehicleParams model = crazyflie2();
  const Gains gains = published_gains();
  SmcController<double> controller(model, gains);
  // On the reference's yaw and yaw rate: s4 = 0, and u4 is the desired acceleration's Iz psi_dd_d
  // alone (no roll or pitch rate, so no coupling term).
  Measurement<double> y = at_rest({0, 0, 1});
  y.euler_rad.z() = 0.3;
  y.euler_rate_rad_s.z() = 0.2;
  ControlOutput<double> out = controller.update(y, facing({0, 0, 1}, 0.3, 0.2, 0.5));
  EXPECT_EQ(out.surface[3], 0.0);
  EXPECT_NEAR(out.wrench[3], model.inertia_zz_kg_m2 * 0.5, 1e-20);
  // Behind the reference by 0.05 rad and 0.1 rad/s: s4 = -0.1 + lambda4 (-0.05), and the slope
  // term -Iz lambda4 e_dot joins u4.
  y.euler_rad.z() = 0.25;
  y.euler_rate_rad_s.z() = 0.1;
  out = controller.update(y, facing({0, 0, 1}, 0.3, 0.2, 0.5));
  const double s4 = -0.1 + gains.lambda[3] * -0.05;
  EXPECT_NEAR(out.surface[3], s4, 1e-15);
  const double iz = model.inertia_zz_kg_m2;
  EXPECT_NEAR(out.wrench[3],
              iz * 0.5 - iz * gains.lambda[3] * -0.1 - iz * gains.k[3] * (s4 / gains.b[3]), 1e-18);
  // The yaw error wraps: a reference a full turn ahead is the same heading.
  y.euler_rad.z() = -0.1;
  y.euler_rate_rad_s.z() = 0.0;
  out = controller.update(y, facing({0, 0, 1}, 2 * M_PI - 0.1, 0.0, 0.0));
  EXPECT_NEAR(out.surface[3], 0.0, 1e-12);
}

// The outer loop is invariant under rotation about z: a vehicle behind the reference by e
// (world frame) with the reference facing psi_d commands the roll and pitch that the seed's
// loop commands at psi_d = 0 for e rotated into the heading frame.
TEST(SmcController, OuterLoopTiltsInTheHeadingFrameOfTheReferenceYaw) {
  const VehicleParams model = crazyflie2();
  for (const double yaw : {M_PI / 2, -0.7, 2.5, 7.0}) {
    SmcController<double> turned(model, published_gains()), seed(model, published_gains());
    const Eigen::Vector3d error(-0.012, 0.005, 0.0);
    const double c = std::cos(yaw), s = std::sin(yaw);
    const Eigen::Vector3d in_heading(c * error.x() + s * error.y(), -s * error.x() + c * error.y(),
                                     0.0);
    const Eigen::Vector3d target(0, 0, 1);
    const ControlOutput<double> a =
        turned.update(at_rest(target + error), facing(target, yaw, 0.0, 0.0));
    const ControlOutput<double> b = seed.update(at_rest(target + in_heading), hover_at(target));
    EXPECT_NEAR(a.pitch_desired_rad, b.pitch_desired_rad, 1e-15) << yaw;
    EXPECT_NEAR(a.roll_desired_rad, b.roll_desired_rad, 1e-15) << yaw;
    EXPECT_NEAR(a.commanded_tilt_sin2, b.commanded_tilt_sin2, 1e-15) << yaw;
  }
  // Facing +y, behind the reference in x: the vehicle rolls (phi_d > 0 accelerates +x at psi =
  // pi/2 by eq (1)) and does not pitch.
  SmcController<double> controller(model, published_gains());
  const ControlOutput<double> out =
      controller.update(at_rest({-0.01, 0, 1}), facing({0, 0, 1}, M_PI / 2, 0.0, 0.0));
  EXPECT_NEAR(out.roll_desired_rad, std::asin(40.0 * 0.01 / model.gravity_m_s2), 1e-12);
  EXPECT_NEAR(out.pitch_desired_rad, 0.0, 1e-17);
}

// The sliding condition of eq (9) on the design plant. At every control instant where a surface
// is outside its boundary layer and no rotor is clamped, s_dot evaluated from eqs (1)-(6) with
// the applied wrench must satisfy s s_dot <= -k |s|. The desired angles are held over the period
// (the seed sets desired rates to zero), so s_dot = e_ddot + lambda e_dot with phi_d fixed.
//
// z and yaw cancel the model exactly: s_dot = -k sat(s). Roll and pitch cancel the gyroscopic
// term with the Omega of the previous command (all odometry offers), which leaves the residual
// -Ip/Ix (Omega - Omega_prev) theta_dot (and its pitch twin); the check allows exactly that.
struct SlidingCheck {
  int outside[4] = {0, 0, 0, 0};  // Instants checked per surface.
  double final_error_m = 0.0;
};

SlidingCheck check_sliding(const DesignPlant<double>::State& start, const Gains& gains) {
  const VehicleParams model = crazyflie2();
  SmcController<double> controller(model, gains);
  const DesignPlant<double> plant(model);
  const Mixer mixer(model);
  const ReferencePoint ref = hover_at({0, 0, 1});
  DesignPlant<double>::State x = start;
  SlidingCheck result;
  double omega_previous = 0.0;
  for (int k = 0; k < 8000; ++k) {
    const ControlOutput<double> out = controller.update(DesignPlant<double>::measure(x), ref);
    const Eigen::Vector4d& w = out.rotor_speed_command;
    const double omega = differential_rotor_speed(w);
    const Eigen::Vector4d u = mixer.wrench(Eigen::Vector4d(w.cwiseAbs2()));
    const DesignPlant<double>::State dx = plant.derivative(x, u, omega);
    const double s_dot[4] = {dx[8] + gains.lambda[0] * x[8], dx[9] + gains.lambda[1] * x[9],
                             dx[10] + gains.lambda[2] * x[10], dx[11] + gains.lambda[3] * x[11]};
    const double ip = model.rotor_inertia_kg_m2;
    const double residual[4] = {0.0,
                                -ip / model.inertia_xx_kg_m2 * (omega - omega_previous) * x[10],
                                ip / model.inertia_yy_kg_m2 * (omega - omega_previous) * x[9], 0.0};
    for (int i = 0; i < 4 && !out.saturated; ++i) {
      const double s = out.surface[i];
      if (std::abs(s) <= gains.b[i]) continue;
      ++result.outside[i];
      EXPECT_NEAR(s_dot[i], -gains.k[i] * boundary_layer_sat(s, 1.0 / gains.b[i]) + residual[i],
                  1e-9 * gains.k[i])
          << "surface " << i + 1 << " at step " << k;
      EXPECT_LE(s * s_dot[i], -gains.k[i] * std::abs(s) + std::abs(s * residual[i]) + 1e-9)
          << "surface " << i + 1 << " at step " << k << ": s = " << s << ", s_dot = " << s_dot[i];
    }
    omega_previous = omega;
    plant.step(x, w, 1e-3);
  }
  result.final_error_m = (x.head<3>() - ref.position_m).norm();
  return result;
}

Gains thin_boundary_layers() {
  Gains gains = published_gains();
  gains.kd = 5.0;
  gains.b = {0.2, 0.2, 0.2, 0.2};
  return gains;
}

TEST(SmcController, SlidingConditionHoldsForZ) {
  // Level, 0.4 m low and climbing at 2 m/s: s1 = 2 - 7 * 0.4 < -b1 while u1 stays inside the
  // rotor limits (the margin above hover is only a third of the weight).
  DesignPlant<double>::State x = DesignPlant<double>::initial_state({0, 0, 0.6});
  x[8] = 2.0;
  const SlidingCheck check = check_sliding(x, thin_boundary_layers());
  EXPECT_GT(check.outside[0], 5);
  EXPECT_LT(check.final_error_m, 1e-3);
}

TEST(SmcController, SlidingConditionHoldsForAttitude) {
  // Tilted, yawed and spinning, with gentler switching gains so that the reaching phase
  // (|s| / k) lasts tens of periods without clamping a rotor; the condition holds for any k > 0.
  DesignPlant<double>::State x = DesignPlant<double>::initial_state({0, 0, 1});
  x.segment<3>(3) = Eigen::Vector3d(0.12, -0.1, 0.4);
  x.segment<3>(9) = Eigen::Vector3d(-0.3, 0.5, 0.2);
  Gains gains = thin_boundary_layers();
  gains.k = {15.0, 30.0, 30.0, 5.0};
  const SlidingCheck check = check_sliding(x, gains);
  for (int i = 1; i < 4; ++i) EXPECT_GT(check.outside[i], 5) << "surface " << i + 1;
  EXPECT_LT(check.final_error_m, 1e-3);
}

}  // namespace
}  // namespace quadtune
