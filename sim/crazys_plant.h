// The plant the seed was tuned on: CrazyS in Gazebo with the RotorS motor plugin.
//
// Full rigid body in the world frame W (z up) and body frame B (x forward, y left, z up):
//   p_W_dot = v_W
//   v_W_dot = R_WB F_B / m - g e_z
//   q_WB_dot = 1/2 q_WB (x) (0, w_B)
//   I w_B_dot = tau_B - w_B x (I w_B + Ip Omega e_z)     (Euler's equation, rotor gyroscopic term)
// Each rotor i at r_i adds thrust kF w_i^2 along e_z, drag -|w_i| c_d v_perp and rolling moment
// -|w_i| c_r v_perp, where v_perp is the rotor's air-relative velocity with its component along the
// rotor axis removed, and a yaw drag torque -spin_i kM kF w_i^2. The forces act at r_i, so drag
// also pitches and rolls the vehicle (the rotors sit h above the centre of mass).
// Induced inflow drag (RotorPy's k_z; CrazyS has none, k_z = 0 there): each rotor's thrust falls
// by k_z |w_i| v_z,i with v_z,i = e_z . (v_B + w_B x r_i) its air-relative velocity along its axis,
// a force at r_i, so it also damps roll and pitch (rotors moving up with the body's rate lose
// thrust, those moving down gain it: 2 k_z l^2 w per rad/s at hover speed w).
//
// Ground: a plane at z = 0. A vehicle on it stays at rest until the net force lifts it; one that
// reaches it stops there, level, and the step reports the speed it arrived at.
#pragma once

#include <array>

#include <Eigen/Core>

#include "core/lane_math.h"
#include "core/mixer.h"
#include "core/scalar.h"
#include "core/smc_controller.h"
#include "sim/motor_model.h"
#include "sim/plant_params.h"

namespace quadtune {

template <typename T>
struct CrazySState {
  // p_W (0..2), v_W (3..5), q_WB = (w, x, y, z) (6..9), w_B (10..12).
  using Body = Eigen::Matrix<T, 13, 1>;
  Body body;
  Vec4<T> rotor_speed_rad_s;
  MaskOf<T> on_ground;
};

template <typename T>
struct GroundContact {
  MaskOf<T> touched_down;
  T impact_speed_m_s;  // Vertical speed at touchdown (0 where there was none).
};

template <typename T>
class CrazySPlant {
 public:
  using State = CrazySState<T>;
  using Body = typename State::Body;

  // `shared` gives what every lane has in common, `lanes` what a mismatch may change per lane.
  CrazySPlant(const PlantParams& shared, const LaneConstants<T>& lanes, double step_s)
      : c_(lanes),
        e_(shared.crazys),
        rotor_inertia_(shared.vehicle.rotor_inertia_kg_m2),
        step_s_(step_s),
        motor_(lanes.motor_time_constant_up_s, lanes.motor_time_constant_down_s, step_s,
               shared.vehicle.max_rotor_speed_rad_s),
        a_(shared.vehicle.arm_length_m / std::sqrt(2.0)),
        mixer_(lanes.thrust_coefficient, lanes.moment_coefficient_m, shared.vehicle.arm_length_m),
        inverse_mass_(1.0 / lanes.mass_kg),
        inverse_inertia_(1.0 / lanes.inertia_xx_kg_m2, 1.0 / lanes.inertia_yy_kg_m2,
                         1.0 / lanes.inertia_zz_kg_m2) {}
  CrazySPlant(const PlantParams& params, double step_s)
      : CrazySPlant(params, LaneConstants<T>::of(params), step_s) {}

  // At rest at `position`, level, rotors stopped: on the ground when z <= 0, else released in
  // the air.
  static State initial_state(const Eigen::Vector3d& position_m) {
    State s;
    s.body = Body::Constant(T(0.0));
    for (int i = 0; i < 3; ++i) s.body[i] = T(position_m[i]);
    s.body[6] = T(1.0);
    s.rotor_speed_rad_s = Vec4<T>::Constant(T(0.0));
    s.on_ground = uniform_mask<T>(position_m.z() <= 0.0);
    return s;
  }

