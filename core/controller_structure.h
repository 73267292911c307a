// What stands between the seed's laws and the rotors, beyond the laws themselves: the limits and
// priorities a flight stack puts on the outer loop's tilt command and on the allocation of the
// wrench to the rotors. Every field's default is the seed's controller, so a default structure
// flies today's controller operation for operation.
//
// The seed's controller turns any x/y error into a tilt (up to the asin clamp, 90 deg) and
// clamps each rotor on its own; when the reference is faster than the vehicle can follow, it
// tilts past what the rotors can hold and loses altitude and yaw. Flight stacks bound both:
// - a commanded-tilt limit in the outer loop, applied to the horizontal force as a vector (its
//   direction kept), as PX4's position controller does with MPC_TILTMAX_AIR and the Crazyflie
//   firmware with its position controller's rpLimit;
// - thrust priority: the horizontal force gets only the thrust the rotors have left after the
//   vertical demand (PX4's position controller limits the thrust vector so, altitude first);
// - sequential desaturation of the rotor commands (PX4's ControlAllocationSequentialDesaturation
//   with airmode off): the thrust is lowered, then roll and pitch, and the yaw torque is mixed in
//   last and given up first, instead of clamping each rotor and so distorting all four axes.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace quadtune {

enum class AllocationMode {
  kClamp,       // The seed: each rotor's w^2 clamped to its limits on its own.
  kDesaturate,  // PX4's sequential desaturation, yaw given up first (core/desaturation.h).
};
std::string_view to_string(AllocationMode mode);
// "clamp", "desaturate"; throws std::invalid_argument naming the choices otherwise.
AllocationMode parse_allocation_mode(std::string_view name);

struct ControllerStructure {
  // The most tilt (body z from world z) the outer loop commands, in (0, 90] deg. At 90 deg the
  // tilt is the seed's, bounded only by the asin clamp. Degrees, as gains files hold them, so
  // that a file read back flies the same bits.
  double max_tilt_deg = 90.0;
  // Thrust priority: the commanded tilt is at most acos(T_z / T_avail), where T_z is the vertical
  // thrust the z law asks for and T_avail = max_thrust_fraction x the model's full thrust
  // 4 kF w_max^2, so that the vehicle holds its altitude before it tilts.
  bool thrust_priority = false;
  // The share of the full thrust the thrust priority may spend, in (0, 1]; the rest is left for
  // the attitude laws' differential thrust.
  double max_thrust_fraction = 1.0;
  // With thrust priority, the share of the available thrust kept for the horizontal command
  // however much the vertical asks for, in [0, 1) (PX4's MPC_THR_XY_MARG, 0.3 by default): a
  // vehicle short of thrust gives up some altitude to keep moving. 0: altitude first, always.
  double horizontal_margin = 0.0;
  AllocationMode allocation = AllocationMode::kClamp;
  // The share of the rotors' w^2 range by which the yaw pass of desaturation may raise the top
  // (then paid for in thrust), in [0, 1]: PX4's MINIMUM_YAW_MARGIN is 0.15. 0 gives up yaw
  // entirely before any thrust.
  double yaw_margin = 0.0;
  // Heading protection: with a ramp > 0 (deg), the yaw pass gets the share |psi - psi_d| / ramp
  // of the yaw margin (all of it from the ramp on), so that yaw is given up first while the
  // heading is near its reference and held, at thrust's expense, as it strays. 0: the whole
  // margin always.
  double yaw_margin_ramp_deg = 0.0;
  // Rotor-drag feedforward (1/s, >= 0): the outer loop adds D x the reference velocity to the
  // horizontal acceleration it asks for, the drag per unit mass a vehicle whose rotors drag meets
  // at that velocity (RotorS/CrazyS: each rotor -|w| c_d v_perp, so D = 4 c_d w_hover / m near
  // hover, as in Faessler et al., "Differential flatness of quadrotor dynamics subject to rotor
  // drag", 2018); without it the PD outer loop asks for the tilt that holds a speed against the
  // drag only once the error has grown to ask for it. 0: none (the seed's).
  double drag_feedforward_per_s = 0.0;
  // The frame the outer loop turns its horizontal force into before the tilt: the measured yaw's
  // (the thrust then points where the force asks whatever the heading) or, as the seed does,
  // the reference yaw's (0 on the seed's flights), right only once the yaw is tracked.
  bool measured_heading = false;

  // Whether the outer loop limits its tilt command at all (the seed's does not).
  bool limits_tilt() const { return thrust_priority || max_tilt_deg < 90.0; }
  bool operator==(const ControllerStructure&) const = default;
};

// The seed's structure (the default value) and the flight stack's: a tilt limit of `max_tilt_deg`,
// thrust priority over the full thrust, desaturation without a yaw margin and the measured
// heading.
ControllerStructure seed_structure();
ControllerStructure flight_stack_structure(double max_tilt_deg);

// The most drag feedforward a structure takes (1/s): a velocity time constant of 1 ms, far
// past any rotorcraft's (CrazyS's Crazyflie: 27 /s).
inline constexpr double kMaxDragFeedforwardPerS = 1000.0;

// Throws std::invalid_argument naming the field and what is allowed.
void validate(const ControllerStructure& structure);

// "seed" for the seed's structure, else the fields that differ from it, e.g.
// "tilt-limit 40 deg, thrust priority, desaturate, measured heading".
std::string describe(const ControllerStructure& structure);

}  // namespace quadtune
