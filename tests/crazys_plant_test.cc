#include "sim/crazys_plant.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/vehicle.h"

namespace quadtune {
namespace {

using Plant = CrazySPlant<double>;
using State = Plant::State;

PlantParams nominal() { return {crazyflie2(), CrazySExtras{}}; }

State airborne(const Eigen::Vector3d& position, const Eigen::Vector4d& rotor_speed) {
  State s = Plant::initial_state(position);
  s.rotor_speed_rad_s = rotor_speed;
  return s;
}

double plant_hover_speed(const PlantParams& p) {
  return std::sqrt(p.vehicle.mass_kg * p.crazys.gravity_m_s2 / (4 * p.vehicle.thrust_coefficient));
}

TEST(CrazySPlant, HoverIsAnEquilibrium) {
  const PlantParams p = nominal();
  const Plant plant(p, 1e-3);
  const Eigen::Vector4d w = Eigen::Vector4d::Constant(plant_hover_speed(p));
  State s = airborne({0, 0, 1}, w);
  const Plant::Body dx = plant.derivative(s.body, w, Eigen::Vector3d::Zero());
  EXPECT_LT(dx.cwiseAbs().maxCoeff(), 1e-14) << dx.transpose();
  for (int i = 0; i < 2000; ++i) plant.step(s, w, Eigen::Vector3d::Zero());
  EXPECT_LT((s.body.head<3>() - Eigen::Vector3d(0, 0, 1)).norm(), 1e-10);
}

TEST(CrazySPlant, FreeFallFollowsGravity) {
  // Rotors stopped: no thrust and no drag (drag scales with |w|), so z(t) = z0 - g t^2 / 2.
  const PlantParams p = nominal();
  const Plant plant(p, 1e-3);
  State s = airborne({0, 0, 10}, Eigen::Vector4d::Zero());
  for (int i = 0; i < 1000; ++i) plant.step(s, Eigen::Vector4d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_NEAR(s.body[2], 10.0 - 0.5 * 9.8, 1e-12);
  EXPECT_NEAR(s.body[5], -9.8, 1e-12);
}

TEST(CrazySPlant, RotorDragMatchesReferenceSheet) {
  // At hover, moving at 1 m/s along x: about 0.73 N of drag for the vehicle (4 |w| c_d v).
  const PlantParams p = nominal();
  const Plant plant(p, 1e-3);
  const double w = plant_hover_speed(p);
  State s = airborne({0, 0, 1}, Eigen::Vector4d::Constant(w));
  s.body[3] = 1.0;
  const Plant::Body dx = plant.derivative(s.body, s.rotor_speed_rad_s, Eigen::Vector3d::Zero());
  const double drag = -dx[3] * p.vehicle.mass_kg;
  EXPECT_NEAR(drag, 4 * w * p.crazys.rotor_drag_coefficient, 1e-12);
  EXPECT_NEAR(drag, 0.73, 0.01);
  // The drag acts h above the centre of mass: it pitches the nose up (negative pitch moment).
  EXPECT_LT(dx[11], 0.0);
  // Wind blowing at the vehicle's speed cancels it.
  const Plant::Body calm = plant.derivative(s.body, s.rotor_speed_rad_s, Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR(calm[3], 0.0, 1e-15);
}

TEST(CrazySPlant, TorquesMatchTheMixer) {
  // With no motion and no drag, body torques equal the mixer's U and Euler's equation divides by I.
  const PlantParams p = nominal();
  const Plant plant(p, 1e-3);
  const Eigen::Vector4d w(2300, 2250, 2280, 2260);
  const State s = airborne({0, 0, 1}, w);
  const Plant::Body dx = plant.derivative(s.body, w, Eigen::Vector3d::Zero());
  const Eigen::Vector4d u = Mixer(p.vehicle).wrench(Eigen::Vector4d(w.cwiseAbs2()));
  EXPECT_NEAR(dx[10], u[1] / p.vehicle.inertia_xx_kg_m2, 1e-9);
  EXPECT_NEAR(dx[11], u[2] / p.vehicle.inertia_yy_kg_m2, 1e-9);
  EXPECT_NEAR(dx[12], u[3] / p.vehicle.inertia_zz_kg_m2, 1e-9);
  EXPECT_NEAR(dx[5], u[0] / p.vehicle.mass_kg - 9.8, 1e-12);
}

TEST(CrazySPlant, GyroscopicTermHasTheDesignModelsSign) {
  // Eqs (4)-(5): phi_dd = -Ip/Ix Omega theta_dot, theta_dd = +Ip/Iy Omega phi_dot at small rates.
  PlantParams p = nominal();
  p.crazys.rotor_drag_coefficient = 0.0;
  p.crazys.rolling_moment_coefficient = 0.0;
  const Plant plant(p, 1e-3);
  const Eigen::Vector4d w(1000, 0, 0, 0);  // Omega = +1000 rad/s; its own torques removed below.
  State s = airborne({0, 0, 1}, w);
  const Plant::Body still = plant.derivative(s.body, w, Eigen::Vector3d::Zero());
  s.body.segment<3>(10) = Eigen::Vector3d(1e-3, 2e-3, 0);
  const Plant::Body spinning = plant.derivative(s.body, w, Eigen::Vector3d::Zero());
  const double ip = p.vehicle.rotor_inertia_kg_m2;
  EXPECT_NEAR(spinning[10] - still[10], -ip / p.vehicle.inertia_xx_kg_m2 * 1000 * 2e-3, 1e-9);
  EXPECT_NEAR(spinning[11] - still[11], ip / p.vehicle.inertia_yy_kg_m2 * 1000 * 1e-3, 1e-9);
}

// RotorPy's Crazyflie 2.0 (rotorpy/vehicles/crazyflie_params.py; plants/crazyflie.ini), the
// vehicle RotorPy's inflow drag k_z belongs to.
PlantParams rotorpy_crazyflie() {
  PlantParams p = nominal();
  p.vehicle.mass_kg = 0.03;
  p.vehicle.inertia_xx_kg_m2 = p.vehicle.inertia_yy_kg_m2 = 1.43e-5;
  p.vehicle.inertia_zz_kg_m2 = 2.89e-5;
  p.vehicle.arm_length_m = 0.043;
  p.vehicle.thrust_coefficient = 2.3e-8;
  p.vehicle.moment_coefficient_m = 7.8e-10 / 2.3e-8;
  p.vehicle.max_rotor_speed_rad_s = 2500;
  p.crazys.motor_time_constant_up_s = p.crazys.motor_time_constant_down_s = 0.072;
  p.crazys.rotor_drag_coefficient = 1.02506e-6;
  p.crazys.rolling_moment_coefficient = 0.0;
  p.crazys.rotor_height_m = 0.0;
  p.crazys.gravity_m_s2 = 9.81;
  p.crazys.inflow_drag_coefficient = 7.553e-7;
  return p;
}

// What the inflow drag adds to dx/dt: the plant's derivative less that of the same plant with
// k_z = 0.
Plant::Body inflow_part(const PlantParams& p, const Plant::Body& x, const Eigen::Vector4d& w,
                        const Eigen::Vector3d& wind_W) {
  PlantParams off = p;
  off.crazys.inflow_drag_coefficient = 0.0;
  return Plant(p, 1e-3).derivative(x, w, wind_W) - Plant(off, 1e-3).derivative(x, w, wind_W);
}

TEST(CrazySPlant, InflowDragTakesThrustInAClimb) {
  // Level, climbing at v_z, every rotor at w: each rotor meets the air at v_z along its axis and
  // loses k_z w v_z of thrust, 4 k_z w v_z in all (2.7 mN, 9 % of g, at 0.5 m/s and hover
  // speed); the rotors' forces are equal, so nothing turns.
  const PlantParams p = rotorpy_crazyflie();
  const double w = plant_hover_speed(p), vz = 0.5, kz = p.crazys.inflow_drag_coefficient;
  const double m = p.vehicle.mass_kg;
  State s = airborne({0, 0, 1}, Eigen::Vector4d::Constant(w));
  s.body[5] = vz;
  const Eigen::Vector3d still_air = Eigen::Vector3d::Zero();
  Plant::Body d = inflow_part(p, s.body, s.rotor_speed_rad_s, still_air);
  EXPECT_NEAR(d[5] * m, -4 * kz * w * vz, 1e-16);
  EXPECT_NEAR(4 * kz * w * vz, 2.70e-3, 0.01e-3);
  EXPECT_LT(d.segment<3>(10).cwiseAbs().maxCoeff(), 1e-12) << d.transpose();
  EXPECT_EQ(d[3], 0.0);
  EXPECT_EQ(d[4], 0.0);
  // Descending, the rotors gain the same thrust.
  s.body[5] = -vz;
  d = inflow_part(p, s.body, s.rotor_speed_rad_s, still_air);
  EXPECT_NEAR(d[5] * m, 4 * kz * w * vz, 1e-16);
  // The air speed counts, not the ground speed: climbing with a wind that rises as fast, none.
  s.body[5] = vz;
  d = inflow_part(p, s.body, s.rotor_speed_rad_s, Eigen::Vector3d(0, 0, vz));
  EXPECT_EQ(d[5], 0.0);
}

TEST(CrazySPlant, InflowDragDampsRollAndPitch) {
  // At hover, rolling at p: rotor i at y_i = +-a meets the air at p y_i along its axis, so its
  // force -k_z w p y_i, acting at y_i, gives the roll moment -k_z w p sum y_i^2 =
  // -4 k_z w a^2 p = -2 k_z l^2 w p, and no net force (sum y_i = 0). Pitching at q likewise,
  // x_i for y_i. For RotorPy's Crazyflie the damping 2 k_z l^2 w is 5.0e-6 N m s/rad.
  const PlantParams p = rotorpy_crazyflie();
  const double w = plant_hover_speed(p), l = p.vehicle.arm_length_m;
  const double damping = 2 * p.crazys.inflow_drag_coefficient * l * l * w;
  EXPECT_NEAR(damping, 5.0e-6, 0.01e-6);
  const double rate = 2.0;
  for (int axis = 0; axis < 2; ++axis) {
    State s = airborne({0, 0, 1}, Eigen::Vector4d::Constant(w));
    s.body[10 + axis] = rate;
    const Plant::Body d = inflow_part(p, s.body, s.rotor_speed_rad_s, Eigen::Vector3d::Zero());
    const double inertia = axis == 0 ? p.vehicle.inertia_xx_kg_m2 : p.vehicle.inertia_yy_kg_m2;
    EXPECT_NEAR(d[10 + axis] * inertia, -damping * rate, 1e-18) << "axis " << axis;
    EXPECT_NEAR(d[11 - axis], 0.0, 1e-12) << "axis " << axis;  // The other axis.
    EXPECT_NEAR(d[12], 0.0, 1e-12) << "axis " << axis;
    EXPECT_NEAR(d[5], 0.0, 1e-15) << "axis " << axis;
  }
}

TEST(CrazySPlant, InflowDragIsTheSumOverTheRotors) {
  // Any state (tilted, moving, turning, in wind, unequal rotors, rotors above the centre of
  // mass): the plant's closed form against the sum written out rotor by rotor, RotorPy's
  // H_z,i = -k_z w_i v_z,i at r_i with v_i = R^T (v_W - wind) + w_B x r_i and the moments r_i x H.
  PlantParams p = rotorpy_crazyflie();
  p.crazys.rotor_height_m = 0.02;  // Along the rotor axis: neither v_z,i nor r_i x H depend on it.
  p.crazys.inflow_drag_coefficient = 2e-5;  // Large, so that it stands out of the rounding.
  const Eigen::Quaterniond q = Eigen::Quaterniond(0.9, 0.1, -0.2, 0.3).normalized();
  const Eigen::Vector3d v_W(0.4, -0.3, 0.6), w_B(1.5, -2.0, 0.7), wind_W(0.1, 0.2, -0.3);
  const Eigen::Vector4d w(1700, 1850, 1790, 1620);
  State s = airborne({0, 0, 1}, w);
  s.body.segment<3>(3) = v_W;
  s.body.segment<4>(6) << q.w(), q.x(), q.y(), q.z();
  s.body.segment<3>(10) = w_B;
  const Plant::Body d = inflow_part(p, s.body, w, wind_W);

  const Eigen::Matrix3d r_WB = q.toRotationMatrix();
  const Eigen::Vector3d v_air_B = r_WB.transpose() * (v_W - wind_W);
  const double a = p.vehicle.arm_length_m / std::sqrt(2.0), h = p.crazys.rotor_height_m;
  const Eigen::Vector3d rotors[4] = {{a, -a, h}, {-a, -a, h}, {-a, a, h}, {a, a, h}};
  Eigen::Vector3d force_B = Eigen::Vector3d::Zero(), moment_B = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d v_i = v_air_B + w_B.cross(rotors[i]);
    const Eigen::Vector3d h_i(0, 0, -p.crazys.inflow_drag_coefficient * w[i] * v_i.z());
    force_B += h_i;
    moment_B += rotors[i].cross(h_i);
  }
  ASSERT_GT(moment_B.head<2>().norm(), 1e-4);  // Far from nothing.
  const Eigen::Vector3d accel_W = r_WB * force_B / p.vehicle.mass_kg;
  const Eigen::Vector3d inertia(p.vehicle.inertia_xx_kg_m2, p.vehicle.inertia_yy_kg_m2,
                                p.vehicle.inertia_zz_kg_m2);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(d[3 + i], accel_W[i], 1e-12) << i;
    EXPECT_NEAR(d[10 + i], moment_B[i] / inertia[i], 1e-9) << i;
  }
  EXPECT_EQ(moment_B[2], 0.0);
  EXPECT_EQ(d.head<3>(), Eigen::Vector3d::Zero());
  EXPECT_EQ(d.segment<4>(6), Eigen::Vector4d::Zero());
}

TEST(CrazySPlant, QuaternionNormKeptWhileTumbling) {
  const PlantParams p = nominal();
  const Plant plant(p, 1e-3);
  State s = airborne({0, 0, 100}, Eigen::Vector4d(2600, 1000, 2400, 1500));
  s.body.segment<3>(10) = Eigen::Vector3d(8.0, -5.0, 3.0);
  for (int i = 0; i < 5000; ++i) {
    plant.step(s, Eigen::Vector4d(2600, 1000, 2400, 1500), Eigen::Vector3d::Zero());
    ASSERT_NEAR(s.body.segment<4>(6).norm(), 1.0, 1e-14) << "step " << i;
  }
  const Eigen::Matrix3d r = Plant::rotation(s.body);
  EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-13);
}

double crazys_error(double h, double reference_step) {
  PlantParams p = nominal();
  const Eigen::Vector4d w(2290, 2260, 2300, 2250);
  auto fly = [&](double step) {
    const Plant plant(p, step);
    State s = airborne({0, 0, 1}, w);  // Motors already at speed: the lag's state is smooth.
    s.body.segment<3>(3) = Eigen::Vector3d(0.3, -0.2, 0.1);
    s.body.segment<3>(10) = Eigen::Vector3d(0.4, -0.3, 0.2);
    const int n = static_cast<int>(std::lround(0.5 / step));
    for (int i = 0; i < n; ++i) plant.step(s, w, Eigen::Vector3d::Zero());
    return s.body;
  };
  return (fly(h) - fly(reference_step)).norm();
}

TEST(CrazySPlant, Rk4IsFourthOrder) {
  // The drag moments make the rotation fast, so the asymptotic regime starts below h = 5 ms
  // (measured ratios: 24 at 10 ms, 19 at 5 ms, 17.5 at 2.5 ms, 16.7 at 1.25 ms).
  constexpr double kReference = 0.01 / 512;
  const double e1 = crazys_error(0.0025, kReference), e2 = crazys_error(0.00125, kReference),
               e3 = crazys_error(0.000625, kReference);
  EXPECT_GT(e1 / e2, 14.0) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 18.5) << e1 << " " << e2;
  EXPECT_GT(e2 / e3, 14.0) << e2 << " " << e3;
  EXPECT_LT(e2 / e3, 18.5) << e2 << " " << e3;
}