  // Rotation body -> world from a (not necessarily unit, inside RK4 stages) quaternion.
  static Mat3<T> rotation(const Body& x) { return rotation(x[6], x[7], x[8], x[9]); }
  // (The factors 2 go on the components first: 2 (a b - c d) = (2a) b - (2c) d, exactly, since
  // doubling is exact; six products fewer.)
  static Mat3<T> rotation(const T& w, const T& qx, const T& qy, const T& qz) {
    const T x2 = 2.0 * qx, y2 = 2.0 * qy, z2 = 2.0 * qz;
    Mat3<T> r;
    r(0, 0) = 1.0 - (y2 * qy + z2 * qz);
    r(0, 1) = x2 * qy - z2 * w;
    r(0, 2) = x2 * qz + y2 * w;
    r(1, 0) = x2 * qy + z2 * w;
    r(1, 1) = 1.0 - (x2 * qx + z2 * qz);
    r(1, 2) = y2 * qz - x2 * w;
    r(2, 0) = x2 * qz - y2 * w;
    r(2, 1) = y2 * qz + x2 * w;
    r(2, 2) = 1.0 - (x2 * qx + y2 * qy);
    return r;
  }

  // dx/dt at rotor speeds `rotor_speed` in the wind `wind_W`.
  Body derivative(const Body& x, const Vec4<T>& rotor_speed, const Vec3<T>& wind_W) const {
    Motion y;
    for (int i = 0; i < 10; ++i) y[i] = x[3 + i];
    Motion dy;
    motion_derivative(y, rotor_terms(rotor_speed), wind_W, dy);
    Body dx;
    for (int i = 0; i < 3; ++i) dx[i] = x[3 + i];
    for (int i = 0; i < 10; ++i) dx[3 + i] = dy[i];
    return dx;
  }

  // Advances the motors toward `rotor_command` and the rigid body by one step in `wind_W`.
  //
  // Classic RK4 (sim/rk4.h) written out for this state, with the same operations in the same
  // order: the position's derivative is the stage's velocity and nothing depends on the
  // position, so the stages' positions are never formed; the rotor terms are computed once for
  // each of the three times the stages sit at (t, t + h/2 twice, t + h).
  GroundContact<T> step(State& s, const Vec4<T>& rotor_command, const Vec3<T>& wind_W) const {
    using std::abs;
    using std::sqrt;
    const RotorSpeedsOverStep<T> w = motor_.advance(s.rotor_speed_rad_s, rotor_command);
    s.rotor_speed_rad_s = w.end;
    Motion y0;  // v, q, w at the step's start.
    for (int i = 0; i < 10; ++i) y0[i] = s.body[3 + i];
    Motion k;
    motion_derivative(y0, rotor_terms(w.start), wind_W, k);
    // Resting on the ground: held until the net vertical force is upward.
    MaskOf<T> held = uniform_mask<T>(false);
    if (any(s.on_ground)) {
      held = s.on_ground && !(k[2] > 0.0);
      s.on_ground = held;
      if (all(held)) return {uniform_mask<T>(false), T(0.0)};
    }
    // Stage k's derivative is (its velocity, k); the sums collect k1 + 2 k2 + 2 k3 + k4.
    Motion sum_k = k;
    T sum_v[3] = {y0[0], y0[1], y0[2]};
    const RotorTerms mid = rotor_terms(w.mid);
    const double fractions[3] = {0.5 * step_s_, 0.5 * step_s_, step_s_};  // Stages 2, 3, 4.
#pragma GCC unroll 3
    for (int stage = 0; stage < 3; ++stage) {
      Motion y;
      for (int i = 0; i < 10; ++i) y[i] = y0[i] + fractions[stage] * k[i];
      motion_derivative(y, stage < 2 ? mid : rotor_terms(w.end), wind_W, k);
      // k2 and k3 count twice, k4 once.
      auto add = [&](T& sum, const T& term) { sum = sum + (stage < 2 ? T(2.0 * term) : term); };
      for (int i = 0; i < 10; ++i) add(sum_k[i], k[i]);
      for (int i = 0; i < 3; ++i) add(sum_v[i], y[i]);
    }
    const double sixth = step_s_ / 6.0;
    Body next;
    for (int i = 0; i < 3; ++i) next[i] = s.body[i] + sixth * sum_v[i];
    for (int i = 0; i < 10; ++i) next[3 + i] = y0[i] + sixth * sum_k[i];
    // Back to a unit quaternion. A step leaves |q|^2 = 1 + e with |e| near rounding, so one
    // Newton step for 1 / sqrt(1 + e) from 1, (3 - |q|^2) / 2, is exact to 3 e^2 / 8, below
    // an ulp for |e| < 1e-8; a lane beyond (tumbling at hundreds of rad/s) takes the division.
    const T norm2 =
        ((next[6] * next[6] + next[7] * next[7]) + next[8] * next[8]) + next[9] * next[9];
    T inverse_q_norm = 1.5 - 0.5 * norm2;
    if (!all(abs(T(norm2 - 1.0)) < kNewtonNormRange)) {
      inverse_q_norm =
          select(abs(T(norm2 - 1.0)) < kNewtonNormRange, inverse_q_norm, T(1.0 / sqrt(norm2)));
    }
    for (int i = 6; i < 10; ++i) next[i] = next[i] * inverse_q_norm;
    if (any(held)) {
      for (int i = 0; i < 13; ++i) s.body[i] = select(held, s.body[i], next[i]);
    } else {
      s.body = next;
    }

    const MaskOf<T> touched = !held && s.body[2] < 0.0;
    if (!any(touched)) return {touched, T(0.0)};
    return land(s, touched);
  }

