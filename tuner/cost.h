// The cost J(gains) of one flight, term by term.
//
//   J = w_track  * rms_position_error / tracking_scale
//     + w_head   * rms_yaw_error / heading_scale
//     + w_sat    * saturation_fraction / saturation_scale
//     + w_chat   * chattering / chattering_scale
//     + failure
// The reference is a position and a heading (psi_d = 0), so tracking has two terms: without the
// heading term a search happily lets the yaw wander by a radian, since the outer loop still
// finds the position through the rotated tilt. Each scale is what the published set scores on
// the default tuning scenario (CrazyS, odometry noise, motor lag), rounded: 0.08 m, 0.05 rad,
// 0.15, 2e4 rad/s^2; so with unit weights the published set costs about one per term, a middle
// point from which the search can trade tracking for saturation and chattering in either
// direction. A term is capped at kTermCap, so an ok flight never costs more than
// kMaxFinishedFlightCost (kTermCap times the number of capped terms); a failed flight costs
// failure_base (validated to be at least that) plus failure_per_unflown times the share of the
// flight it did not fly, plus its capped terms: failures rank below every successful flight and
// among themselves by how far they got. Nothing non-finite survives.
#pragma once

#include <array>
#include <tuple>

#include "sim/rollout.h"

namespace quadtune {

inline constexpr double kTermCap = 20.0;

struct CostWeights {
  double tracking = 1.0;
  double tracking_scale_m = 0.08;
  double heading = 1.0;
  double heading_scale_rad = 0.05;
  double saturation = 1.0;
  double saturation_scale = 0.15;
  double chattering = 1.0;
  double chattering_scale_rad_s2 = 2e4;
  double failure_base = 100.0;
  double failure_per_unflown = 100.0;
};

struct CostTerms {
  double tracking = 0.0;
  double heading = 0.0;
  double saturation = 0.0;
  double chattering = 0.0;
  double failure = 0.0;
  // Every term but failure: each is capped at kTermCap.
  std::array<double, 4> capped_terms() const { return {tracking, heading, saturation, chattering}; }
  double total() const {
    double sum = 0.0;
    for (const double term : capped_terms()) sum += term;
    return sum + failure;
  }
};
// A term added to CostTerms must join capped_terms() (or be priced in the bound below).
static_assert(sizeof(CostTerms) ==
                  (std::tuple_size_v<decltype(CostTerms{}.capped_terms())> + 1) * sizeof(double),
              "every cost term but failure belongs to capped_terms()");

// The most a finished flight can cost: every capped term at the cap.
inline constexpr double kMaxFinishedFlightCost =
    kTermCap * static_cast<double>(std::tuple_size_v<decltype(CostTerms{}.capped_terms())>);

// Throws std::invalid_argument naming the weight unless weights are finite and >= 0, scales
// finite and > 0, and failure_base >= kMaxFinishedFlightCost (so that every failed flight costs
// more than every finished one).
void validate(const CostWeights& weights);

CostTerms cost_terms(const RolloutResult& result, const CostWeights& weights);

}  // namespace quadtune
