// The seed's design model, eqs (1)-(6): the model the sliding-mode laws were derived from.
//
// State X = [x, y, z, phi, theta, psi, x_dot, y_dot, z_dot, phi_dot, theta_dot, psi_dot] (world
// position and velocity, ZYX Euler angles and their rates). The rotors reach their commanded speed
// at once, so the wrench U and Omega are constant over a plant step. No drag, no ground.
#pragma once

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
      : c_(lanes),
        gravity_(shared.vehicle.gravity_m_s2),
        rotor_inertia_(shared.vehicle.rotor_inertia_kg_m2),
        mixer_(lanes.thrust_coefficient, lanes.moment_coefficient_m, shared.vehicle.arm_length_m) {}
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
    const T &s_phi = t.s[0], &c_phi = t.c[0], &s_theta = t.s[1], &c_theta = t.c[1],
            &s_psi = t.s[2], &c_psi = t.c[2];
    const T phi_dot = x[9], theta_dot = x[10], psi_dot = x[11];
    const T &ix = c_.inertia_xx_kg_m2, &iy = c_.inertia_yy_kg_m2, &iz = c_.inertia_zz_kg_m2;
    const double ip = rotor_inertia_;
    const T thrust_per_mass = u[0] / c_.mass_kg;
    State dx;
    for (int i = 0; i < 3; ++i) {
      dx[i] = x[6 + i];
      dx[3 + i] = x[9 + i];
    }
    dx[6] = (c_phi * s_theta * c_psi + s_phi * s_psi) * thrust_per_mass;              // (1)
    dx[7] = (c_phi * s_theta * s_psi - s_phi * c_psi) * thrust_per_mass;              // (2)
    dx[8] = (c_phi * c_theta) * thrust_per_mass - gravity_;                           // (3)
    dx[9] = (theta_dot * psi_dot * ((iy - iz) / ix) - (ip / ix) * omega * theta_dot) +  // (4)
            u[1] / ix;
    dx[10] = (phi_dot * psi_dot * ((iz - ix) / iy) + (ip / iy) * omega * phi_dot) +     // (5)
             u[2] / iy;
    dx[11] = phi_dot * theta_dot * ((ix - iy) / iz) + u[3] / iz;                      // (6)
    return dx;
  }

  // One RK4 step of h seconds with the rotors at `rotor_speed` throughout.
  //
  // The angles of the later RK4 stages differ from the step's by a small delta (h/2 or h times
  // an Euler rate), so their sines and cosines come from the angle-addition formulas with
  // sin(delta) and cos(delta) from short series, instead of three full sincos per stage: the
  // trigonometry was most of the design plant's cost. A lane whose delta exceeds kSmallAngle
  // (a rate over 100 rad/s) takes the full sincos.
  void step(State& x, const Vec4<T>& rotor_speed, double h) const {
    step(x, trig_of(x), rotor_speed, h);
  }
  // The same, with the sines and cosines of x's angles already at hand.
  void step(State& x, const Trig& base, const Vec4<T>& rotor_speed, double h) const {
    const Vec4<T> u = mixer_.wrench(Vec4<T>(rotor_speed.cwiseProduct(rotor_speed)));
    const T omega = differential_rotor_speed(rotor_speed);
    const State k1 = derivative(x, base, u, omega);
    const State x2 = x + (0.5 * h) * k1;
    const State k2 = derivative(x2, shifted(base, x, x2), u, omega);
    const State x3 = x + (0.5 * h) * k2;
    const State k3 = derivative(x3, shifted(base, x, x3), u, omega);
    const State x4 = x + h * k3;
    const State k4 = derivative(x4, shifted(base, x, x4), u, omega);
    x = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  // The state is already in the controller's coordinates.
  static Measurement<T> measure(const State& x) {
    return {x.template segment<3>(0), x.template segment<3>(6), x.template segment<3>(3),
            x.template segment<3>(9)};
  }

  // sin and cos of the angles of `to`, from those of `from` (`base`) and the small differences.
  static Trig shifted(const Trig& base, const State& from, const State& to) {
    using std::abs;
    Trig t;
    MaskOf<T> large = uniform_mask<T>(false);
    for (int i = 0; i < 3; ++i) {
      const T d = to[3 + i] - from[3 + i];
      const T dd = d * d;
      // sin d = d - d^3/3! + ... - d^11/11!... to d^9 and cos d to d^10 (|d| <= 0.05: remainder
      // below 1e-21).
      T sp = 1.0 / 362880.0;
      sp = -1.0 / 5040.0 + dd * sp;
      sp = 1.0 / 120.0 + dd * sp;
      sp = -1.0 / 6.0 + dd * sp;
      const T sin_d = d + (d * dd) * sp;
      T cp = -1.0 / 3628800.0;
      cp = 1.0 / 40320.0 + dd * cp;
      cp = -1.0 / 720.0 + dd * cp;
      cp = 1.0 / 24.0 + dd * cp;
      const T cos_d = (1.0 - 0.5 * dd) + (dd * dd) * cp;
      t.s[i] = base.s[i] * cos_d + base.c[i] * sin_d;
      t.c[i] = base.c[i] * cos_d - base.s[i] * sin_d;
      large = large || abs(d) > kSmallAngle;
    }
    if (any(large)) {
      const Trig full = trig_of(to);
      for (int i = 0; i < 3; ++i) {
        const MaskOf<T> big = abs(T(to[3 + i] - from[3 + i])) > kSmallAngle;
        t.s[i] = select(big, full.s[i], t.s[i]);
        t.c[i] = select(big, full.c[i], t.c[i]);
      }
    }
    return t;
  }

  // cos(tilt) = cos(phi) cos(theta), the cosine of the angle between body z and world z.
  static T tilt_cosine(const State& x) { return math::cos(x[3]) * math::cos(x[4]); }

 private:
  static constexpr double kSmallAngle = 0.05;  // rad

  LaneConstants<T> c_;
  double gravity_;
  double rotor_inertia_;
  BasicMixer<T> mixer_;
};

}  // namespace quadtune
