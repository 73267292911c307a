// Rotor layout, mixer (rotor speeds -> body wrench U) and its exact inverse, the allocation.
//
// Layout (CrazyS crazyflie2.xacro): rotors 1..4 (CrazyS motor_number 0..3) at (x, y, z) in the
// body frame (x forward, y left, z up), a = l / sqrt(2):
//   1 (+a, -a, h) ccw;  2 (-a, -a, h) cw;  3 (-a, +a, h) ccw;  4 (+a, +a, h) cw.
// With q_i = w_i^2 the mixer is
//   u1 = kF (q1 + q2 + q3 + q4)             collective thrust (N)
//   u2 = kF a (-q1 - q2 + q3 + q4)          roll moment about body x (N m)
//   u3 = kF a (-q1 + q2 + q3 - q4)          pitch moment about body y (N m)
//   u4 = kF kM (-q1 + q2 - q3 + q4)         yaw moment about body z (N m)
// and Omega = w1 - w2 + w3 - w4 (ccw positive) is the net rotor speed whose angular momentum
// Ip Omega gives the gyroscopic terms of eqs (4)-(5).
#pragma once

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "core/scalar.h"
#include "core/vehicle.h"

namespace quadtune {

// Sign of rotor i in the roll (u2), pitch (u3) and yaw (u4) rows of the mixer; also the sign of
// its body y coordinate (roll), minus its body x coordinate (pitch) and minus its spin (yaw).
inline constexpr std::array<std::array<double, 4>, 3> kMixerSigns = {{
    {-1.0, -1.0, +1.0, +1.0},  // u2: rotors on the left (+y) roll the vehicle positive.
    {-1.0, +1.0, +1.0, -1.0},  // u3: rotors at the back (-x) pitch it positive.
    {-1.0, +1.0, -1.0, +1.0},  // u4: the reaction torque of a ccw rotor is clockwise.
}};

// Spin direction of rotor i: +1 ccw (angular velocity along +z body), -1 cw.
inline constexpr std::array<double, 4> kRotorSpin = {+1.0, -1.0, +1.0, -1.0};

// Body-frame position of rotor i divided by a = l / sqrt(2) (x, y); z is the rotor height.
inline constexpr std::array<std::array<double, 2>, 4> kRotorPositionOverA = {{
    {+1.0, -1.0},
    {-1.0, -1.0},
    {-1.0, +1.0},
    {+1.0, +1.0},
}};

// U = M q, with q = w^2. The coefficients are of type C: double for one vehicle, Lanes<W> for W
// plants whose kF or kM differ (a robustness study perturbs them).
template <typename C>
class BasicMixer {
 public:
  BasicMixer(const C& thrust_coefficient, const C& moment_coefficient, double arm_length)
      : kF_(thrust_coefficient),
        kF_a_(thrust_coefficient * (arm_length / std::sqrt(2.0))),
        kF_kM_(thrust_coefficient * moment_coefficient) {}

  template <typename T>
  Vec4<T> wrench(const Vec4<T>& squared_speeds) const {
    Vec4<T> u;
    u[0] =
        kF_ * (((squared_speeds[0] + squared_speeds[1]) + squared_speeds[2]) + squared_speeds[3]);
    u[1] = kF_a_ * signed_sum(kMixerSigns[0], squared_speeds);
    u[2] = kF_a_ * signed_sum(kMixerSigns[1], squared_speeds);
    u[3] = kF_kM_ * signed_sum(kMixerSigns[2], squared_speeds);
    return u;
  }

 protected:
  template <typename T>
  static T signed_sum(const std::array<double, 4>& signs, const Vec4<T>& q) {
    return ((signs[0] * q[0] + signs[1] * q[1]) + signs[2] * q[2]) + signs[3] * q[3];
  }

  C kF_;     // kF (N s^2)
  C kF_a_;   // kF l / sqrt(2) (N m s^2)
  C kF_kM_;  // kF kM (N m s^2)
};

class Mixer : public BasicMixer<double> {
 public:
  explicit Mixer(const VehicleParams& p)
      : BasicMixer<double>(p.thrust_coefficient, p.moment_coefficient_m, p.arm_length_m) {}
  Eigen::Matrix4d matrix() const;
};

// q = A U with A = M^-1, row i = [1/(4 kF), s2_i sqrt2/(4 kF l), s3_i sqrt2/(4 kF l), s4_i/(4 kM
// kF)].
class Allocation {
 public:
  explicit Allocation(const VehicleParams& params);

  template <typename T>
  Vec4<T> squared_speeds(const Vec4<T>& wrench) const {
    Vec4<T> q;
    for (int i = 0; i < 4; ++i) {
      q[i] = thrust_ * wrench[0] + (kMixerSigns[0][i] * moment_) * wrench[1] +
             (kMixerSigns[1][i] * moment_) * wrench[2] + (kMixerSigns[2][i] * yaw_) * wrench[3];
    }
    return q;
  }

  Eigen::Matrix4d matrix() const;
  // A(i, axis) = sign(axis, i) x magnitude(axis): the change of w_i^2 per unit of U[axis]
  // (axis 0 thrust, 1 roll, 2 pitch, 3 yaw); the sign is +1 for thrust, else kMixerSigns.
  double magnitude(int axis) const { return axis == 0 ? thrust_ : axis == 3 ? yaw_ : moment_; }
  static double sign(int axis, int rotor) { return axis == 0 ? 1.0 : kMixerSigns[axis - 1][rotor]; }

 private:
  double thrust_;  // 1 / (4 kF)
  double moment_;  // sqrt(2) / (4 kF l)
  double yaw_;     // 1 / (4 kM kF)
};

// Omega = w1 - w2 + w3 - w4.
template <typename T>
T differential_rotor_speed(const Vec4<T>& w) {
  return w[0] - w[1] + w[2] - w[3];
}

}  // namespace quadtune
