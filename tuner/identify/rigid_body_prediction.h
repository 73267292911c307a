// The rigid-body plant (sim/crazys_plant.h) written for any scalar, so that Ceres' Jets
// differentiate it: the prediction of a recorded flight's state from a sample a few steps back.
//
// The same physics as CrazySPlant, in the same frames (world W z up, body B x forward, y left):
//   p_W_dot = v_W,  v_W_dot = R_WB F_B / m - g e_z,  q_WB_dot = 1/2 q_WB (x) (0, w_B),
//   I w_B_dot = tau_B - w_B x (I w_B + Ip Omega e_z),
// thrust kF w^2 and yaw drag kM kF w^2 per rotor, rotor drag -|w| c_d v_perp and rolling moment
// -|w| c_r v_perp at the rotors, h above the centre of mass, the inflow drag -|w| k_z v_z along
// each rotor's axis (v_z = e_z . (v_B + w_B x r_i), so it damps roll and pitch), and the RotorS
// first-order motor lag w += (1 - exp(-dt / tau)) (min(w_cmd, w_max) - w), tau_up when speeding
// up, tau_down when slowing down; classic RK4 with the rotor speeds at each stage's time. No wind,
// no ground (windows that touch the ground are left out by the caller).
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace quadtune::identify {

// The parameters a fit may change, in this order (PlantParameter indexes them).
enum PlantParameter {
  kMass,
  kInertiaXx,
  kInertiaYy,
  kInertiaZz,
  kArmLength,
  kRotorInertia,
  kThrustCoefficient,
  kMomentCoefficient,
  kMotorTimeConstantUp,
  kMotorTimeConstantDown,
  kRotorDragCoefficient,
  kRollingMomentCoefficient,
  kInflowDragCoefficient,
  kRotorHeight,
  kParameterCount
};

template <typename T>
using Params = Eigen::Matrix<T, kParameterCount, 1>;

// The body's state: p_W (0..2), v_W (3..5), q_WB = (w, x, y, z) (6..9), w_B (10..12).
template <typename T>
using BodyState = Eigen::Matrix<T, 13, 1>;

template <typename T>
Eigen::Matrix<T, 3, 3> rotation_of(const T& w, const T& x, const T& y, const T& z) {
  Eigen::Matrix<T, 3, 3> r;
  r(0, 0) = T(1.0) - T(2.0) * (y * y + z * z);
  r(0, 1) = T(2.0) * (x * y - z * w);
  r(0, 2) = T(2.0) * (x * z + y * w);
  r(1, 0) = T(2.0) * (x * y + z * w);
  r(1, 1) = T(1.0) - T(2.0) * (x * x + z * z);
  r(1, 2) = T(2.0) * (y * z - x * w);
  r(2, 0) = T(2.0) * (x * z - y * w);
  r(2, 1) = T(2.0) * (y * z + x * w);
  r(2, 2) = T(1.0) - T(2.0) * (x * x + y * y);
  return r;
}

// d(state)/dt at rotor speeds `w`, with parameters `p` and gravity `g`.
template <typename T, typename W>
BodyState<T> body_derivative(const BodyState<T>& s, const Eigen::Matrix<W, 4, 1>& w,
                             const Params<T>& p, double g) {
  using std::abs;
  const T a = p[kArmLength] / std::sqrt(2.0);
  const T h = p[kRotorHeight], cd = p[kRotorDragCoefficient], cr = p[kRollingMomentCoefficient];
  const T kz = p[kInflowDragCoefficient];
  // Rotor sums: S = sum |w_i|, Sx = sum |w_i| x_i, Sy = sum |w_i| y_i, Sxy = sum |w_i| x_i y_i
  // (rotors 1..4 at (+a,-a), (-a,-a), (-a,+a), (+a,+a)) and the mixer on w_i^2.
  const W s1 = abs(w[0]), s2 = abs(w[1]), s3 = abs(w[2]), s4 = abs(w[3]);
  const W sum = s1 + s2 + s3 + s4;
  const T sum_x = a * (s1 - s2 - s3 + s4);
  const T sum_y = a * (s3 + s4 - s1 - s2);
  const T sum_xy = a * a * (s2 + s4 - s1 - s3);
  const W q1 = w[0] * w[0], q2 = w[1] * w[1], q3 = w[2] * w[2], q4 = w[3] * w[3];
  const T kf = p[kThrustCoefficient];
  const T thrust = kf * (q1 + q2 + q3 + q4);
  const T roll_moment = kf * a * (-q1 - q2 + q3 + q4);
  const T pitch_moment = kf * a * (-q1 + q2 + q3 - q4);
  const T yaw_moment = kf * p[kMomentCoefficient] * (-q1 + q2 - q3 + q4);
  const W omega = w[0] - w[1] + w[2] - w[3];

  const T qw = s[6], qx = s[7], qy = s[8], qz = s[9];
  const T wx = s[10], wy = s[11], wz = s[12];
  const Eigen::Matrix<T, 3, 3> r = rotation_of(qw, qx, qy, qz);
  const Eigen::Matrix<T, 3, 1> v_W(s[3], s[4], s[5]);
  const Eigen::Matrix<T, 3, 1> v_B = r.transpose() * v_W;
  const T along_x = v_B[0] + wy * h;
  const T along_y = v_B[1] - wx * h;
  const T swept_x = sum * along_x - wz * sum_y;
  const T swept_y = sum * along_y + wz * sum_x;
  const T drag_x = -cd * swept_x, drag_y = -cd * swept_y;
  const T drag_yaw = -cd * ((sum_x * along_y - sum_y * along_x) + T(2.0) * a * a * wz * sum);
  // Inflow drag: rotor i's axial air speed v_z,i = Vz + wx y_i - wy x_i (x_i^2 = y_i^2 = a^2).
  const T inflow = -kz * (sum * v_B[2] + wx * sum_y - wy * sum_x);
  const T inflow_roll = -kz * (sum_y * v_B[2] + wx * a * a * sum - wy * sum_xy);
  const T inflow_pitch = kz * (sum_x * v_B[2] + wx * sum_xy - wy * a * a * sum);
  const Eigen::Matrix<T, 3, 1> force_B(drag_x, drag_y, thrust + inflow);
  const Eigen::Matrix<T, 3, 1> torque_B(roll_moment - h * drag_y - cr * swept_x + inflow_roll,
                                        pitch_moment + h * drag_x - cr * swept_y + inflow_pitch,
                                        yaw_moment + drag_yaw);
  BodyState<T> d;
  const Eigen::Matrix<T, 3, 1> accel = r * force_B / p[kMass];
  for (int i = 0; i < 3; ++i) {
    d[i] = s[3 + i];
    d[3 + i] = accel[i];
  }
  d[5] -= T(g);
  const T hx = T(0.5) * wx, hy = T(0.5) * wy, hz = T(0.5) * wz;
  d[6] = -qx * hx - qy * hy - qz * hz;
  d[7] = qw * hx + qy * hz - qz * hy;
  d[8] = qw * hy + qz * hx - qx * hz;
  d[9] = qw * hz + qx * hy - qy * hx;
  const T ix = p[kInertiaXx], iy = p[kInertiaYy], iz = p[kInertiaZz];
  const Eigen::Matrix<T, 3, 1> momentum(ix * wx, iy * wy, iz * wz + p[kRotorInertia] * omega);
  const Eigen::Matrix<T, 3, 1> rate(wx, wy, wz);
  const Eigen::Matrix<T, 3, 1> gyroscopic = rate.cross(momentum);
  d[10] = (torque_B[0] - gyroscopic[0]) / ix;
  d[11] = (torque_B[1] - gyroscopic[1]) / iy;
  d[12] = (torque_B[2] - gyroscopic[2]) / iz;
  return d;
}

// The rotor speeds over one step of `dt` seconds: at its start, middle and end.
template <typename T>
struct RotorSpeedsOverStep {
  Eigen::Matrix<T, 4, 1> start, mid, end;
};

// RotorS's motor lag from `speed` toward `command` (capped at `max_speed`).
template <typename T>
RotorSpeedsOverStep<T> motor_step(const Eigen::Matrix<T, 4, 1>& speed,
                                  const Eigen::Vector4d& command, const Params<T>& p,
                                  double max_speed, double dt) {
  using std::exp;
  RotorSpeedsOverStep<T> out;
  out.start = speed;
  for (int i = 0; i < 4; ++i) {
    const T target = T(std::min(command[i], max_speed));
    const T tau = target > speed[i] ? p[kMotorTimeConstantUp] : p[kMotorTimeConstantDown];
    const T a_mid = exp(T(-0.5 * dt) / tau), a_end = exp(T(-dt) / tau);
    out.mid[i] = a_mid * speed[i] + (T(1.0) - a_mid) * target;
    out.end[i] = a_end * speed[i] + (T(1.0) - a_end) * target;
  }
  return out;
}

// One classic RK4 step, the quaternion normalised after it (as the plant does).
template <typename T, typename W>
void body_step(BodyState<T>& s, const RotorSpeedsOverStep<W>& w, const Params<T>& p, double g,
               double dt) {
  using std::sqrt;
  const BodyState<T> k1 = body_derivative(s, w.start, p, g);
  const BodyState<T> k2 = body_derivative(BodyState<T>(s + (0.5 * dt) * k1), w.mid, p, g);
  const BodyState<T> k3 = body_derivative(BodyState<T>(s + (0.5 * dt) * k2), w.mid, p, g);
  const BodyState<T> k4 = body_derivative(BodyState<T>(s + dt * k3), w.end, p, g);
  s = s + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  const T norm = sqrt(s[6] * s[6] + s[7] * s[7] + s[8] * s[8] + s[9] * s[9]);
  for (int i = 6; i < 10; ++i) s[i] = s[i] / norm;
}

// The quaternion of ZYX Euler angles (roll, pitch, yaw): q = q_z(yaw) q_y(pitch) q_x(roll).
inline Eigen::Vector4d quaternion_of(const Eigen::Vector3d& euler) {
  const double cr = std::cos(0.5 * euler[0]), sr = std::sin(0.5 * euler[0]);
  const double cp = std::cos(0.5 * euler[1]), sp = std::sin(0.5 * euler[1]);
  const double cy = std::cos(0.5 * euler[2]), sy = std::sin(0.5 * euler[2]);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

// Body rates from ZYX Euler angles and their rates (the inverse of the odometry's map).
inline Eigen::Vector3d body_rates_of(const Eigen::Vector3d& euler, const Eigen::Vector3d& rates) {
  const double sr = std::sin(euler[0]), cr = std::cos(euler[0]);
  const double sp = std::sin(euler[1]), cp = std::cos(euler[1]);
  return {rates[0] - rates[2] * sp, rates[1] * cr + rates[2] * cp * sr,
          -rates[1] * sr + rates[2] * cp * cr};
}

}  // namespace quadtune::identify
