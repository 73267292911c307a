// The Crazyflie 2.0: the physical constants the controller's model and both plants share.
//
// Source: the course handout used by every public implementation of the seed paper, whose values
// are those of the CrazyS model (crazyflie2.xacro, Giernacki et al. 2017). See
// shared/reference/crazyflie.md for the table this preset reproduces.
#pragma once

#include <string>

namespace quadtune {

struct VehicleParams {
  double mass_kg;           // Total mass, body plus four rotors (kg).
  double arm_length_m;      // Centre of mass to each rotor axis, l (m).
  double inertia_xx_kg_m2;  // Principal moments of inertia about the body axes (kg m^2).
  double inertia_yy_kg_m2;
  double inertia_zz_kg_m2;
  double rotor_inertia_kg_m2;    // One rotor about its spin axis, Ip (kg m^2).
  double thrust_coefficient;     // kF: rotor thrust = kF w^2 (N s^2).
  double moment_coefficient_m;   // kM: rotor yaw torque = kM kF w^2 (m).
  double min_rotor_speed_rad_s;  // Rotor speed limits; the clamp and "saturated" use them.
  double max_rotor_speed_rad_s;
  double gravity_m_s2;  // Gravity of the design model; the controller assumes it.
};

// The preset: mass 0.027 kg, l = 0.046 m, kF = 1.28192e-8, kM = 5.964552e-3, w in [0, 2618].
VehicleParams crazyflie2();

// Throws std::invalid_argument naming the first field that is not finite and positive (or, for
// the speed limits, not 0 <= min < max).
void validate(const VehicleParams& params);

// sqrt(m g / (4 kF)): the speed at which four rotors carry the weight.
double hover_rotor_speed(const VehicleParams& params);

// 4 kF w_max^2 / (m g): full thrust over the weight.
double thrust_to_weight(const VehicleParams& params);

// acos(1 / thrust_to_weight): the largest tilt at which full thrust still holds the weight up,
// with nothing left for the attitude; 0 for a vehicle whose full thrust cannot lift it. The
// commanded-tilt constraint and the flight stack's tilt limit derive from it.
double sustainable_tilt_rad(const VehicleParams& params);

}  // namespace quadtune
