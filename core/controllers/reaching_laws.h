// The laws SmcController can fly on its four surfaces (core/controllers/controller_kind.h names
// them). Each is a policy of three hooks the controller calls for law j (0..3: z, roll, pitch,
// yaw), in the units of the law's bracket: s_dot for z (m/s^2; the controller multiplies by
// m / (cos phi cos theta)), I s_dot for attitude (N m; the controller's products already carry
// the inertia, so `scale` below is 1 for z and Ix, Iy, Iz for the attitude laws):
//   switching(j, s, 1 / b)      the switching function the reaching term -k(.) multiplies;
//   weighted(j, term, value, w) a cancellation term of the law as it enters the bracket, signed,
//                               given the switching value w;
//   added(j, s)                 a term added to the bracket (only where kAddsTerm), once per
//                               control period (it may advance the law's state).
// The seed's law is the identity in all three, so the controller compiled with it is the seed's
// controller, operation for operation.
#pragma once

#include <array>
#include <cmath>

#include "core/gains.h"
#include "core/lanes.h"
#include "core/scalar.h"

namespace quadtune {

// The cancellation terms of a law: U g(y) = slope + desired + model - k sat(s) in the seed's
// general form (section VII): slope = -lambda e_dot, desired = the desired acceleration y_dd_d,
// model = -f(y) (for z, +g; for roll, -(Iy - Iz) theta_dot psi_dot + Ip Omega theta_dot, ...).
enum class LawTerm { kSlope = 0, kDesired = 1, kModel = 2 };

// Eqs (10)-(13): -k sat(s / b).
template <typename T>
class SeedLaw {
 public:
  static constexpr ControllerKind kKind = ControllerKind::kSeed;
  static constexpr bool kAddsTerm = false;
  SeedLaw(const Gains* const*, const std::array<double, 4>&, double) {}
  void reset() {}
  T switching(int, const T& s, const T& inverse_b) const {
    return boundary_layer_sat(s, inverse_b);
  }
  T weighted(int, LawTerm, const T& value, const T&) const { return value; }
  T added(int, const T&) { return T(0.0); }
};

// The seed's section VII law. As printed (PDF conversion garbled it):
//   U = [lambda e_dot S_g(-(lambda e_dot t1 - p1) sat(s)) + y_dd_d S_g(-(y_d t2 - p2) sat(s))
//        - f(y) S_g((f(y) t3 - p3) sat(s)) - k sat(s)] / g(y),
// with S_g "~ 0 at a < 0 and > 1 at a > 0". Read here as follows:
// - Each term T_n is the term as it enters the law U g(y) with its sign: the print's
//   "lambda e_dot" comes with its s_dot = e_dd - lambda e_dot convention, and in the seed's own
//   laws (10)-(13) the term is -lambda e_dot; the second term is y_dd_d (the print's y_d inside
//   the sigmoid lost its dots: every other argument holds the term it weights); the third is
//   -f(y).
// - One rule for all three arguments, a_n = -(T_n t_n - p_n) sat(s / b): the first two as
//   printed, the third as printed up to the sign of p3 (with T_3 = -f the print's
//   (f t3 - p3) sat(s) is -(T_3 t3 + p3) sat(s); one sign convention for p is taken instead).
// - S_g(a) = 1 + a / sqrt(1 + a^2): 1 at a = 0, towards 0 as a -> -inf, in (1, 2) for a > 0.
//   Algebraic rather than logistic, so that it costs a square root, not an exponential.
// - sat(s) is the seed's boundary-layer sat(s / b).
// Why it keeps the sliding condition (p = 0, t >= 0): with the model exact,
// s_dot = sum_n T_n (S_n - 1) - k sat(s), and each a_n has the sign of -T_n sat(s), so where
// T_n sat(s) > 0 the sigmoid is below 1 and where it is < 0 above 1: every
// T_n (S_n - 1) sat(s) <= 0, hence s_dot sat(s) <= -k sat(s)^2. A term that already drives s to
// zero is weakened (less control effort), one that drives it away is strengthened.
// Neutral (t = p = 0): a_n = 0, S_g = 1 exactly, and T_n * 1 = T_n: the seed's law bit for bit.
// t is in the units of the bracket per unit of s_dot, so for attitude it is divided by the
// inertia the controller's terms carry.
template <typename T>
class SigmoidLaw {
 public:
  static constexpr ControllerKind kKind = ControllerKind::kSigmoid;
  static constexpr bool kAddsTerm = false;
  SigmoidLaw(const Gains* const* gains, const std::array<double, 4>& scale, double) {
    for (int l = 0; l < kLaneCount<T>; ++l) {
      const auto& x = gains[l]->extra;
      // Order of extra_gain_specs(kSigmoid): tl1 pl1 ta1 pa1 tf1 pf1, then tl pl tf pf per law.
      set(l, 0, LawTerm::kSlope, x[0], x[1], scale[0]);
      set(l, 0, LawTerm::kDesired, x[2], x[3], scale[0]);
      set(l, 0, LawTerm::kModel, x[4], x[5], scale[0]);
      for (int j = 1; j < 4; ++j) {
        const int base = 6 + 4 * (j - 1);
        set(l, j, LawTerm::kSlope, x[base], x[base + 1], scale[j]);
        set(l, j, LawTerm::kModel, x[base + 2], x[base + 3], scale[j]);
        set(l, j, LawTerm::kDesired, 0.0, 0.0, scale[j]);
      }
    }
  }
  void reset() {}
  T switching(int, const T& s, const T& inverse_b) const {
    return boundary_layer_sat(s, inverse_b);
  }
  T weighted(int j, LawTerm term, const T& value, const T& w) const {
    using std::sqrt;
    const int n = static_cast<int>(term);
    const T a = -(value * t_[j][n] - p_[j][n]) * w;
    return value * (1.0 + a / sqrt(T(1.0 + a * a)));
  }
  T added(int, const T&) { return T(0.0); }

