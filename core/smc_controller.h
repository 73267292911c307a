// The seed's controller: a PD outer loop that turns x/y errors into desired roll and pitch, and
// four boundary-layer sliding-mode laws, eqs (10)-(13), for z, roll, pitch and yaw.
//
// Each law drives a surface s = e_dot + lambda e to zero. With the model's dynamics cancelled,
// s_dot = -k sat(s / b), so outside the boundary layer s s_dot = -k |s| (the sliding condition,
// eq (9)); inside it the law is the linear s_dot = -(k / b) s, which removes the chattering of a
// pure sign switch. The desired roll and pitch rates and accelerations are zero (seed IV.B), so
// s2 = phi_dot + lambda2 wrap(phi - phi_d) and likewise for pitch; the yaw law flies the
// reference's yaw, s4 = (psi_dot - psi_dot_d) + lambda4 wrap(psi - psi_d), with Iz psi_dd_d in
// its law. The seed's desired yaw is always zero: with a reference whose yaw, rate and
// acceleration are all 0, the yaw law and the outer loop are the seed's operation for operation.
//
// The reaching term is a policy (core/controllers/reaching_laws.h): SeedLaw is eqs (10)-(13) as
// printed; the others are the seed's section VII sigmoid law, super-twisting and a smooth
// saturation, chosen once per rollout as a template argument, never per step.
//
// Omega feedback: eqs (11)-(12) cancel the rotor gyroscopic term Ip Omega with the Omega of the
// rotor speeds this controller commanded last, the only rotor information odometry gives.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "core/controller_structure.h"
#include "core/controllers/reaching_laws.h"
#include "core/desaturation.h"
#include "core/gains.h"
#include "core/lane_math.h"
#include "core/lanes.h"
#include "core/mixer.h"
#include "core/scalar.h"
#include "core/trajectory.h"
#include "core/vehicle.h"

namespace quadtune {

// What the controller sees each period: odometry, world frame, ZYX Euler angles and their rates.
template <typename T>
struct Measurement {
  Vec3<T> position_m;
  Vec3<T> velocity_m_s;
  Vec3<T> euler_rad;         // roll phi, pitch theta, yaw psi.
  Vec3<T> euler_rate_rad_s;  // phi_dot, theta_dot, psi_dot.
  // cos(phi) cos(theta), when the source has it at hand (a plant, from its own trigonometry or
  // rotation matrix); otherwise the controller takes it from euler_rad.
  bool has_tilt_cosine = false;
  T tilt_cosine = T(0.0);
};

template <typename T>
struct ControlOutput {
  Vec4<T> wrench;               // U = (u1 N, u2 N m, u3 N m, u4 N m) the laws asked for.
  Vec4<T> rotor_speed_command;  // Allocated, clamped to [w_min, w_max] (rad/s).
  T roll_desired_rad;
  T pitch_desired_rad;
  // sin^2 of the tilt the desired roll and pitch command (what an optimiser can pin at the
  // asin clamp, 90 deg); the metrics grade it against the commanded-tilt limit.
  T commanded_tilt_sin2;
  Vec4<T> surface;  // s1 (z), s2 (roll), s3 (pitch), s4 (yaw).
  // The wrench asked for needs some rotor at or beyond a limit: its command was clamped, or,
  // with the structure's desaturation, the wrench was cut back to fit.
  MaskOf<T> saturated;
};

// The 14 gains as the laws use them, one set per lane, with 1 / b.
template <typename T>
struct LawGains {
  T kp, kd;
  T k[4], lambda[4], b[4];
  T inverse_b[4];

