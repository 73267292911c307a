#include "sim/disturbances.h"

#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

namespace {

void require_non_negative(double value, const char* option) {
  if (!std::isfinite(value) || value < 0.0) {
    throw std::invalid_argument(fmt::format("{} = {}: must be finite and >= 0", option, value));
  }
}

}  // namespace

void validate(const Disturbances& d) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(d.wind.mean_m_s[i])) {
      throw std::invalid_argument(
          fmt::format("wind-{} = {}: must be finite", "xyz"[i], d.wind.mean_m_s[i]));
    }
  }
  require_non_negative(d.wind.gust_intensity_m_s, "gust-intensity");
  if (!std::isfinite(d.wind.gust_time_constant_s) || d.wind.gust_time_constant_s <= 0.0) {
    throw std::invalid_argument(fmt::format("gust-time-constant = {}: must be finite and > 0",
                                            d.wind.gust_time_constant_s));
  }
  require_non_negative(d.noise.position_m, "noise-position");
  require_non_negative(d.noise.velocity_m_s, "noise-velocity");
  require_non_negative(d.noise.attitude_rad, "noise-attitude");
  require_non_negative(d.noise.rate_rad_s, "noise-rate");
  if (d.control_delay_steps < 0 || d.control_delay_steps > kMaxControlDelaySteps) {
    throw std::invalid_argument(fmt::format("control-delay = {}: must be an integer in [0, {}]",
                                            d.control_delay_steps, kMaxControlDelaySteps));
  }
}

}  // namespace quadtune