TEST(CrazySPlant, RestsOnTheGroundUntilThrustExceedsWeight) {
  const PlantParams p = nominal();
  const Plant plant(p, 1e-3);
  State s = Plant::initial_state(Eigen::Vector3d::Zero());
  ASSERT_TRUE(s.on_ground);
  const double hover = plant_hover_speed(p);
  for (int i = 0; i < 500; ++i) {
    plant.step(s, Eigen::Vector4d::Constant(0.99 * hover), Eigen::Vector3d::Zero());
  }
  EXPECT_TRUE(s.on_ground);
  EXPECT_EQ(s.body.head<6>(), (Eigen::Matrix<double, 6, 1>::Zero()));
  EXPECT_NEAR(s.rotor_speed_rad_s[0], 0.99 * hover, 1e-6);  // The motors spun up meanwhile.
  for (int i = 0; i < 500; ++i) {
    plant.step(s, Eigen::Vector4d::Constant(1.05 * hover), Eigen::Vector3d::Zero());
  }
  EXPECT_FALSE(s.on_ground);
  EXPECT_GT(s.body[2], 0.0);
}

TEST(CrazySPlant, TouchdownStopsAndReportsSpeed) {
  const PlantParams p = nominal();
  const Plant plant(p, 1e-3);
  State s = airborne({0, 0, 0.05}, Eigen::Vector4d::Zero());
  GroundContact<double> contact{false, 0.0};
  for (int i = 0; i < 200 && !contact.touched_down; ++i) {
    contact = plant.step(s, Eigen::Vector4d::Zero(), Eigen::Vector3d::Zero());
  }
  ASSERT_TRUE(contact.touched_down);
  EXPECT_NEAR(contact.impact_speed_m_s, std::sqrt(2 * 9.8 * 0.05), 0.015);
  EXPECT_TRUE(s.on_ground);
  EXPECT_EQ(s.body[2], 0.0);
  EXPECT_EQ(s.body.segment<3>(3), Eigen::Vector3d::Zero());
}