  // gains[i] for lane i (kLaneCount<T> entries).
  static LawGains gather(const Gains* const* gains) {
    LawGains g;
    for (int i = 0; i < kLaneCount<T>; ++i) {
      const Gains& x = *gains[i];
      lane(g.kp, i) = x.kp;
      lane(g.kd, i) = x.kd;
      for (int j = 0; j < 4; ++j) {
        lane(g.k[j], i) = x.k[j];
        lane(g.lambda[j], i) = x.lambda[j];
        lane(g.b[j], i) = x.b[j];
        lane(g.inverse_b[j], i) = 1.0 / x.b[j];
      }
    }
    return g;
  }
};

// The outer loop's desired horizontal force, world frame in, heading frame of the yaw psi out
// (x forward along the heading, y to its left), in place:
//   F_fwd = cos(psi) Fx + sin(psi) Fy,  F_left = -sin(psi) Fx + cos(psi) Fy.
// The tilt that points u1 along the force is then pitch_d = asin(F_fwd / u1), roll_d =
// asin(-F_left / u1), since the ZYX angles tilt the body in the frame of its yaw. psi is the
// reference's psi_d (Y = double, shared by every lane: one sine and cosine) or the measured
// yaw (Y = T, one per lane).
template <typename Y, typename T>
void rotate_into_heading(const Y& yaw_rad, T& force_x, T& force_y) {
  Y sine, cosine;
  math::sincos(yaw_rad, sine, cosine);
  const T forward = cosine * force_x + sine * force_y;
  const T left = -sine * force_x + cosine * force_y;
  force_x = forward;
  force_y = left;
}

template <typename T, typename Law = SeedLaw<T>>
class SmcController {
 public:
  // `model` is what the controller believes about the vehicle; the plant may differ from it.
  // gains[i] belongs to lane i; the law integrates its state (if any) over `period_s`.
  SmcController(const VehicleParams& model, const Gains* const* gains, double period_s)
      : model_(model),
        gains_(LawGains<T>::gather(gains)),
        allocation_(model),
        structure_(gains[0]->structure),
        law_(gains, law_scales(model), period_s) {
    for (int l = 1; l < kLaneCount<T>; ++l) {
      if (!(gains[l]->structure == structure_)) {
        throw std::logic_error("SmcController: the lanes of a batch must share one structure");
      }
    }
    if (structure_.limits_tilt()) {
      const double sine = std::sin(structure_.max_tilt_deg * kRadPerDeg);
      sin2_max_tilt_ = sine * sine;
      const double full_thrust = 4.0 * model.thrust_coefficient * model.max_rotor_speed_rad_s *
                                 model.max_rotor_speed_rad_s;
      inverse_available_thrust_ = 1.0 / (structure_.max_thrust_fraction * full_thrust);
    }
    if (structure_.allocation == AllocationMode::kDesaturate) {
      desaturation_.emplace(allocation_, model.min_rotor_speed_rad_s * model.min_rotor_speed_rad_s,
                            model.max_rotor_speed_rad_s * model.max_rotor_speed_rad_s,
                            structure_.yaw_margin);
    }
    const double ix = model.inertia_xx_kg_m2, iy = model.inertia_yy_kg_m2,
                 iz = model.inertia_zz_kg_m2;
    const double inertia[3] = {ix, iy, iz};
    for (int i = 0; i < 3; ++i) {
      inertia_k_[i] = inertia[i] * gains_.k[i + 1];
      inertia_lambda_[i] = inertia[i] * gains_.lambda[i + 1];
    }
    coupling_ = {-(iy - iz), -(iz - ix), -(ix - iy)};
    min_tilt_thrust_ = 0.5 * model.mass_kg * model.gravity_m_s2;
  }
  SmcController(const VehicleParams& model, const Gains& gains, double period_s = 1e-3)
      : SmcController(model, broadcast(gains).data(), period_s) {}

  // Forgets the rotor speeds commanded so far (Omega feedback starts from rest) and the law's
  // state.
  void reset() {
    last_differential_speed_ = T(0.0);
    law_.reset();
  }

