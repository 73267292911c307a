#include "tuner/search_space.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

GainBounds default_gain_bounds(ControllerKind controller) {
  GainBounds b;
  const auto published = published_gains().to_array();
  for (int i = 0; i < kGainCount; ++i) {
    // Boundary layers get a factor of 100: b is measured in units of s = e_dot + lambda e, which
    // reaches tens once lambda is tens, and tuned roll/pitch layers settle near 30.
    const double factor = i >= gain_index("b1") ? 100.0 : 20.0;
    b.lower[i] = published[i] / factor;
    b.upper[i] = published[i] * factor;
  }
  b.controller = controller;
  const auto specs = extra_gain_specs(controller);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    b.extra_lower[i] = specs[i].lower;
    b.extra_upper[i] = specs[i].upper;
  }
  return b;
}

double SearchSpace::lower(int i) const {
  return i < kGainCount ? bounds_.lower[i] : bounds_.extra_lower[i - kGainCount];
}
double SearchSpace::upper(int i) const {
  return i < kGainCount ? bounds_.upper[i] : bounds_.extra_upper[i - kGainCount];
}
bool SearchSpace::log_scaled(int i) const {
  return i < kGainCount || extra_gain_specs(start_.controller)[i - kGainCount].log_scaled;
}

// Index of the roll gain a pitch gain is tied to, or -1: k3, lambda3, b3, and an extra gain of
// the pitch law (law 2) whose name ends in 3 to the same name ending in 2.
int SearchSpace::tied_to(int index) const {
  const std::string_view name = names_[index];
  const bool pitch = index < kGainCount
                         ? (name == "k3" || name == "lambda3" || name == "b3")
                         : extra_gain_specs(start_.controller)[index - kGainCount].law == 2;
  if (!pitch || name.back() != '3') return -1;
  std::string twin(name);
  twin.back() = '2';
  for (std::size_t j = 0; j < names_.size(); ++j) {
    if (names_[j] == twin) return static_cast<int>(j);
  }
  return -1;
}

SearchSpace::SearchSpace(const GainBounds& bounds, const std::array<bool, kGainCount>& free,
                         bool tie_roll_pitch, const Gains& start)
    : SearchSpace(
          bounds,
          [&] {
            std::vector<bool> all(free.begin(), free.end());
            all.resize(kGainCount + extra_gain_specs(start.controller).size(), true);
            return all;
          }(),
          tie_roll_pitch, start) {}

SearchSpace::SearchSpace(const GainBounds& bounds, const std::vector<bool>& free,
                         bool tie_roll_pitch, const Gains& start)
    : bounds_(bounds),
      tie_roll_pitch_(tie_roll_pitch),
      start_(start),
      names_(gain_names(start.controller)) {
  if (bounds.controller != start.controller) {
    throw std::invalid_argument(
        fmt::format("the bounds are the {} controller's, the start gains "
                    "the {} controller's",
                    to_string(bounds.controller), to_string(start.controller)));
  }
  if (free.size() != names_.size()) {
    throw std::invalid_argument(fmt::format("{} free flags for the {} gains of the {} controller",
                                            free.size(), names_.size(),
                                            to_string(start.controller)));
  }
  const auto start_values = gain_values(start);
  for (int i = 0; i < static_cast<int>(names_.size()); ++i) {
    const double lo = lower(i), hi = upper(i);
    if (!(std::isfinite(lo) && std::isfinite(hi) && (lo > 0.0 || !log_scaled(i)) && lo < hi)) {
      throw std::invalid_argument(
          fmt::format("bounds of {}: {}:{} must satisfy {}lower < upper, both finite", names_[i],
                      lo, hi, log_scaled(i) ? "0 < " : ""));
    }
    const bool searched_alone = free[i] && !(tie_roll_pitch && tied_to(i) >= 0);
    if (!searched_alone) continue;
    if (start_values[i] < lo || start_values[i] > hi) {
      throw std::invalid_argument(
          fmt::format("start value of {} = {} lies outside its bounds [{}, {}]", names_[i],
                      start_values[i], lo, hi));
    }
    coordinates_.push_back(i);
  }
  if (coordinates_.empty()) {
    throw std::invalid_argument("no gain is free: name at least one searched gain");
  }
  if (tie_roll_pitch) {
    // A tied pitch gain starts equal to its roll twin, so that the start point is in the space.
    auto values = gain_values(start_);
    for (std::size_t i = 0; i < values.size(); ++i) {
      const int twin = tied_to(static_cast<int>(i));
      if (twin >= 0 && free[twin]) values[i] = values[twin];
    }
    set_gain_values(start_, values);
  }
}