  // Odometry: position, world velocity, ZYX Euler angles and Euler-angle rates.
  static Measurement<T> measure(const State& s) {
    const OdometryFrame f = odometry_frame(s);
    const Mat3<T>& r = f.rotation;
    return odometry(s, f,
                    Vec3<T>(math::atan2(r(2, 1), r(2, 2)), math::atan2(T(-r(2, 0)), f.cos_pitch),
                            math::atan2(r(1, 0), r(0, 0))));
  }

  // What the odometry computes before its angles: R, and the sines and cosines of the Euler
  // angles from R's last row and first column, sin(theta) = -R31, cos(theta) =
  // sqrt(R32^2 + R33^2), (sin, cos)(phi) = (R32, R33) / cos(theta), (sin, cos)(psi) =
  // (R21, R11) / cos(theta).
  struct OdometryFrame {
    Mat3<T> rotation;
    T cos_pitch, inverse_cos_pitch;
    T sine[3], cosine[3];  // Of roll, pitch and yaw.
  };
  static OdometryFrame odometry_frame(const State& s) {
    using std::sqrt;
    OdometryFrame f;
    const Mat3<T>& r = f.rotation = rotation(s.body);
    f.cos_pitch = sqrt(r(2, 1) * r(2, 1) + r(2, 2) * r(2, 2));
    f.inverse_cos_pitch = 1.0 / max_of(f.cos_pitch, T(1e-9));
    f.sine[0] = r(2, 1) * f.inverse_cos_pitch;
    f.cosine[0] = r(2, 2) * f.inverse_cos_pitch;
    f.sine[1] = -r(2, 0);
    f.cosine[1] = f.cos_pitch;
    f.sine[2] = r(1, 0) * f.inverse_cos_pitch;
    f.cosine[2] = r(0, 0) * f.inverse_cos_pitch;
    return f;
  }
  // The measurement with the Euler angles `euler`; the rates by the ZYX map, which needs no
  // trigonometry given the frame.
  static Measurement<T> odometry(const State& s, const OdometryFrame& f, const Vec3<T>& euler) {
    const T p = s.body[10], q = s.body[11], rr = s.body[12];
    const T &sin_roll = f.sine[0], &cos_roll = f.cosine[0];
    const T tan_pitch = -f.rotation(2, 0) * f.inverse_cos_pitch;
    const T yz = q * sin_roll + rr * cos_roll;
    Measurement<T> m;
    m.position_m = Vec3<T>(s.body[0], s.body[1], s.body[2]);
    m.velocity_m_s = Vec3<T>(s.body[3], s.body[4], s.body[5]);
    m.euler_rad = euler;
    m.euler_rate_rad_s =
        Vec3<T>(p + yz * tan_pitch, q * cos_roll - rr * sin_roll, yz * f.inverse_cos_pitch);
    m.has_tilt_cosine = true;
    m.tilt_cosine = f.rotation(2, 2);  // cos(phi) cos(theta)
    return m;
  }

