// The plants a tune flies each candidate on: the nominal one, or N drawn deterministically from
// the run seed, and how their costs are combined.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/trajectory.h"
#include "sim/rollout.h"
#include "tuner/cost.h"

namespace quadtune {

// Half-widths of the uniform draws around nominal (relative), the wind and gust ranges, the
// control delay and the sensor noise of every scenario but the nominal one. The defaults are
// what a model of the seed's vehicle in Gazebo is uncertain by (README, "The default tune"):
// mass +-5 % (the vehicle is weighed; a battery or payload moves it a gram or so), inertia +-15 %
// (computed, not measured), kF +-5 % and kM +-10 % (propellers, battery voltage), the motor lag
// +-30 %. No wind by default: Gazebo's world has none, and CrazyS's rotor drag is about 100 times
// the real vehicle's (shared reference sheet), so 0.01 m/s here drags like 1 m/s on a real
// Crazyflie; the robustness study and --perturb-wind ask that question.
struct PerturbationRanges {
  double mass = 0.05;  // mass x U(1 - 0.05, 1 + 0.05)
  double inertia = 0.15;
  double thrust_coefficient = 0.05;
  double moment_coefficient = 0.1;
  double motor_time_constant = 0.3;
  double max_wind_m_s = 0.0;  // Horizontal, uniform in speed and direction.
  double max_gust_intensity_m_s = 0.0;
  // Control periods of delay, uniform in 0..max: Gazebo's RotorS motor plugin takes thrust from
  // the rotor speed of the step before, one step of delay that the plant here does not model.
  int max_control_delay_steps = 1;
  // Scale of crazyflie_sensor_noise() added (in quadrature) to the odometry noise of every
  // scenario but the nominal one: a real vehicle's sensors, which the seed's Gazebo lacked.
  double sensor_noise = 1.0;
  // Whether the training plants include the box's hardest corner (scenario_kind()): random draws
  // alone may miss the plants with the least thrust to spare, on which gains tuned near the rotor
  // limits run out of authority; a corner in training bounds every held-out plant's margin.
  bool hardest_corner = true;
  // Trajectory families (core/trajectory_spec.h: specs whose numbers may be ranges LO..HI) that
  // the perturbed plants of the training stream fly, in turn: the j-th perturbed plant draws its
  // trajectory from family j mod n. The family "base" is the flight's own trajectory and
  // "base:time-scale=LO..HI" that trajectory time-scaled. None: every scenario flies the base.
  std::vector<std::string> trajectory_families;
};

void validate(const PerturbationRanges& ranges);

// Independent draws for training and for held-out validation: the same run seed gives two sets
// of plants that share nothing but the nominal one.
enum class ScenarioStream { kTraining, kValidation };
const char* to_string(ScenarioStream stream);

enum class ScenarioKind {
  kNominal,
  kNominalWithSensorNoise,
  kHardestCorner,
  kPerturbed,
  kHeldOutTrajectory,
  kWidePlant
};
const char* to_string(ScenarioKind kind);

// Scenario 0 is `base` itself (the nominal plant with the base's noise and seed). With sensor
// noise on and count > 1, scenario 1 is the nominal plant with the sensor noise added. In the
// training stream, with ranges.hardest_corner, the next one is the box's hardest corner: every
// parameter at the end of its range that leaves the controller the least authority (mass and
// inertia +range, kF and kM -range, motor lag +range, the longest delay, the largest wind along
// +x and gusts), with sensor noise. Every further scenario perturbs a copy of `base` within
// `ranges`, with sensor noise, each drawn from its own stream (run seed, stream, scenario
// index); every scenario but 0 gets random-stream seeds of its own for gusts and noise. The
// validation stream has no corner: its plants are random draws only, so that validation measures
// how a tune does on plants it could not have been shaped around.
std::vector<Scenario> make_scenarios(const Scenario& base, int count, std::uint64_t run_seed,
                                     const PerturbationRanges& ranges,
                                     ScenarioStream stream = ScenarioStream::kTraining);
// What make_scenarios made scenario `index` of a set with these ranges from this stream.
ScenarioKind scenario_kind(int index, const PerturbationRanges& ranges,
                           ScenarioStream stream = ScenarioStream::kTraining);

// Groups a set may hold after its first `count` scenarios, drawn from the set's stream: cases a
// validation flies beyond plants like the training ones.
struct HeldOutGroups {
  // The base plant as scenario 0 flies it (its noise and seed) on trajectories drawn from
  // `families` (as PerturbationRanges::trajectory_families), family k mod n for the k-th.
  int trajectories = 0;
  std::vector<std::string> families;
  // Plants perturbed within `wide` (a wider box than training's), with sensor noise, each on
  // the base trajectory.
  int wide_plants = 0;
  PerturbationRanges wide;
  int size() const { return trajectories + wide_plants; }
};
void validate(const HeldOutGroups& groups);

// A set of scenarios, what each one is and what it flies.
struct ScenarioSet {
  std::vector<Scenario> scenarios;
  std::vector<ScenarioKind> kinds;
  // Per scenario: "" for the base trajectory, else a trajectory spec (core/trajectory_spec.h)
  // or "base:time-scale=F" (the base time-scaled by F).
  std::vector<std::string> trajectories;
  bool any_trajectory() const;
};

// make_scenarios' `count` scenarios with the trajectories their families draw (training stream
// only), then `held_out`'s groups. Each draw has a stream of its own (run seed, stream, index).
ScenarioSet make_scenario_set(const Scenario& base, int count, std::uint64_t run_seed,
                              const PerturbationRanges& ranges, ScenarioStream stream,
                              const HeldOutGroups& held_out = {});

// Throws std::invalid_argument naming the family: each must be "base[:time-scale=LO..HI]" or a
// trajectory family trajectory_family_problem() accepts.
void validate_trajectory_families(const std::vector<std::string>& families);

// The trajectory a scenario set's entry names: `base` for "", `base` time-scaled for
// "base:time-scale=F", else the spec's.
QuinticTrajectory scenario_trajectory(const QuinticTrajectory& base, const std::string& spec);

enum class Aggregate { kMean, kWorst, kCvar };
// "mean", "worst", "cvar"; throws std::invalid_argument otherwise.
Aggregate parse_aggregate(const std::string& name);
const char* to_string(Aggregate aggregate);

// The number of costliest scenarios CVaR_alpha averages: ceil(alpha n), at least 1 and at most
// n, with alpha n taken as the product of the decimal alpha the user wrote. In doubles alpha n
// can land a few ulp above an integer (0.07 x 100 = 7.000000000000001), which would average one
// scenario too many; so a product within 1e-9 n above an integer counts as that integer.
int cvar_count(double alpha, int n);

// The scenarios an aggregate combines: all in index order for the mean, else the costliest
// first (ties by index): one for the worst, cvar_count(alpha, n) for CVaR_alpha.
std::vector<int> aggregated_scenarios(const std::vector<CostTerms>& per_scenario, Aggregate how,
                                      double cvar_alpha);

// Combines per-scenario costs over aggregated_scenarios(), in that order (so the result does not
// depend on which thread flew what): the mean, the worst, or CVaR_alpha, the mean of the worst
// cvar_count(alpha, n). Performance terms are averaged; the constraint and failure penalties keep
// their base once and average their graded parts (see aggregate's comment), which is why the
// weights are needed.
CostTerms aggregate(const std::vector<CostTerms>& per_scenario, Aggregate how, double cvar_alpha,
                    const CostWeights& weights);

}  // namespace quadtune