  ControlOutput<T> update(const Measurement<T>& y, const ReferencePoint& ref) {
    using std::sqrt;
    const VehicleParams& m = model_;
    const LawGains<T>& g = gains_;
    ControlOutput<T> out;

    const T roll = y.euler_rad[0], pitch = y.euler_rad[1], yaw = y.euler_rad[2];
    const T roll_rate = y.euler_rate_rad_s[0], pitch_rate = y.euler_rate_rad_s[1],
            yaw_rate = y.euler_rate_rad_s[2];
    // Whether the reference turns the vehicle: a branch on values every lane shares. Without a
    // yaw reference the seed's expressions are kept as they are, since their zeros are not
    // neutral in IEEE arithmetic (psi_dot - (-0) turns a -0 into +0, 1 Fx + 0 Fy likewise, and
    // 0 * inf is NaN).
    const bool yaw_reference =
        ref.yaw_rad != 0.0 || ref.yaw_rate_rad_s != 0.0 || ref.yaw_acceleration_rad_s2 != 0.0;

    // z law, eq (10): u1 = m / (cos(phi) cos(theta)) [g + z_dd_d - lambda1 e_z_dot - k1 sat(s1)].
    const T e_z = y.position_m[2] - ref.position_m[2];
    const T e_z_dot = y.velocity_m_s[2] - ref.velocity_m_s[2];
    out.surface[0] = e_z_dot + g.lambda[0] * e_z;
    // Guard the division when the vehicle is on its side; the rollout stops long before that.
    const T tilt_cosine = y.has_tilt_cosine ? y.tilt_cosine : T(math::cos(roll) * math::cos(pitch));
    const T safe_tilt_cosine = select(tilt_cosine >= 0.0, max_of(tilt_cosine, T(kMinTiltCosine)),
                                      min_of(tilt_cosine, T(-kMinTiltCosine)));
    const T switch_z = law_.switching(0, out.surface[0], g.inverse_b[0]);
    T bracket_z = (law_.weighted(0, LawTerm::kModel, T(m.gravity_m_s2), switch_z) +
                   law_.weighted(0, LawTerm::kDesired, T(ref.acceleration_m_s2[2]), switch_z)) +
                  law_.weighted(0, LawTerm::kSlope, T(-(g.lambda[0] * e_z_dot)), switch_z);
    bracket_z = bracket_z - g.k[0] * switch_z;
    if constexpr (Law::kAddsTerm) bracket_z = bracket_z + law_.added(0, out.surface[0]);
    const T u1 = (m.mass_kg / safe_tilt_cosine) * bracket_z;

    // Outer loop (IV.B): desired horizontal force, then the tilt that points u1 along it.
    const T e_x = y.position_m[0] - ref.position_m[0];
    const T e_y = y.position_m[1] - ref.position_m[1];
    const T e_x_dot = y.velocity_m_s[0] - ref.velocity_m_s[0];
    const T e_y_dot = y.velocity_m_s[1] - ref.velocity_m_s[1];
    T accel_x = (-g.kp * e_x - g.kd * e_x_dot) + ref.acceleration_m_s2[0];
    T accel_y = (-g.kp * e_y - g.kd * e_y_dot) + ref.acceleration_m_s2[1];
    // The drag the reference velocity meets, asked for before an error asks for it (a branch on
    // the structure, which every lane shares: the seed's bits without it).
    if (structure_.drag_feedforward_per_s != 0.0) {
      accel_x = accel_x + structure_.drag_feedforward_per_s * ref.velocity_m_s[0];
      accel_y = accel_y + structure_.drag_feedforward_per_s * ref.velocity_m_s[1];
    }
    T force_x = m.mass_kg * accel_x;
    T force_y = m.mass_kg * accel_y;
    // From here on along and across the heading: the measured one's (the structure's), or the
    // reference's (the world frame at psi_d = 0).
    if (structure_.measured_heading) {
      rotate_into_heading(yaw, force_x, force_y);
    } else if (yaw_reference) {
      rotate_into_heading(ref.yaw_rad, force_x, force_y);
    }
    // The seed's formula has no answer where the z law asks for no thrust (u1 <= 0, free fall
    // commanded), and near it any micrometre of x/y error saturates asin at +-90 deg (dividing by
    // a tiny guard did exactly that). Below half the model's weight in thrust the tilt is
    // computed as if u1 were half the weight: continuous in u1, bounded by the force asked for,
    // the seed's law wherever the vehicle is flying (u1 stays near the weight: it never falls
    // below 0.95 m g on the default flight).
    const T inverse_u1 = 1.0 / max_of(u1, T(min_tilt_thrust_));
    if (structure_.limits_tilt()) limit_tilt(force_x, force_y, inverse_u1, bracket_z);
    const T sin_pitch_desired = clamp(T(force_x * inverse_u1), -1.0, 1.0);
    const T sin_roll_desired = clamp(T(-force_y * inverse_u1), -1.0, 1.0);
    out.pitch_desired_rad = math::asin(sin_pitch_desired);
    out.roll_desired_rad = math::asin(sin_roll_desired);
    // sin^2 of the commanded tilt (body z from world z at the desired roll and pitch):
    // 1 - cos^2(phi_d) cos^2(theta_d), from the sines at hand.
    const T sin2_roll = sin_roll_desired * sin_roll_desired;
    const T sin2_pitch = sin_pitch_desired * sin_pitch_desired;
    out.commanded_tilt_sin2 = (sin2_roll + sin2_pitch) - sin2_roll * sin2_pitch;

    // Attitude laws, eqs (11)-(13) in the expanded form of the appendix, eqs (14), (16), (18);
    // (16)'s sign of the Ip term is a typo, eq (12) (and eq (5) it must cancel) have it right.
    const double ip = m.rotor_inertia_kg_m2;
    const T omega = last_differential_speed_;
    out.surface[1] = roll_rate + g.lambda[1] * wrap_angle(T(roll - out.roll_desired_rad));
    out.surface[2] = pitch_rate + g.lambda[2] * wrap_angle(T(pitch - out.pitch_desired_rad));
    // The yaw errors; without a yaw reference the seed's psi and psi_dot themselves.
    T yaw_error = yaw, yaw_rate_error = yaw_rate;
    if (yaw_reference) {
      yaw_error = yaw - ref.yaw_rad;
      yaw_rate_error = yaw_rate - ref.yaw_rate_rad_s;
    }
    out.surface[3] = yaw_rate_error + g.lambda[3] * wrap_angle(yaw_error);
    // (x - y is x + (-y) in IEEE arithmetic, so the signed terms below are the seed's bits.)
    const T model_terms[3] = {coupling_[0] * pitch_rate * yaw_rate + ip * omega * pitch_rate,
                              coupling_[1] * roll_rate * yaw_rate - ip * omega * roll_rate,
                              coupling_[2] * roll_rate * pitch_rate};
    const T rate_errors[3] = {roll_rate, pitch_rate, yaw_rate_error};
    T u_attitude[3];
    for (int i = 0; i < 3; ++i) {
      const int j = i + 1;
      const T switch_j = law_.switching(j, out.surface[j], g.inverse_b[j]);
      T u = law_.weighted(j, LawTerm::kModel, model_terms[i], switch_j);
      // The yaw law's desired acceleration, Iz psi_dd_d, as the z law's z_dd_d: after the model
      // term, before the slope.
      if (i == 2 && yaw_reference) {
        u = u + law_.weighted(j, LawTerm::kDesired,
                              T(m.inertia_zz_kg_m2 * ref.yaw_acceleration_rad_s2), switch_j);
      }
      u = u +
          law_.weighted(j, LawTerm::kSlope, T(-(inertia_lambda_[i] * rate_errors[i])), switch_j);
      u = u - inertia_k_[i] * switch_j;
      if constexpr (Law::kAddsTerm) u = u + law_.added(j, out.surface[j]);
      u_attitude[i] = u;
    }
    const T u2 = u_attitude[0], u3 = u_attitude[1], u4 = u_attitude[2];
    // Allocation, then the rotor clamp: a negative w^2 becomes 0, w is capped at w_max. (From
    // the local wrench, not out.wrench: reading back the output just written stalled on
    // store-to-load forwarding.)
    const Vec4<T> wrench(u1, u2, u3, u4);
    const Vec4<T> squared = allocation_.squared_speeds(wrench);
    MaskOf<T> saturated = uniform_mask<T>(false);
    Vec4<T> unclamped;
    for (int i = 0; i < 4; ++i) {
      unclamped[i] = sqrt(max_of(squared[i], T(0.0)));
      saturated = saturated || unclamped[i] <= m.min_rotor_speed_rad_s ||
                  unclamped[i] >= m.max_rotor_speed_rad_s;
    }
    // Where the wrench is out of the rotors' reach, the desaturated speeds instead (still
    // clamped below: what the passes leave outside the limits).
    if (desaturation_ && any(saturated)) {
      const Vec4<T> desaturated =
          structure_.yaw_margin_ramp_deg > 0.0
              ? desaturation_->squared_speeds(wrench, yaw_margin_share(yaw, ref.yaw_rad))
              : desaturation_->squared_speeds(wrench);
      for (int i = 0; i < 4; ++i) {
        unclamped[i] = select(saturated, T(sqrt(max_of(desaturated[i], T(0.0)))), unclamped[i]);
      }
    }
    for (int i = 0; i < 4; ++i) {
      out.rotor_speed_command[i] =
          clamp(unclamped[i], m.min_rotor_speed_rad_s, m.max_rotor_speed_rad_s);
    }
    out.saturated = saturated;
    out.wrench = wrench;
    last_differential_speed_ = differential_rotor_speed(out.rotor_speed_command);
    return out;
  }