  // cos(tilt) = R_33: the cosine of the angle between body z and world z.
  static T tilt_cosine(const State& s) {
    return 1.0 - 2.0 * (s.body[7] * s.body[7] + s.body[8] * s.body[8]);
  }

 private:
  static constexpr double kNewtonNormRange = 1e-8;  // |q|^2 - 1 where Newton's step is exact.

  // The part of the state whose derivative the forces give: v_W (0..2), q_WB (3..6), w_B (7..9).
  using Motion = std::array<T, 10>;

  // What the rotors contribute at given speeds w_i, the same in every RK4 stage at one time.
  // With s_i = |w_i| and the rotor positions r_i = (x_i, y_i, h), x_i, y_i = +-a, every force and
  // moment below is linear in S = sum s_i, Sx = sum s_i x_i, Sy = sum s_i y_i and the mixer's
  // sums of w_i^2.
  struct RotorTerms {
    T sum, sum_x, sum_y;    // S, Sx, Sy
    T sum_xy;               // Sxy = sum s_i x_i y_i (with inflow drag only; else 0)
    Vec4<T> thrust_wrench;  // Thrust, its moments, yaw drag.
    T differential_speed;   // Omega = w1 - w2 + w3 - w4
  };

  RotorTerms rotor_terms(const Vec4<T>& rotor_speed) const {
    using std::abs;
    RotorTerms r;
    const T s1 = abs(rotor_speed[0]), s2 = abs(rotor_speed[1]), s3 = abs(rotor_speed[2]),
            s4 = abs(rotor_speed[3]);
    r.sum = ((s1 + s2) + s3) + s4;
    r.sum_x = a_ * (((s1 - s2) - s3) + s4);  // Rotors 1 and 4 sit at x = +a.
    r.sum_y = a_ * (((s3 + s4) - s1) - s2);  // Rotors 3 and 4 sit at y = +a.
    r.sum_xy = has_inflow_drag() ? T((a_ * a_) * (((s2 + s4) - s1) - s3)) : T(0.0);  // x y = +a^2.
    const Vec4<T> squared(rotor_speed[0] * rotor_speed[0], rotor_speed[1] * rotor_speed[1],
                          rotor_speed[2] * rotor_speed[2], rotor_speed[3] * rotor_speed[3]);
    r.thrust_wrench = mixer_.wrench(squared);
    r.differential_speed = differential_rotor_speed(rotor_speed);
    return r;
  }

