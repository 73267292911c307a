#include "sim/design_plant.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/vehicle.h"

namespace quadtune {
namespace {

using State = DesignPlant<double>::State;

TEST(DesignPlant, HoverIsAnEquilibrium) {
  const VehicleParams p = crazyflie2();
  const DesignPlant<double> plant(p);
  const double w = hover_rotor_speed(p);
  const Eigen::Vector4d speeds = Eigen::Vector4d::Constant(w);
  State x = DesignPlant<double>::initial_state({0.3, -0.2, 1.0});
  const Eigen::Vector4d u = Mixer(p).wrench(Eigen::Vector4d(speeds.cwiseAbs2()));
  EXPECT_NEAR(u[0], p.mass_kg * p.gravity_m_s2, 1e-15);
  const State dx = plant.derivative(x, u, differential_rotor_speed(speeds));
  EXPECT_LT(dx.cwiseAbs().maxCoeff(), 1e-14) << dx.transpose();
  for (int i = 0; i < 1000; ++i) plant.step(x, speeds, 1e-3);
  EXPECT_LT((x.head<3>() - Eigen::Vector3d(0.3, -0.2, 1.0)).norm(), 1e-10);
}

TEST(DesignPlant, FreeFallFollowsGravity) {
  // Rotors stopped: z(t) = z0 - g t^2 / 2. RK4 integrates a quadratic exactly.
  const VehicleParams p = crazyflie2();
  const DesignPlant<double> plant(p);
  State x = DesignPlant<double>::initial_state({0, 0, 10.0});
  for (int i = 0; i < 1000; ++i) plant.step(x, Eigen::Vector4d::Zero(), 1e-3);
  EXPECT_NEAR(x[2], 10.0 - 0.5 * p.gravity_m_s2, 1e-12);
  EXPECT_NEAR(x[8], -p.gravity_m_s2, 1e-12);
  EXPECT_LT(x.segment<2>(0).norm() + x.segment<3>(3).norm(), 1e-15);
}

TEST(DesignPlant, EulerEquationsCouplingSigns) {
  // Eqs (4)-(6) term by term at a state with every rate non-zero and no wrench.
  const VehicleParams p = crazyflie2();
  const DesignPlant<double> plant(p);
  State x = State::Zero();
  x.tail<3>() = Eigen::Vector3d(0.5, -0.7, 0.9);
  const double omega = 300.0;
  const State dx = plant.derivative(x, Eigen::Vector4d::Zero(), omega);
  const double ix = p.inertia_xx_kg_m2, iy = p.inertia_yy_kg_m2, iz = p.inertia_zz_kg_m2;
  const double ip = p.rotor_inertia_kg_m2;
  EXPECT_DOUBLE_EQ(dx[9], -0.7 * 0.9 * (iy - iz) / ix - ip / ix * omega * -0.7);
  EXPECT_DOUBLE_EQ(dx[10], 0.5 * 0.9 * (iz - ix) / iy + ip / iy * omega * 0.5);
  EXPECT_DOUBLE_EQ(dx[11], 0.5 * -0.7 * (ix - iy) / iz);
}

// Error of one second of flight with fixed, unequal rotor speeds, against a step of h / 64.
double design_error(double h) {
  const VehicleParams p = crazyflie2();
  const DesignPlant<double> plant(p);
  const Eigen::Vector4d speeds(2290.0, 2260.0, 2300.0, 2250.0);
  auto fly = [&](double step) {
    State x = DesignPlant<double>::initial_state({0, 0, 1});
    x.segment<3>(9) = Eigen::Vector3d(0.4, -0.3, 0.2);
    const int n = static_cast<int>(std::lround(0.5 / step));
    for (int i = 0; i < n; ++i) plant.step(x, speeds, step);
    return x;
  };
  return (fly(h) - fly(h / 64)).norm();
}

TEST(DesignPlant, Rk4IsFourthOrder) {
  const double e1 = design_error(0.02), e2 = design_error(0.01), e3 = design_error(0.005);
  EXPECT_GT(e1 / e2, 13.0);
  EXPECT_LT(e1 / e2, 19.0);
  EXPECT_GT(e2 / e3, 13.0);
  EXPECT_LT(e2 / e3, 19.0);
}

// The step carries the angles' sines and cosines by angle addition (the flight re-anchors them
// every 64 steps); even 20 000 steps of turning without a re-anchor keep them on the angles.
TEST(DesignPlant, CarriedTrigonometryStaysOnTheAngles) {
  const VehicleParams p = crazyflie2();
  const DesignPlant<double> plant(p);
  const Eigen::Vector4d speeds(2290.0, 2260.0, 2300.0, 2250.0);
  State carried = DesignPlant<double>::initial_state({0, 0, 1});
  carried.segment<3>(9) = Eigen::Vector3d(0.4, -0.3, 0.2);
  State fresh = carried;
  DesignPlant<double>::Trig trig = DesignPlant<double>::trig_of(carried);
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    plant.step(carried, trig, speeds, 1e-3);
    plant.step(fresh, speeds, 1e-3);  // A full sincos at every step.
    const DesignPlant<double>::Trig exact = DesignPlant<double>::trig_of(carried);
    for (int i = 0; i < 3; ++i) {
      worst = std::max({worst, std::abs(trig.s[i] - exact.s[i]), std::abs(trig.c[i] - exact.c[i])});
    }
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_GT(std::abs(carried[11]), 1.0);  // It did turn (the yaw rate grew).
  EXPECT_LT((carried - fresh).norm(), 1e-9 * carried.norm());
}

// Past 0.02 rad in a step (here 30 rad/s) a lane takes the full sincos of its new angle.
TEST(DesignPlant, FastTurnsTakeTheFullSincos) {
  const VehicleParams p = crazyflie2();
  const DesignPlant<double> plant(p);
  State x = DesignPlant<double>::initial_state({0, 0, 1});
  x.segment<3>(9) = Eigen::Vector3d(30.0, 0.001, -30.0);
  DesignPlant<double>::Trig trig = DesignPlant<double>::trig_of(x);
  plant.step(x, trig, Eigen::Vector4d::Constant(2280.0), 1e-3);
  const DesignPlant<double>::Trig exact = DesignPlant<double>::trig_of(x);
  for (int i : {0, 2}) {
    EXPECT_EQ(trig.s[i], exact.s[i]) << i;
    EXPECT_EQ(trig.c[i], exact.c[i]) << i;
  }
  EXPECT_NEAR(trig.s[1], exact.s[1], 1e-17);  // A slow angle keeps the series.
}

}  // namespace
}  // namespace quadtune
