#include "core/gains.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace quadtune {

std::array<double, kGainCount> Gains::to_array() const {
  return {kp,        kd,        k[0],      k[1], k[2], k[3], lambda[0],
          lambda[1], lambda[2], lambda[3], b[0], b[1], b[2], b[3]};
}

Gains Gains::from_array(const std::array<double, kGainCount>& v) {
  return Gains{.kp = v[0],
               .kd = v[1],
               .k = {v[2], v[3], v[4], v[5]},
               .lambda = {v[6], v[7], v[8], v[9]},
               .b = {v[10], v[11], v[12], v[13]}};
}

const std::array<std::string_view, kGainCount>& gain_names() {
  static constexpr std::array<std::string_view, kGainCount> kNames = {
      "kp",      "kd",      "k1",      "k2", "k3", "k4", "lambda1",
      "lambda2", "lambda3", "lambda4", "b1", "b2", "b3", "b4"};
  return kNames;
}

int gain_index(std::string_view name) {
  const auto& names = gain_names();
  for (int i = 0; i < kGainCount; ++i) {
    if (names[i] == name) return i;
  }
  return -1;
}

std::vector<std::string_view> gain_names(ControllerKind kind) {
  std::vector<std::string_view> names(gain_names().begin(), gain_names().end());
  for (const ExtraGainSpec& spec : extra_gain_specs(kind)) names.push_back(spec.name);
  return names;
}

std::vector<double> gain_values(const Gains& gains) {
  const auto base = gains.to_array();
  std::vector<double> values(base.begin(), base.end());
  const std::size_t extra = extra_gain_specs(gains.controller).size();
  values.insert(values.end(), gains.extra.begin(), gains.extra.begin() + extra);
  return values;
}

void assign_shared_gains(Gains& gains, const std::array<double, kGainCount>& values) {
  const Gains shared = Gains::from_array(values);
  gains.kp = shared.kp;
  gains.kd = shared.kd;
  gains.k = shared.k;
  gains.lambda = shared.lambda;
  gains.b = shared.b;
}

void set_gain_values(Gains& gains, const std::vector<double>& values) {
  const std::size_t extra = extra_gain_specs(gains.controller).size();
  if (values.size() != kGainCount + extra) {
    throw std::invalid_argument(fmt::format("the {} controller has {} gains, not {}",
                                            to_string(gains.controller), kGainCount + extra,
                                            values.size()));
  }
  std::array<double, kGainCount> base;
  std::copy(values.begin(), values.begin() + kGainCount, base.begin());
  assign_shared_gains(gains, base);
  gains.extra = {};
  std::copy(values.begin() + kGainCount, values.end(), gains.extra.begin());
}

std::string gain_value_problem(ControllerKind kind, std::size_t i, double value) {
  if (i < static_cast<std::size_t>(kGainCount)) {
    const bool is_boundary_layer = i >= static_cast<std::size_t>(gain_index("b1"));
    if (std::isfinite(value) && value >= 0.0 && !(is_boundary_layer && value == 0.0)) return "";
    return is_boundary_layer ? "must be finite and > 0" : "must be finite and >= 0";
  }
  const ExtraGainSpec& spec = extra_gain_specs(kind)[i - kGainCount];
  if (std::isfinite(value) && !(spec.log_scaled && value < 0.0)) return "";
  return spec.log_scaled ? "must be finite and >= 0" : "must be finite";
}

void validate(const Gains& gains) {
  const auto values = gains.to_array();
  for (int i = 0; i < kGainCount; ++i) {
    const std::string problem = gain_value_problem(gains.controller, i, values[i]);
    if (!problem.empty()) {
      throw std::invalid_argument(
          fmt::format("gain {} = {}: {}", gain_names()[i], values[i], problem));
    }
  }
  const auto specs = extra_gain_specs(gains.controller);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const double v = gains.extra[i];
    const std::string problem = gain_value_problem(gains.controller, kGainCount + i, v);
    if (!problem.empty()) {
      throw std::invalid_argument(fmt::format("gain {} = {} of the {} controller: {}",
                                              specs[i].name, v, to_string(gains.controller),
                                              problem));
    }
  }
  validate(gains.structure);
}

Gains default_gains(ControllerKind kind) {
  Gains gains = published_gains();
  gains.controller = kind;
  gains.extra = default_extra_gains(kind);
  return gains;
}

Gains published_gains() {
  return Gains{.kp = 40.0,
               .kd = 1.0,
               .k = {15.0, 100.0, 100.0, 10.0},
               .lambda = {7.0, 15.0, 15.0, 5.0},
               .b = {1.0, 1.0, 1.0, 1.0}};
}

std::vector<NamedGains> public_gain_sets() {
  // Reference sheet, "Other public parameter sets": kp/kd, lambda[z,phi,theta,psi],
  // k[z,phi,theta,psi], one boundary layer for all four laws.
  auto set = [](double kp, double kd, std::array<double, 4> lambda, std::array<double, 4> k,
                double b) {
    return Gains{.kp = kp, .kd = kd, .k = k, .lambda = lambda, .b = {b, b, b, b}};
  };
  return {
      {"published", "seed paper, section V.B", published_gains()},
      {"public_95_6", "public implementation (reference sheet)",
       set(95, 6, {8, 15, 17, 6}, {12, 155, 115, 23}, 0.9)},
      {"public_100_5", "public implementation (reference sheet)",
       set(100, 5, {10, 16, 20, 5}, {5, 141, 109, 25}, 1.0)},
      {"public_90_10", "public implementation (reference sheet)",
       set(90, 10, {7, 12, 12, 8}, {10, 120, 120, 10}, 1.0)},
  };
}

}  // namespace quadtune
