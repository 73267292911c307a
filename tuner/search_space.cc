#include "tuner/search_space.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

namespace {

// Index of the roll gain a pitch gain is tied to, or -1.
int tied_to(int index) {
  const int k3 = gain_index("k3"), lambda3 = gain_index("lambda3"), b3 = gain_index("b3");
  if (index == k3) return gain_index("k2");
  if (index == lambda3) return gain_index("lambda2");
  if (index == b3) return gain_index("b2");
  return -1;
}

}  // namespace

GainBounds default_gain_bounds() {
  GainBounds b;
  const auto published = published_gains().to_array();
  for (int i = 0; i < kGainCount; ++i) {
    // Boundary layers get a factor of 100: b is measured in units of s = e_dot + lambda e, which
    // reaches tens once lambda is tens, and tuned roll/pitch layers settle near 30.
    const double factor = i >= gain_index("b1") ? 100.0 : 20.0;
    b.lower[i] = published[i] / factor;
    b.upper[i] = published[i] * factor;
  }
  return b;
}

SearchSpace::SearchSpace(const GainBounds& bounds, const std::array<bool, kGainCount>& free,
                         bool tie_roll_pitch, const Gains& start)
    : bounds_(bounds), tie_roll_pitch_(tie_roll_pitch), start_(start) {
  const auto start_values = start.to_array();
  for (int i = 0; i < kGainCount; ++i) {
    const double lo = bounds.lower[i], hi = bounds.upper[i];
    if (!(std::isfinite(lo) && std::isfinite(hi) && lo > 0.0 && lo < hi)) {
      throw std::invalid_argument(
          fmt::format("bounds of {}: {}:{} must satisfy 0 < lower < upper, both finite",
                      gain_names()[i], lo, hi));
    }
    const bool searched_alone = free[i] && !(tie_roll_pitch && tied_to(i) >= 0);
    if (!searched_alone) continue;
    if (start_values[i] < lo || start_values[i] > hi) {
      throw std::invalid_argument(
          fmt::format("start value of {} = {} lies outside its bounds [{}, {}]", gain_names()[i],
                      start_values[i], lo, hi));
    }
    coordinates_.push_back(i);
  }
  if (coordinates_.empty()) {
    throw std::invalid_argument("no gain is free: name at least one searched gain");
  }
  if (tie_roll_pitch) {
    // A tied pitch gain starts equal to its roll twin, so that the start point is in the space.
    auto values = start_.to_array();
    for (int i = 0; i < kGainCount; ++i) {
      if (tied_to(i) >= 0 && free[tied_to(i)]) values[i] = values[tied_to(i)];
    }
    start_ = Gains::from_array(values);
  }
}

Box SearchSpace::unit_box() const {
  return {Eigen::VectorXd::Zero(dimension()), Eigen::VectorXd::Ones(dimension())};
}

std::vector<std::string> SearchSpace::coordinate_names() const {
  std::vector<std::string> names;
  for (const int i : coordinates_) names.emplace_back(gain_names()[i]);
  return names;
}

Gains SearchSpace::to_gains(const Eigen::VectorXd& u) const {
  auto values = start_.to_array();
  for (int c = 0; c < dimension(); ++c) {
    const int i = coordinates_[c];
    const double lo = bounds_.lower[i], hi = bounds_.upper[i];
    const double clamped = std::min(std::max(u[c], 0.0), 1.0);
    values[i] = std::min(std::max(lo * std::pow(hi / lo, clamped), lo), hi);
  }
  if (tie_roll_pitch_) {
    for (const int i : coordinates_) {
      for (int j = 0; j < kGainCount; ++j) {
        if (tied_to(j) == i) values[j] = values[i];
      }
    }
  }
  return Gains::from_array(values);
}

Eigen::VectorXd SearchSpace::to_coordinates(const Gains& gains) const {
  const auto values = gains.to_array();
  Eigen::VectorXd u(dimension());
  for (int c = 0; c < dimension(); ++c) {
    const int i = coordinates_[c];
    const double lo = bounds_.lower[i], hi = bounds_.upper[i];
    u[c] = std::min(std::max(std::log(values[i] / lo) / std::log(hi / lo), 0.0), 1.0);
  }
  return u;
}

std::array<bool, kGainCount> parse_free_gains(const std::string& list) {
  std::array<bool, kGainCount> free{};
  if (list == "all") {
    free.fill(true);
    return free;
  }
  std::stringstream in(list);
  std::string name;
  bool any = false;
  while (std::getline(in, name, ',')) {
    const int i = gain_index(name);
    if (i < 0) {
      throw std::invalid_argument(
          fmt::format("free gain '{}' is not a gain; use 'all' or a comma list of kp, kd, k1..k4, "
                      "lambda1..lambda4, b1..b4",
                      name));
    }
    free[i] = true;
    any = true;
  }
  if (!any) throw std::invalid_argument("no free gain given; use 'all' or a comma list of gains");
  return free;
}

void apply_bound_override(const std::string& entry, GainBounds& bounds) {
  const auto eq = entry.find('='), colon = entry.find(':');
  const int i = eq == std::string::npos ? -1 : gain_index(entry.substr(0, eq));
  if (i < 0 || colon == std::string::npos || colon < eq) {
    throw std::invalid_argument(fmt::format(
        "bounds entry '{}': expected NAME=LOWER:UPPER with NAME a gain, e.g. kd=0.5:20", entry));
  }
  try {
    std::size_t used_lo = 0, used_hi = 0;
    const std::string lo_text = entry.substr(eq + 1, colon - eq - 1);
    const std::string hi_text = entry.substr(colon + 1);
    const double lo = std::stod(lo_text, &used_lo), hi = std::stod(hi_text, &used_hi);
    if (used_lo != lo_text.size() || used_hi != hi_text.size()) throw std::invalid_argument("");
    bounds.lower[i] = lo;
    bounds.upper[i] = hi;
  } catch (const std::logic_error&) {
    throw std::invalid_argument(
        fmt::format("bounds entry '{}': LOWER and UPPER must be numbers", entry));
  }
}

}  // namespace quadtune