TEST(CrazySPlant, MotorLagMatchesRotorS) {
  // RotorS: w = a w + (1 - a) w_cmd, a = exp(-dt / tau), tau_up speeding up, tau_down slowing.
  const CrazySExtras e;
  const MotorModel<double> motor(e.motor_time_constant_up_s, e.motor_time_constant_down_s, 1e-3,
                                 2618.0);
  Eigen::Vector4d w(0, 2000, 1000, 2618);
  const Eigen::Vector4d cmd(2000, 1000, 1000, 3000);  // Up, down, hold, above the cap.
  const RotorSpeedsOverStep<double> next = motor.advance(w, cmd);
  const double a_up = std::exp(-1e-3 / 0.0125), a_down = std::exp(-1e-3 / 0.025);
  EXPECT_EQ(next.end[0], a_up * 0 + (1 - a_up) * 2000);
  EXPECT_EQ(next.end[1], a_down * 2000 + (1 - a_down) * 1000);
  EXPECT_DOUBLE_EQ(next.end[2], 1000.0);
  EXPECT_DOUBLE_EQ(next.end[3], 2618.0);
  EXPECT_DOUBLE_EQ(next.mid[0], (1 - std::exp(-0.5e-3 / 0.0125)) * 2000);
  // After five time constants of speeding up, within 1 % of the command.
  Eigen::Vector4d speed = Eigen::Vector4d::Zero();
  for (int i = 0; i < 63; ++i)
    speed = motor.advance(speed, Eigen::Vector4d(Eigen::Vector4d::Constant(2000))).end;
  EXPECT_NEAR(speed[0], 2000 * (1 - std::exp(-63e-3 / 0.0125)), 1e-9);
}

