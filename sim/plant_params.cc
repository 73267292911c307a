#include "sim/plant_params.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/value_checks.h"

namespace quadtune {

void validate(const PlantMismatch& m) {
  require_positive(m.mass_scale, "mass-scale");
  require_positive(m.inertia_scale, "inertia-scale");
  require_positive(m.thrust_coefficient_scale, "thrust-coefficient-scale");
  require_positive(m.moment_coefficient_scale, "moment-coefficient-scale");
  require_positive(m.motor_time_constant_scale, "motor-time-constant-scale");
}

void validate(const CrazySExtras& e) {
  require_positive(e.motor_time_constant_up_s, "motor_time_constant_up_s");
  require_positive(e.motor_time_constant_down_s, "motor_time_constant_down_s");
  require_positive(e.gravity_m_s2, "gravity_m_s2");
  if (!std::isfinite(e.rotor_height_m)) {
    throw std::invalid_argument(
        fmt::format("rotor_height_m = {}: must be finite", e.rotor_height_m));
  }
  if (!std::isfinite(e.rotor_drag_coefficient) || e.rotor_drag_coefficient < 0.0 ||
      !std::isfinite(e.rolling_moment_coefficient) || e.rolling_moment_coefficient < 0.0 ||
      !std::isfinite(e.inflow_drag_coefficient) || e.inflow_drag_coefficient < 0.0) {
    throw std::invalid_argument(
        "rotor drag, rolling moment and inflow drag coefficients must be finite and >= 0");
  }
}

PlantParams perturbed_plant(const VehicleParams& nominal, const CrazySExtras& extras,
                            const PlantMismatch& m) {
  PlantParams p{nominal, extras};
  p.vehicle.mass_kg *= m.mass_scale;
  p.vehicle.inertia_xx_kg_m2 *= m.inertia_scale;
  p.vehicle.inertia_yy_kg_m2 *= m.inertia_scale;
  p.vehicle.inertia_zz_kg_m2 *= m.inertia_scale;
  p.vehicle.thrust_coefficient *= m.thrust_coefficient_scale;
  p.vehicle.moment_coefficient_m *= m.moment_coefficient_scale;
  p.crazys.motor_time_constant_up_s *= m.motor_time_constant_scale;
  p.crazys.motor_time_constant_down_s *= m.motor_time_constant_scale;
  return p;
}

}  // namespace quadtune
