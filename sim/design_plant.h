// The seed's design model, eqs (1)-(6): the model the sliding-mode laws were derived from.
//
// State X = [x, y, z, phi, theta, psi, x_dot, y_dot, z_dot, phi_dot, theta_dot, psi_dot] (world
// position and velocity, ZYX Euler angles and their rates). The rotors reach their commanded speed
// at once, so the wrench U and Omega are constant over a plant step. No drag, no ground.
#pragma once

#include <array>

#include <Eigen/Core>

#include "core/lane_math.h"
#include "core/mixer.h"
#include "core/scalar.h"
#include "core/smc_controller.h"
#include "sim/plant_params.h"

namespace quadtune {

template <typename T>
class DesignPlant {
 public:
  using State = Eigen::Matrix<T, 12, 1>;

  // `shared` gives what every lane has in common, `lanes` what a mismatch may change per lane.
  DesignPlant(const PlantParams& shared, const LaneConstants<T>& lanes)
      : gravity_(shared.vehicle.gravity_m_s2),
        mixer_(lanes.thrust_coefficient, lanes.moment_coefficient_m, shared.vehicle.arm_length_m) {
    const T &ix = lanes.inertia_xx_kg_m2, &iy = lanes.inertia_yy_kg_m2,
            &iz = lanes.inertia_zz_kg_m2;
    const double ip = shared.vehicle.rotor_inertia_kg_m2;
    inverse_mass_ = 1.0 / lanes.mass_kg;
    inverse_inertia_ = {T(1.0 / ix), T(1.0 / iy), T(1.0 / iz)};
    coupling_ = {T((iy - iz) / ix), T((iz - ix) / iy), T((ix - iy) / iz)};
    gyroscopic_ = {T(ip / ix), T(ip / iy)};
  }
  explicit DesignPlant(const VehicleParams& params)
      : DesignPlant(PlantParams{params, {}}, LaneConstants<T>::of(PlantParams{params, {}})) {}

  // At rest at `position`, level, yaw 0.
  static State initial_state(const Eigen::Vector3d& position_m) {
    State x = State::Constant(T(0.0));
    for (int i = 0; i < 3; ++i) x[i] = T(position_m[i]);
    return x;
  }

  // Sines and cosines of the Euler angles (phi, theta, psi).
  struct Trig {
    T s[3], c[3];
  };

  static Trig trig_of(const State& x) {
    Trig t;
    for (int i = 0; i < 3; ++i) math::sincos(x[3 + i], t.s[i], t.c[i]);
    return t;
  }

  // dX/dt, eqs (1)-(6), for wrench U = (u1, u2, u3, u4) and rotor speed sum Omega.
  State derivative(const State& x, const Vec4<T>& u, const T& omega) const {
    return derivative(x, trig_of(x), u, omega);
  }

  State derivative(const State& x, const Trig& t, const Vec4<T>& u, const T& omega) const {
    State dx;
    T rates[3], acceleration[3], angular_acceleration[3];
    for (int i = 0; i < 3; ++i) {
      dx[i] = x[6 + i];
      dx[3 + i] = x[9 + i];
      rates[i] = x[9 + i];
    }
    linear_acceleration(t, T(u[0] * inverse_mass_), acceleration);
    euler_acceleration(rates, u, omega, angular_acceleration);
    for (int i = 0; i < 3; ++i) {
      dx[6 + i] = acceleration[i];
      dx[9 + i] = angular_acceleration[i];
    }
    return dx;
  }