TEST(CrazySPlant, OdometryGivesZyxEulerAnglesAndRates) {
  const double roll = 0.3, pitch = -0.4, yaw = 1.1;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  State s = airborne({1, 2, 3}, Eigen::Vector4d::Zero());
  s.body.segment<4>(6) << q.w(), q.x(), q.y(), q.z();
  const Eigen::Vector3d w_B(0.2, -0.5, 0.7);
  s.body.segment<3>(10) = w_B;
  const Measurement<double> m = Plant::measure(s);
  EXPECT_NEAR(m.euler_rad[0], roll, 1e-14);
  EXPECT_NEAR(m.euler_rad[1], pitch, 1e-14);
  EXPECT_NEAR(m.euler_rad[2], yaw, 1e-14);
  // Inverse map: w_B = [phi_dot - sin(theta) psi_dot; ...] (ZYX kinematics).
  const Eigen::Vector3d r = m.euler_rate_rad_s;
  const Eigen::Vector3d back(r[0] - std::sin(pitch) * r[2],
                             std::cos(roll) * r[1] + std::sin(roll) * std::cos(pitch) * r[2],
                             -std::sin(roll) * r[1] + std::cos(roll) * std::cos(pitch) * r[2]);
  EXPECT_LT((back - w_B).norm(), 1e-13);
  EXPECT_NEAR(Plant::tilt_cosine(s), std::cos(roll) * std::cos(pitch), 1e-14);
}

