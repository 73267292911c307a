// The cost J(gains) of one flight, term by term.
//
//   J = w_track  * rms_position_error / tracking_scale
//     + w_head   * rms_yaw_error / heading_scale
//     + w_sat    * saturation_fraction / saturation_scale
//     + w_chat   * chattering / chattering_scale
//     + constraint + failure
// The reference is a position and a heading (psi_d = 0), so tracking has two terms: without the
// heading term a search happily lets the yaw wander by a radian, since the outer loop still
// finds the position through the rotated tilt. Each metric counts up to kTermCap times its scale,
// so that the performance terms of a flight that is flown cost at most performance_cap(w);
// the cap lies beyond what a flying vehicle reaches (the RMS error of a flight the failure
// limits let fly is at most 2 m, 25 tracking scales), so it never flattens the cost where a
// search moves: a cap that binds leaves a plateau on which CMA-ES drifts away from the flyable
// gains (seen with a cap of 20 weighted units and a tracking weight of 8).
//
// Constraints close what an optimiser would otherwise exploit: an outer loop that commands tilts
// the vehicle cannot follow (SimulationOptions::max_commanded_tilt_rad, exceeded in at most
// kCommandedTiltAllowance of the control steps, and max_commanded_tilt_peak_rad, never) and,
// when asked for, rotors at their limits too much of the time (max_saturation_fraction, on the
// mean saturation of a candidate's flights: judge() in tuner/evaluator.h; a heavier plant of a
// set may saturate more than the limit as long as the set does not). A flight that violates one
// costs constraint_base (above every flight that does not) plus constraint_per_violation times
// how far it violates: the share of control steps above the tilt limit beyond the allowance (as
// a share of what is left up to 1), the share above the peak, and the saturation above its limit
// as a share of what is left up to 1. cost_terms() prices one flight's tilt; judge() adds the
// saturation constraint on the flights it combines. A
// failed flight costs failure_base (above every flown flight, violating or not) plus
// failure_per_unflown times the share of the flight it did not fly, with no constraint term.
// So the ranking is
// lexicographic: flown and within the constraints, then flown but violating (by how far), then
// failed (by how far it got), with the performance terms deciding within each class. Nothing
// non-finite survives.
#pragma once

#include <array>
#include <tuple>

#include "sim/rollout.h"

namespace quadtune {

inline constexpr double kTermCap = 100.0;  // Scales a metric counts up to.
// The share of control steps the commanded tilt may exceed its limit: 0.5 %, so that a flight
// within the constraint has its 99th percentile within the limit with a margin that no
// quantile convention or histogram resolution can erase (an optimiser settles on the boundary).
inline constexpr double kCommandedTiltAllowance = 0.005;
// The most a flight can violate the constraints: the tilt limit, the tilt peak, the heading
// limit and the saturation limit, each at most 1.
inline constexpr double kMaxViolation = 4.0;

// Weights, scales and constraints of the cost. Each scale is what the published set scores on
// the nominal plant (tracking 78.5 mm, heading 0.056 rad, saturation 17 %) or, for chattering,
// with a Crazyflie's sensor noise (2.02e4 rad/s^2; noise-free it scores 31), rounded; so a
// weight is the price of the published set's level of that metric. The default weights say
// what the default tune is for (README, "The default tune"): tracking first (8), saturation
// next (4), heading and chattering (1 each).
struct CostWeights {
  double tracking = 8.0;
  double tracking_scale_m = 0.08;
  double heading = 1.0;
  double heading_scale_rad = 0.05;
  double saturation = 4.0;
  double saturation_scale = 0.15;
  double chattering = 1.0;
  double chattering_scale_rad_s2 = 2e4;
  // A candidate whose flights have rotor commands clamped in more than this share of control
  // steps (on their mean) violates a constraint; 1 (the default) never does.
  double max_saturation_fraction = 1.0;
  // The rotor-limit budget of the nominal plant as configured (scenario 0; for the default tune
  // the plant as the seed flew it, noise-free): its saturation above nominal_saturation_limit
  // costs nominal_saturation_excess per saturation_scale, on top of the terms (judge() in
  // tuner/evaluator.h; Evaluation::nominal_excess). A soft,
  // exact penalty rather than a constraint: with a price above what the other terms pay for the
  // last points of saturation the optimum lies within the limit, while the landscape stays
  // continuous, so a search is not pushed out of the tight basin as a hard rank would push it
  // (README, "The default tune"). The built-in budget (the handout preset's) sits just below the
  // published set's saturation on the seed's flight, so that tuned gains hold the rotors at their
  // limits no longer than the seed's own design; its price is set well above what the other
  // terms pay per point of saturation, so that the limit holds at the optimum. A limit of 1 (the
  // robust preset's) never binds.
  double nominal_saturation_limit = 0.165;
  double nominal_saturation_excess = 40.0;
  // The penalties: far above any performance cost (see validate()), each class of the ranking
  // an order of magnitude apart so that a report reads which class a cost is in.
  double constraint_base = 1e5;
  double constraint_per_violation = 1e5;
  double failure_base = 1e6;
  double failure_per_unflown = 1e6;
};

// The most the performance terms of a flight can cost: each metric at kTermCap scales.
double performance_cap(const CostWeights& weights);

// How far a saturation fraction (a flight's, or the mean of a candidate's flights) lies above
// `limit`, as a share of what is left up to 1; 0 within it (and for a limit of 1).
double saturation_violation(double saturation_fraction, double limit);

// The most a flight that is not failed can cost under these weights: every performance term at
// its cap and the constraints violated all the time. failure_base must lie above it, and
// constraint_base above performance_cap(), for the ranking to hold.
double max_flown_cost(const CostWeights& weights);

// Throws std::invalid_argument naming the weight unless weights are finite and >= 0, scales
// finite and > 0, the saturation limits in [0, 1], constraint_base >= performance_cap and
// failure_base >= max_flown_cost (so the ranking above holds).
void validate(const CostWeights& weights);

struct CostTerms {
  double tracking = 0.0;
  double heading = 0.0;
  double saturation = 0.0;
  double chattering = 0.0;
  double constraint = 0.0;  // 0, or constraint_base plus the graded violation.
  double failure = 0.0;     // 0, or failure_base plus the graded unflown share.
  // The performance terms: each is capped at kTermCap (the polish fits them as residuals).
  std::array<double, 4> capped_terms() const { return {tracking, heading, saturation, chattering}; }
  double performance() const {
    double sum = 0.0;
    for (const double term : capped_terms()) sum += term;
    return sum;
  }
  double total() const { return performance() + constraint + failure; }
};
// A term added to CostTerms must join capped_terms() or be a penalty priced in max_flown_cost.
static_assert(sizeof(CostTerms) ==
                  (std::tuple_size_v<decltype(CostTerms{}.capped_terms())> + 2) * sizeof(double),
              "every cost term but the constraint and failure penalties belongs to capped_terms()");

CostTerms cost_terms(const RolloutResult& result, const CostWeights& weights);

}  // namespace quadtune