  // One RK4 step of h seconds with the rotors at `rotor_speed` throughout.
  void step(State& x, const Vec4<T>& rotor_speed, double h) const {
    Trig trig = trig_of(x);
    step(x, trig, rotor_speed, h);
  }
  // The same, with `trig` the sines and cosines of x's angles, updated to those of the new x.
  //
  // Classic RK4 (sim/rk4.h) written out for this state's structure, with the same operations in
  // the same order: position and angle derivatives are the stage's velocities and rates, the
  // thrust term is the same in every stage, and the stages' positions are never needed. Kept in
  // registers this way, the step does about half the memory traffic of whole-state temporaries.
  //
  // The angles of the later RK4 stages, and of the step's end, differ from the step's start by a
  // small delta (h/2 or h times an Euler rate), so their sines and cosines come from the
  // angle-addition formulas with sin(delta) and cos(delta) from short series, instead of three
  // full sincos per stage: the trigonometry was most of the design plant's cost. A lane whose
  // delta exceeds kSmallAngle (at 1 ms steps, a rate over 20 rad/s) takes the full sincos.
  void step(State& x, Trig& trig, const Vec4<T>& rotor_speed, double h) const {
    const Vec4<T> u = mixer_.wrench(Vec4<T>(rotor_speed.cwiseProduct(rotor_speed)));
    const T omega = differential_rotor_speed(rotor_speed);
    const T thrust_per_mass = u[0] * inverse_mass_;
    T angle[3], velocity[3], rate[3];
    for (int i = 0; i < 3; ++i) {
      angle[i] = x[3 + i];
      velocity[i] = x[6 + i];
      rate[i] = x[9 + i];
    }
    // Stage k's derivative is (v_k, w_k, a_k, alpha_k); the sums collect k1 + 2 k2 + 2 k3 + k4.
    T v_k[3], w_k[3], a_k[3], alpha_k[3];
    T sum_v[3], sum_w[3], sum_a[3], sum_alpha[3];
    linear_acceleration(trig, thrust_per_mass, a_k);
    euler_acceleration(rate, u, omega, alpha_k);
    for (int i = 0; i < 3; ++i) {
      sum_v[i] = velocity[i];
      sum_w[i] = rate[i];
      sum_a[i] = a_k[i];
      sum_alpha[i] = alpha_k[i];
      w_k[i] = rate[i];
    }
    const double fractions[3] = {0.5 * h, 0.5 * h, h};  // Stages 2, 3 and 4 sit at t + f.
#pragma GCC unroll 3
    for (int stage = 0; stage < 3; ++stage) {
      const double f = fractions[stage];
      T stage_angle[3], delta[3];
      for (int i = 0; i < 3; ++i) {
        stage_angle[i] = angle[i] + f * w_k[i];
        delta[i] = stage_angle[i] - angle[i];
        v_k[i] = velocity[i] + f * a_k[i];
        w_k[i] = rate[i] + f * alpha_k[i];
      }
      linear_acceleration(shifted(trig, delta, stage_angle), thrust_per_mass, a_k);
      euler_acceleration(w_k, u, omega, alpha_k);
      // k2 and k3 count twice, k4 once.
      auto add = [&](T& sum, const T& k) { sum = sum + (stage < 2 ? T(2.0 * k) : k); };
      for (int i = 0; i < 3; ++i) {
        add(sum_v[i], v_k[i]);
        add(sum_w[i], w_k[i]);
        add(sum_a[i], a_k[i]);
        add(sum_alpha[i], alpha_k[i]);
      }
    }
    const double sixth = h / 6.0;
    T next_angle[3], delta[3];
    for (int i = 0; i < 3; ++i) {
      next_angle[i] = angle[i] + sixth * sum_w[i];
      delta[i] = next_angle[i] - angle[i];
      x[i] = x[i] + sixth * sum_v[i];
      x[3 + i] = next_angle[i];
      x[6 + i] = velocity[i] + sixth * sum_a[i];
      x[9 + i] = rate[i] + sixth * sum_alpha[i];
    }
    trig = shifted(trig, delta, next_angle);
  }
  // The state is already in the controller's coordinates.
  static Measurement<T> measure(const State& x) {
    return {x.template segment<3>(0), x.template segment<3>(6), x.template segment<3>(3),
            x.template segment<3>(9)};
  }