 private:
  void set(int l, int j, LawTerm term, double t, double p, double scale) {
    lane(t_[j][static_cast<int>(term)], l) = t / scale;
    lane(p_[j][static_cast<int>(term)], l) = p;
  }
  T t_[4][3], p_[4][3];
};

// Super-twisting (Levant 1993) added to the seed's reaching term on each surface:
//   s_dot = -k sat(s / b) - alpha |s|^(1/2) sign(s) + v,  v_dot = -beta sign(s),
// v integrated by explicit Euler over the control period (v starts at 0). With k = 0 it is the
// super-twisting algorithm: s and s_dot reach zero in finite time under any disturbance whose
// rate stays below a bound L that the gains dominate (tests/controllers_test.cc certifies a
// pair and its time bound). Neutral (alpha = beta = 0): the added term is -(0 + 0) = -0 every
// period, and x + (-0) is x for every x, -0 included: the seed's law bit for bit. (Hence -v is
// what is stored and the term is -(alpha |s|^(1/2) sign(s) + (-v)): v - alpha ... would give +0,
// which turns the seed's -0 of a yaw law at rest into +0.)
template <typename T>
class SuperTwistingLaw {
 public:
  static constexpr ControllerKind kKind = ControllerKind::kSuperTwisting;
  static constexpr bool kAddsTerm = true;
  SuperTwistingLaw(const Gains* const* gains, const std::array<double, 4>& scale, double period_s) {
    for (int l = 0; l < kLaneCount<T>; ++l) {
      const auto& x = gains[l]->extra;  // alpha1..alpha4, beta1..beta4.
      for (int j = 0; j < 4; ++j) {
        lane(alpha_[j], l) = x[j] * scale[j];
        lane(beta_period_[j], l) = x[4 + j] * scale[j] * period_s;
      }
    }
  }
  void reset() {
    for (T& v : negated_integral_) v = T(0.0);
  }
  T switching(int, const T& s, const T& inverse_b) const {
    return boundary_layer_sat(s, inverse_b);
  }
  T weighted(int, LawTerm, const T& value, const T&) const { return value; }
  T added(int j, const T& s) {
    using std::abs;
    using std::copysign;
    using std::sqrt;
    const T term = -(alpha_[j] * copysign(T(sqrt(T(abs(s)))), s) + negated_integral_[j]);
    const T sign = select(s > 0.0, T(1.0), select(s < 0.0, T(-1.0), T(0.0)));
    negated_integral_[j] = negated_integral_[j] + beta_period_[j] * sign;
    return term;
  }
  // v of each surface, in the bracket's units (for tests).
  T integral(int j) const { return -negated_integral_[j]; }

 private:
  T alpha_[4], beta_period_[4];
  T negated_integral_[4] = {T(0.0), T(0.0), T(0.0), T(0.0)};  // -v, from +0.
};

// A smooth saturation in place of sat(x), x = s / b:
//   sigma_eps(x) = (sqrt((x + 1)^2 + eps^2) - sqrt((x - 1)^2 + eps^2)) / 2,
// odd, increasing, |sigma| < 1, infinitely differentiable for eps > 0 (the seed's sat has a
// corner at |x| = 1, where the command's slope jumps from k / b to 0), and
// (|x + 1| - |x - 1|) / 2 = sat(x) at eps = 0. Its slope at 0 is 1 / sqrt(1 + eps^2): the
// linear part of the layer keeps (nearly) the seed's k / b. Neutral (eps = 0): the seed's sat
// up to the rounding of x + 1 and x - 1 (a few 1e-16).
template <typename T>
class SmoothLaw {
 public:
  static constexpr ControllerKind kKind = ControllerKind::kSmooth;
  static constexpr bool kAddsTerm = false;
  SmoothLaw(const Gains* const* gains, const std::array<double, 4>&, double) {
    for (int l = 0; l < kLaneCount<T>; ++l) {
      for (int j = 0; j < 4; ++j) lane(eps2_[j], l) = gains[l]->extra[j] * gains[l]->extra[j];
    }
  }
  void reset() {}
  T switching(int j, const T& s, const T& inverse_b) const {
    using std::sqrt;
    const T x = s * inverse_b;
    const T above = x + 1.0, below = x - 1.0;
    return 0.5 * (sqrt(T(above * above + eps2_[j])) - sqrt(T(below * below + eps2_[j])));
  }
  T weighted(int, LawTerm, const T& value, const T&) const { return value; }
  T added(int, const T&) { return T(0.0); }

 private:
  T eps2_[4];
};

}  // namespace quadtune
