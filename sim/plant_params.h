// Parameters of a simulated plant: the vehicle as it really is (which may differ from the
// controller's model) plus what only the CrazyS plant has.
#pragma once

#include "core/lanes.h"
#include "core/vehicle.h"

namespace quadtune {

// CrazyS / RotorS (gazebo_motor_model.cpp, crazyflie2.xacro) values on the reference sheet. Per
// rotor, v_perp is its air-relative velocity with the component along its axis removed and v_z
// that component. The inflow drag k_z (thrust falling with the rotor's climb speed) is RotorPy's
// (rotorpy/vehicles/multirotor.py); CrazyS has none, so 0 here.
struct CrazySExtras {
  double rotor_height_m = 0.024;               // Rotor plane above the centre of mass, h (m).
  double motor_time_constant_up_s = 0.0125;    // First-order motor lag while speeding up (s).
  double motor_time_constant_down_s = 0.025;   // ... and while slowing down (s).
  double rotor_drag_coefficient = 8.06428e-5;  // c_d: F = -|w| c_d v_perp (N s^2 / m).
  double rolling_moment_coefficient = 1e-6;    // c_r: M = -|w| c_r v_perp (N s^2).
  double inflow_drag_coefficient = 0.0;        // k_z: F_z = -|w| k_z v_z (N s^2 / m = kg/rad).
  double gravity_m_s2 = 9.8;                   // Gazebo's world (the controller assumes 9.81).
};

// Multiplicative mismatch of the plant against the controller's model; 1 is no mismatch.
struct PlantMismatch {
  double mass_scale = 1.0;
  double inertia_scale = 1.0;  // All three principal moments.
  double thrust_coefficient_scale = 1.0;
  double moment_coefficient_scale = 1.0;
  double motor_time_constant_scale = 1.0;  // Both time constants (CrazyS plant only).
};

struct PlantParams {
  VehicleParams vehicle;
  CrazySExtras crazys;
};

// The constants a batch's lanes may hold different values of: those a mismatch scales. The
// rest (geometry, rotor inertia and limits, gravity, drag coefficients) is shared.
template <typename T>
struct LaneConstants {
  T mass_kg, inertia_xx_kg_m2, inertia_yy_kg_m2, inertia_zz_kg_m2;
  T thrust_coefficient, moment_coefficient_m;
  T motor_time_constant_up_s, motor_time_constant_down_s;

  // lanes[i] for lane i (kLaneCount<T> entries).
  static LaneConstants gather(const PlantParams* const* lanes) {
    LaneConstants c;
    for (int i = 0; i < kLaneCount<T>; ++i) {
      const PlantParams& p = *lanes[i];
      lane(c.mass_kg, i) = p.vehicle.mass_kg;
      lane(c.inertia_xx_kg_m2, i) = p.vehicle.inertia_xx_kg_m2;
      lane(c.inertia_yy_kg_m2, i) = p.vehicle.inertia_yy_kg_m2;
      lane(c.inertia_zz_kg_m2, i) = p.vehicle.inertia_zz_kg_m2;
      lane(c.thrust_coefficient, i) = p.vehicle.thrust_coefficient;
      lane(c.moment_coefficient_m, i) = p.vehicle.moment_coefficient_m;
      lane(c.motor_time_constant_up_s, i) = p.crazys.motor_time_constant_up_s;
      lane(c.motor_time_constant_down_s, i) = p.crazys.motor_time_constant_down_s;
    }
    return c;
  }
  static LaneConstants of(const PlantParams& p) {
    const PlantParams* each[kLaneCount<T>];
    for (auto& e : each) e = &p;
    return gather(each);
  }
};

// The preset, scaled by the mismatch. Never modifies the preset: it returns a perturbed copy.
PlantParams perturbed_plant(const VehicleParams& nominal, const CrazySExtras& extras,
                            const PlantMismatch& mismatch);

// Throws std::invalid_argument naming the field unless every scale is finite and > 0.
void validate(const PlantMismatch& mismatch);
void validate(const CrazySExtras& extras);

}  // namespace quadtune
