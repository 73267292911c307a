#include "core/controller_structure.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

namespace {
constexpr double kHalfPi = 1.5707963267948966;
constexpr double kDegPerRad = 57.29577951308232;
}  // namespace

std::string_view to_string(AllocationMode mode) {
  return mode == AllocationMode::kClamp ? "clamp" : "desaturate";
}

AllocationMode parse_allocation_mode(std::string_view name) {
  if (name == "clamp") return AllocationMode::kClamp;
  if (name == "desaturate") return AllocationMode::kDesaturate;
  throw std::invalid_argument(
      fmt::format("unknown allocation '{}': choose clamp (each rotor on its own, the seed's) or "
                  "desaturate (sequential desaturation, yaw given up first)",
                  name));
}

ControllerStructure seed_structure() { return {}; }

ControllerStructure flight_stack_structure(double max_tilt_rad) {
  ControllerStructure s;
  s.max_tilt_rad = max_tilt_rad;
  s.thrust_priority = true;
  s.allocation = AllocationMode::kDesaturate;
  s.measured_heading = true;
  return s;
}

void validate(const ControllerStructure& s) {
  if (!(s.max_tilt_rad > 0.0 && s.max_tilt_rad <= kHalfPi)) {
    throw std::invalid_argument(
        fmt::format("tilt-limit = {} deg: must be in (0, 90] deg", s.max_tilt_rad * kDegPerRad));
  }
  if (!(s.max_thrust_fraction > 0.0 && s.max_thrust_fraction <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("thrust-budget = {}: must be in (0, 1]", s.max_thrust_fraction));
  }
  if (!(s.yaw_margin >= 0.0 && s.yaw_margin <= 1.0)) {
    throw std::invalid_argument(fmt::format("yaw-margin = {}: must be in [0, 1]", s.yaw_margin));
  }
}

std::string describe(const ControllerStructure& s) {
  if (s == seed_structure()) return "seed";
  std::string out;
  const auto add = [&out](const std::string& part) { out += (out.empty() ? "" : ", ") + part; };
  if (s.max_tilt_rad < kHalfPi)
    add(fmt::format("tilt-limit {:g} deg", s.max_tilt_rad * kDegPerRad));
  if (s.thrust_priority) {
    add(s.max_thrust_fraction < 1.0
            ? fmt::format("thrust priority within {:g} of full thrust", s.max_thrust_fraction)
            : std::string("thrust priority"));
  }
  if (s.allocation != AllocationMode::kClamp) {
    add(s.yaw_margin > 0.0
            ? fmt::format("{} (yaw margin {:g})", to_string(s.allocation), s.yaw_margin)
            : std::string(to_string(s.allocation)));
  }
  if (s.measured_heading) add("measured heading");
  return out;
}

}  // namespace quadtune
