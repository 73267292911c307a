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
// The desired term enters the z law (z_dd_d) and, with a yaw reference, the yaw law (Iz psi_dd_d);
// the roll and pitch references have no angular acceleration.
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
// - S_g(a) = 1 + c (2 - |c|), c = clamp(a / 2, -1, 1): 1 at a = 0 with slope 1 there, 0 for
//   a <= -2, 2 for a >= 2, increasing and C1 between (a logistic's shape, two quadratic arcs).
//   Piecewise polynomial rather than logistic (an exponential) or algebraic (1 + a / sqrt(1 +
//   a^2), a square root and a division): nine sigmoids a control period at the cost of a few
//   multiplications keep the law within 10 % of the seed's rollout speed (README).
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
        // No gains for the attitude laws' desired term (the yaw law's Iz psi_dd_d): neutral,
        // S_g(0) = 1, so it enters as the seed's law would take it.
        set(l, j, LawTerm::kDesired, 0.0, 0.0, scale[j]);
      }
    }
  }
  void reset() {}
  T switching(int, const T& s, const T& inverse_b) const {
    return boundary_layer_sat(s, inverse_b);
  }
  T weighted(int j, LawTerm term, const T& value, const T& w) const {
    using std::abs;
    const int n = static_cast<int>(term);
    // a / 2 = (p / 2 - value t / 2) w, the halves stored: the same bits as 0.5 * a.
    const T c = clamp(T((half_p_[j][n] - value * half_t_[j][n]) * w), -1.0, 1.0);
    return value * (1.0 + c * (2.0 - abs(c)));
  }
  T added(int, const T&) { return T(0.0); }

 private:
  void set(int l, int j, LawTerm term, double t, double p, double scale) {
    lane(half_t_[j][static_cast<int>(term)], l) = 0.5 * (t / scale);
    lane(half_p_[j][static_cast<int>(term)], l) = 0.5 * p;
  }
  T half_t_[4][3], half_p_[4][3];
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

// A smooth saturation in place of sat(x), x = s / b: the seed's sat with its corners at |x| = 1
// rounded by a quadratic arc over |x| in [1 - eps, 1 + eps] (0 < eps <= 1),
//   sigma_eps(x) = sign(x) * (|x|                              where |x| <= 1 - eps,
//                             1 - (1 + eps - |x|)^2 / (4 eps)  where 1 - eps < |x| < 1 + eps,
//                             1                                where |x| >= 1 + eps),
// odd, increasing, |sigma| <= 1, continuously differentiable (the arc meets the line with
// slope 1 and the ceiling with slope 0; the seed's sat has a corner at |x| = 1, where the
// command's slope jumps from k / b to 0), at most eps / 4 from sat(x) (at |x| = 1). Inside
// the layer it is the seed's linear law, slope 1, so k / b keeps its meaning. Piecewise
// polynomial, not a square-root or tanh blend: four laws a control period at the cost of a few
// multiplications. Neutral (eps = 0): the arc is empty and sigma is sat, bit for bit (|x| or 1
// with x's sign is what clamp gives).
template <typename T>
class SmoothLaw {
 public:
  static constexpr ControllerKind kKind = ControllerKind::kSmooth;
  static constexpr bool kAddsTerm = false;
  SmoothLaw(const Gains* const* gains, const std::array<double, 4>&, double) {
    for (int l = 0; l < kLaneCount<T>; ++l) {
      for (int j = 0; j < 4; ++j) {
        const double eps = gains[l]->extra[j];
        lane(line_end_[j], l) = 1.0 - eps;
        lane(arc_end_[j], l) = 1.0 + eps;
        lane(inverse_4eps_[j], l) = eps > 0.0 ? 1.0 / (4.0 * eps) : 0.0;  // The arc is empty.
      }
    }
  }
  void reset() {}
  T switching(int j, const T& s, const T& inverse_b) const {
    using std::abs;
    using std::copysign;
    const T x = s * inverse_b;
    const T a = abs(x);
    // Past the line's end a >= 1 - eps, so 0 <= u <= 2 eps on the arc and u = 0 beyond it.
    const T u = max_of(T(arc_end_[j] - a), T(0.0));
    const T magnitude = select(a < line_end_[j], a, T(1.0 - u * u * inverse_4eps_[j]));
    return copysign(magnitude, x);
  }
  T weighted(int, LawTerm, const T& value, const T&) const { return value; }
  T added(int, const T&) { return T(0.0); }

 private:
  T line_end_[4], arc_end_[4], inverse_4eps_[4];  // 1 - eps, 1 + eps, 1 / (4 eps).
};

}  // namespace quadtune