  const VehicleParams& model() const { return model_; }
  const Law& law() const { return law_; }
  const ControllerStructure& structure() const { return structure_; }

 private:
  static constexpr double kMinTiltCosine = 1e-6;
  static constexpr double kRadPerDeg = 0.017453292519943295;

  // The share of the yaw margin the heading error earns (ControllerStructure::
  // yaw_margin_ramp_deg): |wrap(psi - psi_d)| / ramp, at most 1.
  T yaw_margin_share(const T& yaw, double yaw_reference) const {
    using std::abs;
    const T error = abs(wrap_angle(T(yaw - yaw_reference)));
    return min_of(T(error * (1.0 / (structure_.yaw_margin_ramp_deg * kRadPerDeg))), T(1.0));
  }

  // The structure's tilt limit on the horizontal force (fx, fy) the outer loop asks for: the
  // force is scaled, its direction kept, so that sin^2 of the tilt it asks for, to first order
  // (fx^2 + fy^2) / u1^2, which bounds the commanded tilt's 1 - cos^2(phi_d) cos^2(theta_d), is
  // at most sin^2 of the allowed tilt: the structure's max_tilt_deg and, with thrust priority,
  // acos(T_z / T_avail), the tilt at which the thrust available still holds the vertical thrust
  // T_z = m [bracket of the z law] (no tilt at all when T_z >= T_avail), unless the structure
  // keeps a horizontal margin: then T_z counts for at most sqrt(T_avail^2 - h^2), h =
  // min(|F_h|, margin T_avail), so that a vehicle short of thrust still moves (PX4's
  // MPC_THR_XY_MARG), giving up some altitude for it.
  void limit_tilt(T& force_x, T& force_y, const T& inverse_u1, const T& bracket_z) const {
    using std::sqrt;
    T allowed = T(sin2_max_tilt_);
    const T horizontal2 = force_x * force_x + force_y * force_y;
    if (structure_.thrust_priority) {
      const T ratio = max_of(T((model_.mass_kg * bracket_z) * inverse_available_thrust_), T(0.0));
      T vertical2 = ratio * ratio;  // (T_z / T_avail)^2.
      if (structure_.horizontal_margin > 0.0) {
        // The vertical share is capped so that min(|F_h|, margin T_avail) stays horizontal.
        const T kept2 =
            min_of(T(horizontal2 * (inverse_available_thrust_ * inverse_available_thrust_)),
                   T(structure_.horizontal_margin * structure_.horizontal_margin));
        vertical2 = min_of(vertical2, T(1.0 - kept2));
      }
      allowed = min_of(allowed, max_of(T(1.0 - vertical2), T(0.0)));
    }
    const T asked = horizontal2 * (inverse_u1 * inverse_u1);
    const MaskOf<T> over = asked > allowed;
    if (!any(over)) return;
    const T scale = select(over, T(sqrt(allowed / asked)), T(1.0));
    force_x = force_x * scale;
    force_y = force_y * scale;
  }

