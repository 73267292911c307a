#include "tuner/cost.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

namespace {

// Finite, non-negative, at most the cap: a NaN from a broken flight counts as the worst.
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
  auto scale = [](double v, const char* name) {
    if (!std::isfinite(v) || v <= 0.0) {
      throw std::invalid_argument(fmt::format("{} = {}: must be finite and > 0", name, v));
    }
  };
  weight(w.tracking, "weight-tracking");
  weight(w.heading, "weight-heading");
  weight(w.saturation, "weight-saturation");
  weight(w.chattering, "weight-chattering");
  weight(w.failure_base, "failure-base");
  weight(w.failure_per_unflown, "failure-per-unflown");
  scale(w.tracking_scale_m, "tracking-scale");
  scale(w.heading_scale_rad, "heading-scale");
  scale(w.saturation_scale, "saturation-scale");
  scale(w.chattering_scale_rad_s2, "chattering-scale");
  if (w.failure_base < kMaxFinishedFlightCost) {
    const int terms = static_cast<int>(CostTerms{}.capped_terms().size());
    throw std::invalid_argument(fmt::format(
        "failure-base = {}: must be >= {} ({} terms capped at {} each, the most a finished flight "
        "can cost), so that every failed flight costs more than every finished one",
        w.failure_base, kMaxFinishedFlightCost, terms, kTermCap));
  }
}

CostTerms cost_terms(const RolloutResult& r, const CostWeights& w) {
  const Metrics& m = r.metrics;
  CostTerms t;
  t.tracking = capped(w.tracking * m.rms_position_error_m / w.tracking_scale_m);
  t.heading = capped(w.heading * m.rms_yaw_error_rad / w.heading_scale_rad);
  t.saturation = capped(w.saturation * m.saturation_fraction / w.saturation_scale);
  t.chattering = capped(w.chattering * m.chattering_rad_s2 / w.chattering_scale_rad_s2);
  if (r.status != RolloutStatus::kOk) {
    const double flown = r.flight_duration_s > 0.0 ? m.flown_time_s / r.flight_duration_s : 0.0;
    const double unflown = std::isfinite(flown) ? std::clamp(1.0 - flown, 0.0, 1.0) : 1.0;
    t.failure = w.failure_base + w.failure_per_unflown * unflown;
  }
  return t;
}

}  // namespace quadtune
