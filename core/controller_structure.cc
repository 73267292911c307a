#include "core/controller_structure.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

namespace {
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

ControllerStructure flight_stack_structure(double max_tilt_deg) {
  ControllerStructure s;
  s.max_tilt_deg = max_tilt_deg;
  s.thrust_priority = true;
  s.allocation = AllocationMode::kDesaturate;
  s.measured_heading = true;
  return s;
}

void validate(const ControllerStructure& s) {
  if (!(s.max_tilt_deg > 0.0 && s.max_tilt_deg <= 90.0)) {
    throw std::invalid_argument(
        fmt::format("tilt-limit = {} deg: must be in (0, 90] deg", s.max_tilt_deg));
  }
  if (!(s.max_thrust_fraction > 0.0 && s.max_thrust_fraction <= 1.0)) {
    throw std::invalid_argument(
        fmt::format("thrust-budget = {}: must be in (0, 1]", s.max_thrust_fraction));
  }
  if (!(s.horizontal_margin >= 0.0 && s.horizontal_margin < 1.0)) {
    throw std::invalid_argument(
        fmt::format("horizontal-margin = {}: must be in [0, 1)", s.horizontal_margin));
  }
  if (!(s.yaw_margin >= 0.0 && s.yaw_margin <= 1.0)) {
    throw std::invalid_argument(fmt::format("yaw-margin = {}: must be in [0, 1]", s.yaw_margin));
  }
  if (!(s.yaw_margin_ramp_deg >= 0.0 && s.yaw_margin_ramp_deg <= 180.0)) {
    throw std::invalid_argument(
        fmt::format("yaw-margin-ramp = {} deg: must be in [0, 180] deg", s.yaw_margin_ramp_deg));
  }
  if (!(s.drag_feedforward_per_s >= 0.0 && s.drag_feedforward_per_s <= kMaxDragFeedforwardPerS)) {
    throw std::invalid_argument(fmt::format("drag-feedforward = {} /s: must be in [0, {:g}] /s",
                                            s.drag_feedforward_per_s, kMaxDragFeedforwardPerS));
  }
}

std::string describe(const ControllerStructure& s) {
  if (s == seed_structure()) return "seed";
  std::string out;
  const auto add = [&out](const std::string& part) { out += (out.empty() ? "" : ", ") + part; };
  if (s.max_tilt_deg < 90.0) add(fmt::format("tilt-limit {:g} deg", s.max_tilt_deg));
  if (s.thrust_priority) {
    add(s.max_thrust_fraction < 1.0
            ? fmt::format("thrust priority within {:g} of full thrust", s.max_thrust_fraction)
            : std::string("thrust priority"));
    if (s.horizontal_margin > 0.0) {
      out += fmt::format(" keeping {:g} for the horizontal", s.horizontal_margin);
    }
  }
  if (s.allocation != AllocationMode::kClamp) {
    std::string margin;
    if (s.yaw_margin > 0.0) {
      margin = s.yaw_margin_ramp_deg > 0.0 ? fmt::format(" (yaw margin {:g} from {:g} deg)",
                                                         s.yaw_margin, s.yaw_margin_ramp_deg)
                                           : fmt::format(" (yaw margin {:g})", s.yaw_margin);
    }
    add(std::string(to_string(s.allocation)) + margin);
  }
  if (s.drag_feedforward_per_s > 0.0) {
    add(fmt::format("drag feedforward {:g} /s", s.drag_feedforward_per_s));
  }
  if (s.measured_heading) add("measured heading");
  return out;
}

}  // namespace quadtune
