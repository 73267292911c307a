#include "core/controllers/controller_kind.h"

#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace quadtune {

namespace {

constexpr std::array<std::string_view, kControllerKindCount> kNames = {"seed", "sigmoid",
                                                                       "super-twisting", "smooth"};

// Sigmoid: t scales the term (1 / its units: m/s^2 for z, rad/s^2 for attitude) into the
// sigmoid's argument, so it is a scale; p shifts the argument, an offset of either sign. The
// default t = 0.01 makes a term of 100 (m or rad)/s^2 move the sigmoid by half its range: the
// law stays close to the seed's on the default flight (whose terms are a few to tens), which it
// flies; the tuner finds what more the sigmoids buy.
constexpr double kT = 0.01, kTLow = 1e-4, kTHigh = 1.0, kPLow = -1.0, kPHigh = 1.0;
constexpr ExtraGainSpec kSigmoid[] = {
    {"tl1", kT, 0.0, kTLow, kTHigh, true, 0}, {"pl1", 0.0, 0.0, kPLow, kPHigh, false, 0},
    {"ta1", kT, 0.0, kTLow, kTHigh, true, 0}, {"pa1", 0.0, 0.0, kPLow, kPHigh, false, 0},
    {"tf1", kT, 0.0, kTLow, kTHigh, true, 0}, {"pf1", 0.0, 0.0, kPLow, kPHigh, false, 0},
    {"tl2", kT, 0.0, kTLow, kTHigh, true, 1}, {"pl2", 0.0, 0.0, kPLow, kPHigh, false, 1},
    {"tf2", kT, 0.0, kTLow, kTHigh, true, 1}, {"pf2", 0.0, 0.0, kPLow, kPHigh, false, 1},
    {"tl3", kT, 0.0, kTLow, kTHigh, true, 2}, {"pl3", 0.0, 0.0, kPLow, kPHigh, false, 2},
    {"tf3", kT, 0.0, kTLow, kTHigh, true, 2}, {"pf3", 0.0, 0.0, kPLow, kPHigh, false, 2},
    {"tl4", kT, 0.0, kTLow, kTHigh, true, 3}, {"pl4", 0.0, 0.0, kPLow, kPHigh, false, 3},
    {"tf4", kT, 0.0, kTLow, kTHigh, true, 3}, {"pf4", 0.0, 0.0, kPLow, kPHigh, false, 3},
};

// Super-twisting, in the units of s_dot (m/s^2 for z, rad/s^2 for attitude): alpha multiplies
// |s|^(1/2), beta is the rate of the integral term. Defaults an order of magnitude below the
// seed's k (15, 100, 100, 10), so that the published set's sat term still does most of the work
// and the default flight flies; Levant's classical choice for a disturbance rate bound L is
// alpha = 1.5 sqrt(L), beta = 1.1 L (tests/controllers_test.cc checks a certified pair).
constexpr ExtraGainSpec kSuperTwisting[] = {
    {"alpha1", 1.0, 0.0, 0.01, 100.0, true, 0},  {"alpha2", 3.0, 0.0, 0.01, 100.0, true, 1},
    {"alpha3", 3.0, 0.0, 0.01, 100.0, true, 2},  {"alpha4", 1.0, 0.0, 0.01, 100.0, true, 3},
    {"beta1", 1.0, 0.0, 0.01, 1000.0, true, 0},  {"beta2", 10.0, 0.0, 0.01, 1000.0, true, 1},
    {"beta3", 10.0, 0.0, 0.01, 1000.0, true, 2}, {"beta4", 1.0, 0.0, 0.01, 1000.0, true, 3},
};

// Smooth saturation: eps is the softness of the corner at |s| = b, in units of s / b: the arc
// spans 1 - eps .. 1 + eps, so eps stays at or below 1 (beyond, it would reach past zero).
constexpr ExtraGainSpec kSmooth[] = {
    {"eps1", 0.3, 0.0, 1e-3, 1.0, true, 0},
    {"eps2", 0.3, 0.0, 1e-3, 1.0, true, 1},
    {"eps3", 0.3, 0.0, 1e-3, 1.0, true, 2},
    {"eps4", 0.3, 0.0, 1e-3, 1.0, true, 3},
};

static_assert(std::size(kSigmoid) <= kMaxExtraGains && std::size(kSuperTwisting) <= kMaxExtraGains);

}  // namespace

std::string_view to_string(ControllerKind kind) { return kNames[static_cast<int>(kind)]; }

std::vector<ControllerKind> all_controller_kinds() {
  return {ControllerKind::kSeed, ControllerKind::kSigmoid, ControllerKind::kSuperTwisting,
          ControllerKind::kSmooth};
}

std::string controller_kind_choices() { return fmt::format("{}", fmt::join(kNames, ", ")); }

ControllerKind parse_controller_kind(std::string_view name) {
  for (int i = 0; i < kControllerKindCount; ++i) {
    if (kNames[i] == name) return static_cast<ControllerKind>(i);
  }
  throw std::invalid_argument(
      fmt::format("controller '{}' is not one of {}", name, controller_kind_choices()));
}

std::span<const ExtraGainSpec> extra_gain_specs(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kSeed:
      return {};
    case ControllerKind::kSigmoid:
      return kSigmoid;
    case ControllerKind::kSuperTwisting:
      return kSuperTwisting;
    case ControllerKind::kSmooth:
      return kSmooth;
  }
  return {};
}

const ExtraGainSpec* find_extra_gain(std::string_view name, ControllerKind* owner, int* index) {
  for (const ControllerKind kind : all_controller_kinds()) {
    const auto specs = extra_gain_specs(kind);
    for (std::size_t i = 0; i < specs.size(); ++i) {
      if (specs[i].name != name) continue;
      if (owner != nullptr) *owner = kind;
      if (index != nullptr) *index = static_cast<int>(i);
      return &specs[i];
    }
  }
  return nullptr;
}

std::array<double, kMaxExtraGains> default_extra_gains(ControllerKind kind) {
  std::array<double, kMaxExtraGains> values{};
  const auto specs = extra_gain_specs(kind);
  for (std::size_t i = 0; i < specs.size(); ++i) values[i] = specs[i].default_value;
  return values;
}

std::array<double, kMaxExtraGains> neutral_extra_gains(ControllerKind kind) {
  std::array<double, kMaxExtraGains> values{};
  const auto specs = extra_gain_specs(kind);
  for (std::size_t i = 0; i < specs.size(); ++i) values[i] = specs[i].neutral_value;
  return values;
}

}  // namespace quadtune
