#include "io/cost_options.h"

#include <stdexcept>

#include <fmt/format.h>

#include "io/usage_error.h"

namespace quadtune {

po::options_description cost_options() {
  const CostWeights w;
  // Bounded so that no sum of capped terms and failure penalties can overflow: the cost of every
  // flight stays finite.
  const Range weight = Range::closed(0.0, 1e6);
  const Range penalty = Range::closed(0.0, 1e9);
  const Range scale = Range::above(0.0);
  po::options_description d(
      "Cost J = sum of weight * metric / scale, plus constraint and failure penalties");
  // clang-format off
  d.add_options()
    ("weight-tracking", number(weight)->default_value(w.tracking), "weight of RMS 3-D error")
    ("tracking-scale", number(scale)->default_value(w.tracking_scale_m),
     "RMS error that costs one weight (m)")
    ("weight-heading", number(weight)->default_value(w.heading), "weight of RMS yaw error")
    ("heading-scale", number(scale)->default_value(w.heading_scale_rad),
     "RMS yaw error that costs one weight (rad)")
    ("weight-saturation", number(weight)->default_value(w.saturation),
     "weight of the saturation fraction")
    ("saturation-scale", number(scale)->default_value(w.saturation_scale),
     "saturation fraction that costs one weight")
    ("weight-chattering", number(weight)->default_value(w.chattering),
     "weight of chattering")
    ("chattering-scale", number(scale)->default_value(w.chattering_scale_rad_s2),
     "chattering that costs one weight (rad/s^2)")
    ("max-saturation-fraction", number(Range::closed(0.0, 1.0))->default_value(w.max_saturation_fraction),
     "a constraint: gains whose flights clamp a rotor command in more than this share of "
     "control steps (their mean over the scenarios) rank below all gains within it "
     "(1: no constraint)")
    ("nominal-saturation-limit", number(Range::closed(0.0, 1.0))->default_value(w.nominal_saturation_limit),
     "rotor-limit budget of scenario 0, the nominal plant: its saturation fraction above this "
     "costs --weight-nominal-saturation-excess per saturation scale (1: no budget)")
    ("weight-nominal-saturation-excess", number(weight)->default_value(w.nominal_saturation_excess),
     "price of the nominal plant's saturation above --nominal-saturation-limit, per saturation "
     "scale")
    ("constraint-base", number(penalty)->default_value(w.constraint_base),
     "cost added to a flight that violates a constraint (commanded tilt, saturation)")
    ("constraint-per-violation", number(penalty)->default_value(w.constraint_per_violation),
     "cost per share of the flight spent violating a constraint")
    ("failure-base", number(penalty)->default_value(w.failure_base),
     fmt::format("cost added to a failed flight; at least the most a flown one can cost (every "
                 "metric at its cap, plus constraint-base and 4 x constraint-per-violation: {:g} "
                 "with the default weights)",
                 max_flown_cost(w))
         .c_str())
    ("failure-per-unflown", number(penalty)->default_value(w.failure_per_unflown),
     "cost per share of the flight a failure did not fly");
  // clang-format on
  return d;
}

CostWeights read_cost_weights(const po::variables_map& vm) {
  CostWeights w;
  w.tracking = vm["weight-tracking"].as<double>();
  w.tracking_scale_m = vm["tracking-scale"].as<double>();
  w.heading = vm["weight-heading"].as<double>();
  w.heading_scale_rad = vm["heading-scale"].as<double>();
  w.saturation = vm["weight-saturation"].as<double>();
  w.saturation_scale = vm["saturation-scale"].as<double>();
  w.chattering = vm["weight-chattering"].as<double>();
  w.chattering_scale_rad_s2 = vm["chattering-scale"].as<double>();
  w.max_saturation_fraction = vm["max-saturation-fraction"].as<double>();
  w.nominal_saturation_limit = vm["nominal-saturation-limit"].as<double>();
  w.nominal_saturation_excess = vm["weight-nominal-saturation-excess"].as<double>();
  w.constraint_base = vm["constraint-base"].as<double>();
  w.constraint_per_violation = vm["constraint-per-violation"].as<double>();
  w.failure_base = vm["failure-base"].as<double>();
  w.failure_per_unflown = vm["failure-per-unflown"].as<double>();
  try {
    validate(w);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("option {}", e.what()));
  }
  return w;
}

}  // namespace quadtune