  // Sines and cosines of the angles `to`, from those (`base`) of `to - delta`, by angle addition.
  static Trig shifted(const Trig& base, const T (&delta)[3], const T (&to)[3]) {
    using std::abs;
    Trig t;
    MaskOf<T> large = uniform_mask<T>(false);
    for (int i = 0; i < 3; ++i) {
      const T& d = delta[i];
      const T dd = d * d;
      // sin d = d - d^3/3! + d^5/5! - d^7/7! and cos d = 1 - d^2/2! + d^4/4! - d^6/6!: for
      // |d| <= 0.02 the next terms are below 1e-18 relative, under a hundredth of an ulp.
      const T sin_d = d + (d * dd) * (-1.0 / 6.0 + dd * (1.0 / 120.0 + dd * (-1.0 / 5040.0)));
      const T cos_d = (1.0 - 0.5 * dd) + (dd * dd) * (1.0 / 24.0 + dd * (-1.0 / 720.0));
      t.s[i] = base.s[i] * cos_d + base.c[i] * sin_d;
      t.c[i] = base.c[i] * cos_d - base.s[i] * sin_d;
      large = large || abs(d) > kSmallAngle;
    }
    if (any(large)) {  // A lane turning fast, rare: the full sincos for it.
      for (int i = 0; i < 3; ++i) {
        const MaskOf<T> big = abs(delta[i]) > kSmallAngle;
        T s_full, c_full;
        math::sincos(to[i], s_full, c_full);
        t.s[i] = select(big, s_full, t.s[i]);
        t.c[i] = select(big, c_full, t.c[i]);
      }
    }
    return t;
  }

 private:
  static constexpr double kSmallAngle = 0.02;  // rad

  // Eqs (1)-(3): the world acceleration of thrust u1 (per unit mass) along body z, and gravity.
  void linear_acceleration(const Trig& t, const T& thrust_per_mass, T (&out)[3]) const {
    const T &s_phi = t.s[0], &c_phi = t.c[0], &s_theta = t.s[1], &c_theta = t.c[1], &s_psi = t.s[2],
            &c_psi = t.c[2];
    out[0] = (c_phi * s_theta * c_psi + s_phi * s_psi) * thrust_per_mass;  // (1)
    out[1] = (c_phi * s_theta * s_psi - s_phi * c_psi) * thrust_per_mass;  // (2)
    out[2] = (c_phi * c_theta) * thrust_per_mass - gravity_;               // (3)
  }

  // Eqs (4)-(6): the Euler-angle accelerations at rates (phi_dot, theta_dot, psi_dot).
  void euler_acceleration(const T (&rate)[3], const Vec4<T>& u, const T& omega, T (&out)[3]) const {
    const T &phi_dot = rate[0], &theta_dot = rate[1], &psi_dot = rate[2];
    out[0] = (theta_dot * psi_dot * coupling_[0] - gyroscopic_[0] * omega * theta_dot) +  // (4)
             u[1] * inverse_inertia_[0];
    out[1] = (phi_dot * psi_dot * coupling_[1] + gyroscopic_[1] * omega * phi_dot) +  // (5)
             u[2] * inverse_inertia_[1];
    out[2] = phi_dot * theta_dot * coupling_[2] + u[3] * inverse_inertia_[2];  // (6)
  }

  double gravity_;
  BasicMixer<T> mixer_;
  // Per lane, computed once: 1 / m, 1 / I, the Euler coupling ratios (Iy - Iz) / Ix, (Iz - Ix) /
  // Iy, (Ix - Iy) / Iz and the gyroscopic ratios Ip / Ix, Ip / Iy of eqs (4)-(6).
  T inverse_mass_;
  std::array<T, 3> inverse_inertia_;
  std::array<T, 3> coupling_;
  std::array<T, 2> gyroscopic_;
};

}  // namespace quadtune