  // d(v, q, w)/dt. In closed form over the rotors (RotorTerms), with V the body-frame air velocity:
  //   sum s_i v_perp_i   = (S (Vx + wy h) - wz Sy,  S (Vy - wx h) + wz Sx)
  //   drag F = -c_d that, rolling moment M = -c_r that,
  //   drag moment about z = -c_d (Sx (Vy - wx h) - Sy (Vx + wy h) + 2 a^2 wz S),
  //   drag moments about x, y = (-h F_y, h F_x)   (the forces act h above the centre of mass);
  // the inflow drag, with v_z,i = Vz + wx y_i - wy x_i and x_i^2 = y_i^2 = a^2:
  //   F_z = -k_z sum s_i v_z,i = -k_z (S Vz + wx Sy - wy Sx),
  //   moments about x, y = (sum y_i F_z,i, -sum x_i F_z,i)
  //                      = (-k_z (Sy Vz + wx a^2 S - wy Sxy), k_z (Sx Vz + wx Sxy - wy a^2 S)),
  //   none about z and none from h (the force is along the rotor axis).
  [[gnu::always_inline]] void motion_derivative(const Motion& y, const RotorTerms& rotors,
                                                const Vec3<T>& wind_W, Motion& dy) const {
    const T qw = y[3], qx = y[4], qy = y[5], qz = y[6];
    const T wx = y[7], wy = y[8], wz = y[9];
    const Mat3<T> r_wb = rotation(qw, qx, qy, qz);
    const Vec3<T> v_air_B =
        rotate_back(r_wb, Vec3<T>(y[0] - wind_W[0], y[1] - wind_W[1], y[2] - wind_W[2]));
    const double h = e_.rotor_height_m;
    const double cd = e_.rotor_drag_coefficient, cr = e_.rolling_moment_coefficient;
    const T &sum = rotors.sum, &sum_x = rotors.sum_x, &sum_y = rotors.sum_y;
    const Vec4<T>& thrust_wrench = rotors.thrust_wrench;

    const T along_x = v_air_B[0] + wy * h;
    const T along_y = v_air_B[1] - wx * h;
    const T swept_x = sum * along_x - wz * sum_y;  // sum s_i v_perp,x
    const T swept_y = sum * along_y + wz * sum_x;  // sum s_i v_perp,y
    const T drag_x = -cd * swept_x, drag_y = -cd * swept_y;
    Vec3<T> force_B(drag_x, drag_y, thrust_wrench[0]);
    const T drag_yaw = -cd * ((sum_x * along_y - sum_y * along_x) + (2.0 * a_ * a_) * (wz * sum));
    Vec3<T> torque_B((thrust_wrench[1] - h * drag_y) - cr * swept_x,
                     (thrust_wrench[2] + h * drag_x) - cr * swept_y, thrust_wrench[3] + drag_yaw);
    // A branch on a constant every lane shares: a plant without inflow drag keeps its bits (adding
    // a zero term is not neutral in IEEE arithmetic: -0 + 0 is +0, 0 * inf is NaN) and its cost.
    if (has_inflow_drag()) {
      const double kz = e_.inflow_drag_coefficient;
      const T vz = v_air_B[2];
      const T sum_aa = (a_ * a_) * sum;  // sum s_i x_i^2 = sum s_i y_i^2
      force_B[2] = force_B[2] - kz * ((sum * vz + wx * sum_y) - wy * sum_x);
      torque_B[0] = torque_B[0] - kz * ((sum_y * vz + wx * sum_aa) - wy * rotors.sum_xy);
      torque_B[1] = torque_B[1] + kz * ((sum_x * vz + wx * rotors.sum_xy) - wy * sum_aa);
    }

    const Vec3<T> accel = rotate(r_wb, force_B);
    for (int i = 0; i < 3; ++i) dy[i] = accel[i] * inverse_mass_;
    dy[2] -= e_.gravity_m_s2;
    // Quaternion kinematics: q_dot = 1/2 q (x) (0, w_B), with the half on w_B (exact).
    const T hx = 0.5 * wx, hy = 0.5 * wy, hz = 0.5 * wz;
    dy[3] = (-qx * hx - qy * hy) - qz * hz;
    dy[4] = (qw * hx + qy * hz) - qz * hy;
    dy[5] = (qw * hy + qz * hx) - qx * hz;
    dy[6] = (qw * hz + qx * hy) - qy * hx;
    // Euler's equation with the rotors' angular momentum Ip Omega along body z.
    const Vec3<T> w_B(wx, wy, wz);
    const Vec3<T> inertia(c_.inertia_xx_kg_m2, c_.inertia_yy_kg_m2, c_.inertia_zz_kg_m2);
    Vec3<T> momentum(inertia[0] * wx, inertia[1] * wy, inertia[2] * wz);
    momentum[2] += rotor_inertia_ * rotors.differential_speed;
    const Vec3<T> gyroscopic = cross(w_B, momentum);
    for (int i = 0; i < 3; ++i) dy[7 + i] = (torque_B[i] - gyroscopic[i]) * inverse_inertia_[i];
  }

  bool has_inflow_drag() const { return e_.inflow_drag_coefficient != 0.0; }

  // The lanes in `touched` stop on the ground: level, at rest, yaw kept.
  GroundContact<T> land(State& s, const MaskOf<T>& touched) const {
    const Mat3<T> r = rotation(s.body);
    T sin_half_yaw, cos_half_yaw;
    math::sincos(T(0.5 * math::atan2(r(1, 0), r(0, 0))), sin_half_yaw, cos_half_yaw);
    const GroundContact<T> contact{touched, select(touched, T(-s.body[5]), T(0.0))};
    const T zero(0.0);
    T level[13];
    for (int i = 0; i < 13; ++i) level[i] = zero;
    level[0] = s.body[0];
    level[1] = s.body[1];
    level[6] = cos_half_yaw;
    level[9] = sin_half_yaw;
    for (int i = 0; i < 13; ++i) s.body[i] = select(touched, level[i], s.body[i]);
    s.on_ground = s.on_ground || touched;
    return contact;
  }

