// The 14 numbers of the seed's controller, as one value type.
//
// Index order (used by the tuner, the history CSV and gains files):
//   kp, kd, k1..k4, lambda1..lambda4, b1..b4
// where suffix 1..4 is the z, roll, pitch and yaw sliding-mode law of the seed's eqs (10)-(13).
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/controller_structure.h"
#include "core/controllers/controller_kind.h"

namespace quadtune {

inline constexpr int kGainCount = 14;

struct Gains {
  double kp;                     // Outer-loop proportional gain on x/y error (1/s^2).
  double kd;                     // Outer-loop derivative gain on x/y rate error (1/s).
  std::array<double, 4> k;       // Switching gains of the z, roll, pitch, yaw laws.
  std::array<double, 4> lambda;  // Surface slopes s = e_dot + lambda e (1/s).
  std::array<double, 4> b;       // Boundary-layer widths of sat(s / b), in units of s.
  // The law on the four surfaces, and its own gains in the order of extra_gain_specs(controller)
  // (zero past their count). The 14 above and to_array() are every law's.
  ControllerKind controller = ControllerKind::kSeed;
  std::array<double, kMaxExtraGains> extra{};
  // The tilt limit, thrust priority and allocation around the laws (the seed's by default): part
  // of a gain set, since gains tuned with a structure fly as tuned only with it.
  ControllerStructure structure{};

  std::array<double, kGainCount> to_array() const;
  static Gains from_array(const std::array<double, kGainCount>& values);
  bool operator==(const Gains&) const = default;
};

// "kp", "kd", "k1", ..., "b4" in index order.
const std::array<std::string_view, kGainCount>& gain_names();
// Index of a gain name, or -1.
int gain_index(std::string_view name);

// Every gain `kind` flies, in file order: the 14 above, then its extra gains. The values are
// `gains`' own (whose controller must be `kind` for the extra ones to mean anything).
std::vector<std::string_view> gain_names(ControllerKind kind);
std::vector<double> gain_values(const Gains& gains);
// Sets the values of gain_names(gains.controller), in that order; throws std::invalid_argument
// for a wrong count.
void set_gain_values(Gains& gains, const std::vector<double>& values);

// Sets the 14 gains every law shares, keeping the controller and its own gains.
void assign_shared_gains(Gains& gains, const std::array<double, kGainCount>& values);

// Throws std::invalid_argument naming the gain: every gain finite and >= 0, each b > 0; the
// extra gains finite, the scales among them >= 0.
void validate(const Gains& gains);
// Why `value` cannot be gain `i` of gain_names(kind) ("must be finite and >= 0"), or "" when it
// can: the rule validate() applies to that gain.
std::string gain_value_problem(ControllerKind kind, std::size_t i, double value);

// The set the seed paper published (section V.B), tuned by hand on the CrazyS plant.
Gains published_gains();

// The published set flown by `kind` with its default extra gains.
Gains default_gains(ControllerKind kind);

// A named gain set for comparisons: the published set and the other public sets on the
// reference sheet.
struct NamedGains {
  std::string name;
  std::string source;
  Gains gains;
};
std::vector<NamedGains> public_gain_sets();

}  // namespace quadtune
