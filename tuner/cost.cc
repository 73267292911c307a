#include "tuner/cost.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "core/value_checks.h"

namespace quadtune {

namespace {

// A metric over its scale: finite, non-negative, at most the cap; a NaN from a broken flight
// counts as the worst.
double capped(double value) {
  if (!(value >= 0.0)) return value < 0.0 ? 0.0 : kTermCap;
  return std::min(value, kTermCap);
}

}  // namespace

void validate(const CostWeights& w) {
  auto weight = [](double v, const char* name) {
    if (!std::isfinite(v) || v < 0.0) {
      throw std::invalid_argument(fmt::format("{} = {}: must be finite and >= 0", name, v));
    }
  };
  const auto scale = require_positive;
  weight(w.tracking, "weight-tracking");
  weight(w.heading, "weight-heading");
  weight(w.saturation, "weight-saturation");
  weight(w.chattering, "weight-chattering");
  weight(w.nominal_saturation_excess, "weight-nominal-saturation-excess");
  weight(w.constraint_base, "constraint-base");
  weight(w.constraint_per_violation, "constraint-per-violation");
  weight(w.failure_base, "failure-base");
  weight(w.failure_per_unflown, "failure-per-unflown");
  auto limit = [](double v, const char* name) {
    if (!(v >= 0.0 && v <= 1.0)) {
      throw std::invalid_argument(fmt::format("{} = {}: must be in [0, 1]", name, v));
    }
  };
  limit(w.max_saturation_fraction, "max-saturation-fraction");
  limit(w.nominal_saturation_limit, "nominal-saturation-limit");
  scale(w.tracking_scale_m, "tracking-scale");
  scale(w.heading_scale_rad, "heading-scale");
  scale(w.saturation_scale, "saturation-scale");
  scale(w.chattering_scale_rad_s2, "chattering-scale");
  if (w.constraint_base < performance_cap(w)) {
    throw std::invalid_argument(fmt::format(
        "constraint-base = {}: must be at least {} ({} times the sum of the weights, every "
        "metric at its cap of {} scales), so that a flight violating a constraint never costs "
        "less than one within them",
        w.constraint_base, performance_cap(w), kTermCap, kTermCap));
  }
  if (w.failure_base < max_flown_cost(w)) {
    throw std::invalid_argument(fmt::format(
        "failure-base = {}: must be at least {} (constraint-base + {} x constraint-per-violation "
        "+ every performance term at its cap), so that a failed flight never costs less than a "
        "flown one",
        w.failure_base, max_flown_cost(w), kMaxViolation));
  }
}

double saturation_violation(double saturation_fraction, double limit) {
  if (!(saturation_fraction <= limit)) {
    if (!std::isfinite(saturation_fraction)) return 1.0;
    return (saturation_fraction - limit) / (1.0 - limit);
  }
  return 0.0;
}

double performance_cap(const CostWeights& w) {
  // The nominal plant's excess is a performance cost too, where its limit can bind.
  const double excess = w.nominal_saturation_limit < 1.0 ? w.nominal_saturation_excess : 0.0;
  return kTermCap * ((((w.tracking + w.heading) + w.saturation) + w.chattering) + excess);
}

double max_flown_cost(const CostWeights& w) {
  return performance_cap(w) + w.constraint_base + kMaxViolation * w.constraint_per_violation;
}

CostTerms cost_terms(const RolloutResult& r, const CostWeights& w) {
  const Metrics& m = r.metrics;
  CostTerms t;
  t.tracking = w.tracking * capped(m.rms_position_error_m / w.tracking_scale_m);
  t.heading = w.heading * capped(m.rms_yaw_error_rad / w.heading_scale_rad);
  t.saturation = w.saturation * capped(m.saturation_fraction / w.saturation_scale);
  t.chattering = w.chattering * capped(m.chattering_rad_s2 / w.chattering_scale_rad_s2);
  const double tilt_violation =
      std::max(0.0, m.commanded_tilt_over_limit_fraction - kCommandedTiltAllowance) /
          (1.0 - kCommandedTiltAllowance) +
      std::clamp(m.commanded_tilt_over_peak_fraction, 0.0, 1.0) +
      std::max(0.0, m.yaw_error_over_limit_fraction - kCommandedTiltAllowance) /
          (1.0 - kCommandedTiltAllowance);
  // A NaN metric (a broken flight) counts as the largest violation.
  const double violation = std::isfinite(tilt_violation) ? tilt_violation : kMaxViolation;
  // A failed flight ranks among failures by how far it flew; what it commanded on the way does
  // not change that.
  const bool failed = r.status != RolloutStatus::kOk;
  if (!failed && violation > 0.0) {
    t.constraint = w.constraint_base + w.constraint_per_violation * violation;
  }
  if (failed) {
    const double flown = r.flight_duration_s > 0.0 ? m.flown_time_s / r.flight_duration_s : 0.0;
    const double unflown = std::isfinite(flown) ? std::clamp(1.0 - flown, 0.0, 1.0) : 1.0;
    t.failure = w.failure_base + w.failure_per_unflown * unflown;
  }
  return t;
}

}  // namespace quadtune
