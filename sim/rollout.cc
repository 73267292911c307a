#include "sim/rollout.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

#include "core/lanes.h"
#include "core/value_checks.h"
#include "sim/flight_loop.h"

namespace quadtune {

std::string_view to_string(PlantKind kind) {
  return kind == PlantKind::kDesign ? "design" : "crazys";
}

std::string_view to_string(RolloutStatus status) {
  switch (status) {
    case RolloutStatus::kOk:
      return "ok";
    case RolloutStatus::kDiverged:
      return "diverged";
    case RolloutStatus::kNonFinite:
      return "non_finite";
  }
  return "unknown";
}

std::string_view to_string(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNone:
      return "none";
    case FailureReason::kPositionError:
      return "position_error";
    case FailureReason::kTilt:
      return "tilt";
    case FailureReason::kGroundImpact:
      return "ground_impact";
    case FailureReason::kLanded:
      return "landed";
    case FailureReason::kRotorRunaway:
      return "rotor_runaway";
    case FailureReason::kNonFinite:
      return "non_finite";
  }
  return "unknown";
}

std::string describe(const RolloutResult& r, const FailureLimits& limits) {
  constexpr double kDegPerRad = 57.29577951308232;
  const double t = r.failure_time_s;
  switch (r.reason) {
    case FailureReason::kNone:
      return fmt::format("flew the whole {:.3g} s", r.flight_duration_s);
    case FailureReason::kPositionError:
      return fmt::format(
          "diverged at t = {:.3f} s: position error {:.3g} m over the {:.3g} m limit", t,
          r.failure_value, limits.max_position_error_m);
    case FailureReason::kTilt:
      return fmt::format("diverged at t = {:.3f} s: tilt {:.1f} deg over the {:.1f} deg limit", t,
                         r.failure_value * kDegPerRad, limits.max_tilt_rad * kDegPerRad);
    case FailureReason::kGroundImpact:
      return fmt::format("crashed at t = {:.3f} s: hit the ground at {:.3g} m/s (limit {:.3g} m/s)",
                         t, r.failure_value, limits.max_impact_speed_m_s);
    case FailureReason::kLanded:
      return fmt::format(
          "landed at t = {:.3f} s: touched down with the reference {:.3g} m up (limit {:.3g} m)", t,
          r.failure_value, limits.max_touchdown_height_m);
    case FailureReason::kRotorRunaway:
      return fmt::format("diverged at t = {:.3f} s: all rotor commands at a limit for {:.3g} s", t,
                         r.failure_value);
    case FailureReason::kNonFinite:
      return fmt::format("stopped at t = {:.3f} s: the state became non-finite", t);
  }
  return "unknown";
}

void validate(const SimulationOptions& o) {
  const auto positive = require_positive;
  positive(o.plant_step_s, "plant-step");
  positive(o.control_rate_hz, "control-rate");
  if (!std::isfinite(o.hold_s) || o.hold_s < 0.0) {
    throw std::invalid_argument(fmt::format("hold = {}: must be finite and >= 0", o.hold_s));
  }
  const double period = 1.0 / o.control_rate_hz;
  if (o.plant_step_s > period * (1.0 + 1e-12)) {
    throw std::invalid_argument(fmt::format(
        "plant-step = {} s is longer than the control period 1/control-rate = {} s; the plant "
        "step must be at most the control period",
        o.plant_step_s, period));
  }
  const double ratio = period / o.plant_step_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    throw std::invalid_argument(fmt::format(
        "plant-step = {} s does not divide the control period {} s into whole steps ({} steps); "
        "choose a control rate and plant step with an integer ratio",
        o.plant_step_s, period, ratio));
  }
  if (!(o.max_commanded_tilt_rad > 0.0 && o.max_commanded_tilt_rad <= M_PI / 2)) {
    throw std::invalid_argument(fmt::format("max-commanded-tilt = {} deg: must be in (0, 90] deg",
                                            o.max_commanded_tilt_rad * 180 / M_PI));
  }
  if (!(o.max_commanded_tilt_peak_rad >= o.max_commanded_tilt_rad &&
        o.max_commanded_tilt_peak_rad <= M_PI / 2)) {
    throw std::invalid_argument(fmt::format(
        "max-commanded-tilt-peak = {} deg: must be in [max-commanded-tilt, 90] = [{}, 90] deg",
        o.max_commanded_tilt_peak_rad * 180 / M_PI, o.max_commanded_tilt_rad * 180 / M_PI));
  }
  if (!(o.max_heading_error_rad > 0.0 && o.max_heading_error_rad <= M_PI)) {
    throw std::invalid_argument(fmt::format("max-heading-error = {} deg: must be in (0, 180] deg",
                                            o.max_heading_error_rad * 180 / M_PI));
  }
  positive(o.limits.max_position_error_m, "max-position-error");
  positive(o.limits.max_tilt_rad, "max-tilt");
  positive(o.limits.max_impact_speed_m_s, "max-impact-speed");
  positive(o.limits.max_touchdown_height_m, "max-touchdown-height");
  positive(o.limits.max_all_rotors_at_limit_s, "max-runaway-time");
}

