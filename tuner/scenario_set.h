// The plants a tune flies each candidate on: the nominal one, or N perturbed ones drawn
// deterministically from the run seed, and how their costs are combined.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/rollout.h"
#include "tuner/cost.h"

namespace quadtune {

// Half-widths of the uniform draws around nominal (relative), and the wind and gust ranges.
struct PerturbationRanges {
  double mass = 0.2;  // mass x U(1 - 0.2, 1 + 0.2)
  double inertia = 0.2;
  double thrust_coefficient = 0.1;
  double moment_coefficient = 0.1;
  double motor_time_constant = 0.5;
  double max_wind_m_s = 0.05;  // Horizontal, uniform in speed and direction.
  double max_gust_intensity_m_s = 0.02;
};

void validate(const PerturbationRanges& ranges);

// Scenario 0 is `base` itself (the nominal plant with the base's noise and seed); scenarios
// 1..n-1 perturb copies of it, each drawn from its own stream (run seed, scenario index), and
// get random-stream seeds of their own for gusts and noise.
std::vector<Scenario> make_scenarios(const Scenario& base, int count, std::uint64_t run_seed,
                                     const PerturbationRanges& ranges);

enum class Aggregate { kMean, kWorst, kCvar };
// "mean", "worst", "cvar"; throws std::invalid_argument otherwise.
Aggregate parse_aggregate(const std::string& name);
const char* to_string(Aggregate aggregate);

// The number of costliest scenarios CVaR_alpha averages: ceil(alpha n), at least 1 and at most
// n, with alpha n taken as the product of the decimal alpha the user wrote. In doubles alpha n
// can land a few ulp above an integer (0.07 x 100 = 7.000000000000001), which would average one
// scenario too many; so a product within 1e-9 n above an integer counts as that integer.
int cvar_count(double alpha, int n);

// Combines per-scenario costs in index order (so the result does not depend on which thread
// flew what): the mean, the worst, or CVaR_alpha, the mean of the worst cvar_count(alpha, n)
// costs. Terms are combined the same way, over the same scenarios.
CostTerms aggregate(const std::vector<CostTerms>& per_scenario, Aggregate how, double cvar_alpha);

}  // namespace quadtune
