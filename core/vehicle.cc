#include "core/vehicle.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

VehicleParams crazyflie2() {
  return VehicleParams{
      .mass_kg = 0.027,  // CrazyS: body 0.025 + 4 rotors x 0.0005.
      .arm_length_m = 0.046,
      .inertia_xx_kg_m2 = 16.571710e-6,
      .inertia_yy_kg_m2 = 16.571710e-6,
      .inertia_zz_kg_m2 = 29.261652e-6,
      .rotor_inertia_kg_m2 = 12.65625e-8,
      .thrust_coefficient = 1.28192e-8,
      .moment_coefficient_m = 5.964552e-3,
      .min_rotor_speed_rad_s = 0.0,
      .max_rotor_speed_rad_s = 2618.0,
      .gravity_m_s2 = 9.81,
  };
}

namespace {

void require_positive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(
        fmt::format("vehicle parameter {} = {}: must be finite and > 0", field, value));
  }
}

}  // namespace

void validate(const VehicleParams& p) {
  require_positive(p.mass_kg, "mass_kg");
  require_positive(p.arm_length_m, "arm_length_m");
  require_positive(p.inertia_xx_kg_m2, "inertia_xx_kg_m2");
  require_positive(p.inertia_yy_kg_m2, "inertia_yy_kg_m2");
  require_positive(p.inertia_zz_kg_m2, "inertia_zz_kg_m2");
  require_positive(p.rotor_inertia_kg_m2, "rotor_inertia_kg_m2");
  require_positive(p.thrust_coefficient, "thrust_coefficient");
  require_positive(p.moment_coefficient_m, "moment_coefficient_m");
  require_positive(p.max_rotor_speed_rad_s, "max_rotor_speed_rad_s");
  require_positive(p.gravity_m_s2, "gravity_m_s2");
  if (!std::isfinite(p.min_rotor_speed_rad_s) || p.min_rotor_speed_rad_s < 0.0 ||
      p.min_rotor_speed_rad_s >= p.max_rotor_speed_rad_s) {
    throw std::invalid_argument(
        fmt::format("vehicle parameter min_rotor_speed_rad_s = {}: must be finite, >= 0 and below "
                    "max_rotor_speed_rad_s = {}",
                    p.min_rotor_speed_rad_s, p.max_rotor_speed_rad_s));
  }
}

double hover_rotor_speed(const VehicleParams& p) {
  return std::sqrt(p.mass_kg * p.gravity_m_s2 / (4.0 * p.thrust_coefficient));
}

double thrust_to_weight(const VehicleParams& p) {
  return 4.0 * p.thrust_coefficient * p.max_rotor_speed_rad_s * p.max_rotor_speed_rad_s /
         (p.mass_kg * p.gravity_m_s2);
}

double sustainable_tilt_rad(const VehicleParams& p) {
  const double ratio = thrust_to_weight(p);
  return ratio > 1.0 ? std::acos(1.0 / ratio) : 0.0;
}

}  // namespace quadtune