  static std::array<const Gains*, kLaneCount<T>> broadcast(const Gains& gains) {
    std::array<const Gains*, kLaneCount<T>> each;
    each.fill(&gains);
    return each;
  }
  // What each law's bracket is multiplied by: 1 for z (the mass is applied outside it), the
  // inertia for the attitude laws, whose products carry it.
  static std::array<double, 4> law_scales(const VehicleParams& m) {
    return {1.0, m.inertia_xx_kg_m2, m.inertia_yy_kg_m2, m.inertia_zz_kg_m2};
  }

  VehicleParams model_;
  LawGains<T> gains_;
  Allocation allocation_;
  ControllerStructure structure_;             // The same in every lane.
  double sin2_max_tilt_ = 1.0;                // sin^2 of structure_.max_tilt_deg.
  double inverse_available_thrust_ = 0.0;     // 1 / (max_thrust_fraction 4 kF w_max^2) (1/N).
  std::optional<Desaturation> desaturation_;  // With AllocationMode::kDesaturate.
  // Products of the model's constants and the gains, once: I k and I lambda of the attitude laws
  // (Ix, Iy, Iz with k2..k4, lambda2..lambda4) and the coupling -(Iy - Iz), -(Iz - Ix), -(Ix - Iy).
  T inertia_k_[3], inertia_lambda_[3];
  std::array<double, 3> coupling_;
  double min_tilt_thrust_;  // The least u1 the outer loop divides by: half the weight (N).
  T last_differential_speed_ = T(0.0);
  Law law_;
};

}  // namespace quadtune