namespace {

// The one place a rollout's plant and controller become template arguments.
template <typename T>
void fly_dispatch(const RolloutInputs* const* inputs, RolloutResult* results, TraceSink* trace) {
  bool noisy = false;  // Some lane has odometry noise (detail::fly_lanes's kNoisy).
  for (int l = 0; l < kLaneCount<T>; ++l) {
    noisy = noisy || inputs[l]->scenario.disturbances.noise.any();
  }
  const auto fly_plant = [&]<template <typename> class Law>() {
    if (inputs[0]->scenario.plant == PlantKind::kDesign) {
      if (noisy) return detail::fly_lanes<T, DesignFlight, Law, true>(inputs, results, trace);
      return detail::fly_lanes<T, DesignFlight, Law, false>(inputs, results, trace);
    }
    if (noisy) return detail::fly_lanes<T, CrazySFlight, Law, true>(inputs, results, trace);
    return detail::fly_lanes<T, CrazySFlight, Law, false>(inputs, results, trace);
  };
  switch (inputs[0]->gains.controller) {
    case ControllerKind::kSeed:
      return fly_plant.template operator()<SeedLaw>();
    case ControllerKind::kSigmoid:
      return fly_plant.template operator()<SigmoidLaw>();
    case ControllerKind::kSuperTwisting:
      return fly_plant.template operator()<SuperTwistingLaw>();
    case ControllerKind::kSmooth:
      return fly_plant.template operator()<SmoothLaw>();
  }
}

}  // namespace

RolloutResult fly(const RolloutInputs& in, TraceSink* trace) {
  const RolloutInputs* lane_inputs[1] = {&in};
  RolloutResult result;
  fly_dispatch<double>(lane_inputs, &result, trace);
  return result;
}

namespace {

// Lanes share everything but gains (law and structure aside) and scenario (plant kind aside).
// The structs compared bytewise hold doubles only, so equal bytes mean equal values.
template <typename T>
bool same_bytes(const T& a, const T& b) {
  static_assert(std::is_trivially_copyable_v<T> && sizeof(T) % sizeof(double) == 0);
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

bool can_share_lanes(const RolloutInputs& a, const RolloutInputs& b) {
  return a.scenario.plant == b.scenario.plant && a.gains.controller == b.gains.controller &&
         a.gains.structure == b.gains.structure && same_bytes(a.model, b.model) &&
         same_bytes(a.plant_preset(), b.plant_preset()) && same_bytes(a.options, b.options) &&
         same_bytes(a.crazys, b.crazys) && same_waypoints(a.trajectory, b.trajectory);
}

// n <= W flights in W lanes, the short group padded with copies of its last flight (their
// results are dropped).
template <std::size_t W>
void fly_group(const RolloutInputs* const* inputs, std::size_t n, RolloutResult* results) {
  const RolloutInputs* lane_inputs[W];
  RolloutResult lane_results[W];
  for (std::size_t l = 0; l < W; ++l) lane_inputs[l] = inputs[std::min(l, n - 1)];
  fly_dispatch<Lanes<W>>(lane_inputs, lane_results, nullptr);
  for (std::size_t l = 0; l < n; ++l) results[l] = lane_results[l];
}

}  // namespace

std::size_t batch_width() { return kBatchWidth; }

void fly_batch(const RolloutInputs* const* inputs, std::size_t count, RolloutResult* results) {
  std::size_t i = 0;
  while (i < count) {
    // The longest run of flights that can share lanes, up to one batch.
    std::size_t n = 1;
    while (i + n < count && n < kBatchWidth && can_share_lanes(*inputs[i], *inputs[i + n])) ++n;
    if (n == 1) {
      results[i] = fly(*inputs[i]);
    } else if (n <= kNarrowBatchWidth) {
      fly_group<kNarrowBatchWidth>(inputs + i, n, results + i);
    } else {
      fly_group<kBatchWidth>(inputs + i, n, results + i);
    }
    i += n;
  }
}

}  // namespace quadtune