  LaneConstants<T> c_;
  CrazySExtras e_;
  double rotor_inertia_;
  double step_s_;
  MotorModel<T> motor_;
  double a_;               // l / sqrt(2) (m)
  BasicMixer<T> mixer_;    // This plant's kF and kM.
  T inverse_mass_;         // 1 / m, per lane: a product in each RK4 stage, not a division.
  Vec3<T> inverse_inertia_;  // 1 / Ixx, 1 / Iyy, 1 / Izz
};

// The sines and cosines of the true roll and pitch at a flight's last measurement, from the
// plant's own trigonometry: what odometry noise on the angles moves the tilt cosine from
// (sim/flight_loop.h).
template <typename T>
struct TiltTrig {
  T sine[2], cosine[2];  // Of roll, pitch.
};

// The odometry of a flight: CrazySPlant::measure(), with the Euler angles carried from one
// measurement to the next instead of three atan2 each time (a tenth of a CrazyS rollout).
//
// Between two measurements an angle moves by d, with sin d = sin(a) cos(a0) - cos(a) sin(a0)
// and cos d = cos(a) cos(a0) + sin(a) sin(a0) from the frames' sines and cosines (the new ones
// and those kept from the last measurement), so a = a0 + asin(sin d), by its series to the
// ninth power for |sin d| < 0.02 (a turn rate up to 20 rad/s at 1 kHz; the next term is below
// 3e-19 of d), then wrapped to (-pi, pi]. A lane outside that range, every lane at the first
// measurement and every 64th, takes CrazySPlant::measure()'s atan2, so the rounding of the sums
// never accumulates over more than 64 steps.
template <typename T>
class CrazySOdometry {
 public:
  Measurement<T> measure(const CrazySState<T>& s) {
    using std::abs;
    using Plant = CrazySPlant<T>;
    const typename Plant::OdometryFrame f = Plant::odometry_frame(s);
    Vec3<T> euler = Vec3<T>::Constant(T(0.0));
    MaskOf<T> carried = uniform_mask<T>(count_++ % kAnchorSteps != 0);
    if (any(carried)) {
      for (int i = 0; i < 3; ++i) {
        const T sin_d = f.sine[i] * cosine_[i] - f.cosine[i] * sine_[i];
        const T cos_d = f.cosine[i] * cosine_[i] + f.sine[i] * sine_[i];
        carried = carried && abs(sin_d) < kMaxSinStep && cos_d > 0.0;
        const T x = sin_d, xx = x * x;
        // asin x = x + x^3/6 + 3x^5/40 + 5x^7/112 + 35x^9/1152.
        const T d = x + (x * xx) * (1.0 / 6.0 +
                                    xx * (3.0 / 40.0 + xx * (5.0 / 112.0 + xx * (35.0 / 1152.0))));
        const T a = angle_[i] + d;
        euler[i] = select(a > math::kPi, T(a - 2.0 * math::kPi),
                          select(a <= -math::kPi, T(a + 2.0 * math::kPi), a));
      }
    }
    if (!all(carried)) {
      const Mat3<T>& r = f.rotation;
      const Vec3<T> full(math::atan2(r(2, 1), r(2, 2)), math::atan2(T(-r(2, 0)), f.cos_pitch),
                         math::atan2(r(1, 0), r(0, 0)));
      for (int i = 0; i < 3; ++i) euler[i] = select(carried, euler[i], full[i]);
    }
    for (int i = 0; i < 3; ++i) {
      angle_[i] = euler[i];
      sine_[i] = f.sine[i];
      cosine_[i] = f.cosine[i];
    }
    return Plant::odometry(s, f, euler);
  }
  // Of the last measurement's roll and pitch, from its rotation matrix.
  TiltTrig<T> tilt_trig() const { return {{sine_[0], sine_[1]}, {cosine_[0], cosine_[1]}}; }

 private:
  static constexpr long kAnchorSteps = 64;
  static constexpr double kMaxSinStep = 0.02;

  long count_ = 0;
  T angle_[3]{}, sine_[3]{}, cosine_[3]{};  // Of the last measurement's roll, pitch and yaw.
};

}  // namespace quadtune
