// Which sliding-mode law flies the four surfaces, and the gains each law adds to the 14 of the
// seed's controller (the PD outer loop, k, lambda and b are shared by every law).
//
//   seed            eqs (10)-(13): the reaching term -k sat(s / b). No extra gains.
//   sigmoid         the seed's section VII proposal: each cancellation term of the law weighted by
//                   a sigmoid of (t, p) (core/controllers/reaching_laws.h has the equation and
//                   every reading of its garbled print). Extra: for law j = 1..4, tl_j, pl_j
//                   (the lambda e_dot term), tf_j, pf_j (the model term f(y)), and for z only
//                   ta1, pa1 (the desired acceleration; the attitude laws have none, the seed
//                   sets desired angular accelerations to zero).
//   super-twisting  -k sat(s / b) - alpha |s|^(1/2) sign(s) + v, v_dot = -beta sign(s) on each
//                   surface. Extra: alpha1..alpha4, beta1..beta4.
//   smooth          -k sigma_eps(s / b), a continuously differentiable saturation: the seed's
//                   sat with its corners at |s / b| = 1 rounded by quadratic arcs over
//                   |s / b| in [1 - eps, 1 + eps]. Extra: eps1..eps4 (0 < eps <= 1).
//
// Each law has neutral extra gains (all zero) at which it is the seed's law, bit for bit
// (tests/controllers_test.cc).
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace quadtune {

enum class ControllerKind { kSeed, kSigmoid, kSuperTwisting, kSmooth };
inline constexpr int kControllerKindCount = 4;
// The most extra gains any law has (sigmoid: 4 + 4 + 4 + 4 + 2).
inline constexpr int kMaxExtraGains = 18;

std::string_view to_string(ControllerKind kind);
// "seed", "sigmoid", "super-twisting", "smooth"; throws std::invalid_argument naming the choices.
ControllerKind parse_controller_kind(std::string_view name);
// "seed, sigmoid, super-twisting, smooth".
std::string controller_kind_choices();
std::vector<ControllerKind> all_controller_kinds();

// One extra gain of a law: its name (unique across all laws), the value `quadtune simulate
// --controller NAME` flies, the neutral value (the seed's law), the tuner's search bounds and
// whether it is a scale (searched in log space) or an offset (searched linearly).
struct ExtraGainSpec {
  std::string_view name;
  double default_value;
  double neutral_value;
  double lower;
  double upper;
  bool log_scaled;
  int law;  // 0..3: z, roll, pitch, yaw. Roll and pitch twins are tied by the tuner.
};
std::span<const ExtraGainSpec> extra_gain_specs(ControllerKind kind);

// The extra gain called `name` among every law's: its spec, the law that has it and its index
// there; nullptr if no law has one of that name.
const ExtraGainSpec* find_extra_gain(std::string_view name, ControllerKind* owner = nullptr,
                                     int* index = nullptr);

// The default extra gains of `kind` (zero past its count).
std::array<double, kMaxExtraGains> default_extra_gains(ControllerKind kind);
std::array<double, kMaxExtraGains> neutral_extra_gains(ControllerKind kind);

}  // namespace quadtune