Box SearchSpace::unit_box() const {
  return {Eigen::VectorXd::Zero(dimension()), Eigen::VectorXd::Ones(dimension())};
}

std::vector<std::string> SearchSpace::coordinate_names() const {
  std::vector<std::string> names;
  for (const int i : coordinates_) names.emplace_back(names_[i]);
  return names;
}

Gains SearchSpace::to_gains(const Eigen::VectorXd& u) const {
  auto values = gain_values(start_);
  for (int c = 0; c < dimension(); ++c) {
    const int i = coordinates_[c];
    const double lo = lower(i), hi = upper(i);
    const double clamped = std::min(std::max(u[c], 0.0), 1.0);
    const double g = log_scaled(i) ? lo * std::pow(hi / lo, clamped) : lo + (hi - lo) * clamped;
    values[i] = std::min(std::max(g, lo), hi);
  }
  if (tie_roll_pitch_) {
    for (const int i : coordinates_) {
      for (std::size_t j = 0; j < values.size(); ++j) {
        if (tied_to(static_cast<int>(j)) == i) values[j] = values[i];
      }
    }
  }
  Gains gains = start_;
  set_gain_values(gains, values);
  return gains;
}

Eigen::VectorXd SearchSpace::to_coordinates(const Gains& gains) const {
  const auto values = gain_values(gains);
  Eigen::VectorXd u(dimension());
  for (int c = 0; c < dimension(); ++c) {
    const int i = coordinates_[c];
    const double lo = lower(i), hi = upper(i);
    const double x =
        log_scaled(i) ? std::log(values[i] / lo) / std::log(hi / lo) : (values[i] - lo) / (hi - lo);
    u[c] = std::min(std::max(x, 0.0), 1.0);
  }
  return u;
}

std::vector<bool> parse_free_gains(const std::string& list, ControllerKind controller) {
  const auto names = gain_names(controller);
  std::vector<bool> free(names.size(), false);
  if (list == "all") {
    free.assign(names.size(), true);
    return free;
  }
  std::stringstream in(list);
  std::string name;
  bool any = false;
  while (std::getline(in, name, ',')) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      ControllerKind owner;
      throw std::invalid_argument(
          find_extra_gain(name, &owner) != nullptr
              ? fmt::format("free gain '{}' is a gain of the {} controller, not of the {} "
                            "controller",
                            name, to_string(owner), to_string(controller))
              : fmt::format("free gain '{}' is not a gain; use 'all' or a comma list of kp, kd, "
                            "k1..k4, lambda1..lambda4, b1..b4 and the controller's own gains",
                            name));
    }
    free[it - names.begin()] = true;
    any = true;
  }
  if (!any) throw std::invalid_argument("no free gain given; use 'all' or a comma list of gains");
  return free;
}

std::array<bool, kGainCount> parse_free_gains(const std::string& list) {
  const std::vector<bool> free = parse_free_gains(list, ControllerKind::kSeed);
  std::array<bool, kGainCount> out{};
  std::copy(free.begin(), free.end(), out.begin());
  return out;
}

void apply_bound_override(const std::string& entry, GainBounds& bounds) {
  const auto eq = entry.find('='), colon = entry.find(':');
  const std::string name = eq == std::string::npos ? "" : entry.substr(0, eq);
  int i = gain_index(name);
  ControllerKind owner = ControllerKind::kSeed;
  int extra = -1;
  if (i < 0 && find_extra_gain(name, &owner, &extra) != nullptr) {
    if (owner != bounds.controller) {
      throw std::invalid_argument(
          fmt::format("bounds entry '{}': {} is a gain of the {} controller, not of the {} "
                      "controller",
                      entry, name, to_string(owner), to_string(bounds.controller)));
    }
    i = kGainCount + extra;
  }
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
    if (i < kGainCount) {
      bounds.lower[i] = lo;
      bounds.upper[i] = hi;
    } else {
      bounds.extra_lower[i - kGainCount] = lo;
      bounds.extra_upper[i - kGainCount] = hi;
    }
  } catch (const std::logic_error&) {
    throw std::invalid_argument(
        fmt::format("bounds entry '{}': LOWER and UPPER must be numbers", entry));
  }
}

}  // namespace quadtune