// A tumbling vehicle (6, -4 and 14 rad/s about body x, y, z, near the carried path's 20 rad/s;
// its yaw sweeps through +-pi) seen by the carried odometry and by CrazySPlant::measure()'s three
// atan2: the same angles to rounding (3.1e-15 rad measured; without the series' x^7 term,
// 9e-13), exactly the same at every 64th measurement (the re-anchor), and mostly not
// bit-equal in between (the carried path is taken).
TEST(CrazySOdometry, CarriedAnglesFollowAtan2) {
  const Plant plant(nominal(), 1e-3);
  State s = airborne({0, 0, 1000}, Eigen::Vector4d::Zero());
  s.body.segment<3>(10) = Eigen::Vector3d(6.0, -4.0, 14.0);
  CrazySOdometry<double> odometry;
  double worst = 0.0;
  int differing = 0, wraps = 0;
  double last_yaw = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const Measurement<double> carried = odometry.measure(s), full = Plant::measure(s);
    for (int i = 0; i < 3; ++i) {
      worst = std::max(
          worst, std::abs(std::remainder(carried.euler_rad[i] - full.euler_rad[i], 2.0 * M_PI)));
      EXPECT_GT(carried.euler_rad[i], -M_PI);
      EXPECT_LE(carried.euler_rad[i], M_PI);
    }
    if (k % 64 == 0) {
      EXPECT_EQ(carried.euler_rad, full.euler_rad) << k;
    }
    differing += carried.euler_rad != full.euler_rad;
    wraps += std::abs(carried.euler_rad[2] - last_yaw) > M_PI;
    last_yaw = carried.euler_rad[2];
    EXPECT_EQ(carried.euler_rate_rad_s, full.euler_rate_rad_s);
    plant.step(s, Eigen::Vector4d::Zero(), Eigen::Vector3d::Zero());
  }
  EXPECT_LT(worst, 1e-14);
  EXPECT_GT(differing, 1000);
  EXPECT_GT(wraps, 1);  // The yaw did cross +-pi.
}

// Beyond 20 rad/s (0.02 rad a millisecond step) the series is not used: atan2 every time.
TEST(CrazySOdometry, FastTurnsTakeAtan2) {
  const Plant plant(nominal(), 1e-3);
  State s = airborne({0, 0, 1000}, Eigen::Vector4d::Zero());
  s.body.segment<3>(10) = Eigen::Vector3d(0.0, 0.0, 25.0);
  CrazySOdometry<double> odometry;
  for (int k = 0; k < 500; ++k) {
    EXPECT_EQ(odometry.measure(s).euler_rad, Plant::measure(s).euler_rad) << k;
    plant.step(s, Eigen::Vector4d::Zero(), Eigen::Vector3d::Zero());
  }
}

}  // namespace
}  // namespace quadtune
