// Faults in a flight end it with a status and a finite, graded cost, and never poison a search:
// each failure reason driven through a real rollout and through the cost, and optimisers run over
// a region where every flight fails.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/rollout.h"
#include "tuner/cost.h"
#include "tuner/evaluator.h"
#include "tuner/search_space.h"
#include "tuner/tune.h"

namespace quadtune {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Flight {
  std::string name;
  PlantKind plant = PlantKind::kCrazyS;
  Gains gains = published_gains();
  std::vector<Waypoint> waypoints;
  PlantMismatch mismatch;
  OdometryNoise noise;
  RolloutStatus status;
  FailureReason reason;
};

RolloutResult fly_flight(const Flight& f) {
  const VehicleParams model = crazyflie2();
  const QuinticTrajectory trajectory(f.waypoints);
  Scenario scenario;
  scenario.plant = f.plant;
  scenario.mismatch = f.mismatch;
  scenario.disturbances.noise = f.noise;
  const SimulationOptions options;
  return fly({model, f.gains, trajectory, scenario, options});
}

// Inputs found by flying the CLI (quadtune simulate) until each fault showed. No input the CLI
// accepts makes the state non-finite (the controller's clamp keeps the commands finite, so the
// state stays bounded until a limit ends the flight), so that one is a NaN plant parameter,
// which every entry point of the CLI refuses, given to fly() directly.
std::vector<Flight> faults() {
  std::vector<Flight> flights;
  Flight f;
  f.name = "position_error: too heavy to hold height on the design plant (no ground), falls 2 m";
  f.plant = PlantKind::kDesign;
  f.waypoints = {{0.0, {0.0, 0.0, 1.0}}, {5.0, {0.0, 0.0, 1.0}}};
  f.mismatch.mass_scale = 5.0;
  f.status = RolloutStatus::kDiverged;
  f.reason = FailureReason::kPositionError;
  flights.push_back(f);

  f = {};
  f.name = "tilt: no roll and pitch switching gains, rate noise tips it over";
  f.gains.k = {15.0, 0.0, 0.0, 10.0};
  f.gains.lambda[1] = 0.0;
  f.waypoints = {{0.0, {0.0, 0.0, 1.0}}, {5.0, {0.0, 0.0, 1.0}}};
  // At 0.2 rad/s it tilts past 80 degrees at 2.89 s (seed 0; so do five of the seeds 0-5, the
  // sixth pins every rotor first). At 0.1 it tilted with the noise generator's earlier draws,
  // and pins the rotors first (rotor_runaway at 4.47 s) with today's.
  f.noise.rate_rad_s = 0.2;
  f.status = RolloutStatus::kDiverged;
  f.reason = FailureReason::kTilt;
  flights.push_back(f);

  f = {};
  f.name = "ground_impact: three times the mass, starting 1 m up on the CrazyS plant";
  f.waypoints = {{0.0, {0.0, 0.0, 1.0}}, {5.0, {0.0, 0.0, 1.0}}};
  f.mismatch.mass_scale = 3.0;
  f.status = RolloutStatus::kDiverged;
  f.reason = FailureReason::kGroundImpact;
  flights.push_back(f);

  f = {};
  f.name = "landed: a tenth too heavy, sinks from 0.3 m and touches down gently mid-flight";
  f.waypoints = {{0.0, {0.0, 0.0, 0.3}}, {5.0, {0.0, 0.0, 0.3}}};
  f.gains.k[0] = 0.0;  // No z feedback, so the missing thrust is never made up.
  f.gains.lambda[0] = 0.0;
  f.mismatch.mass_scale = 1.1;
  f.status = RolloutStatus::kDiverged;
  f.reason = FailureReason::kLanded;
  flights.push_back(f);

  f = {};
  f.name = "rotor_runaway: five times the mass cannot climb, every rotor pinned at its limit";
  f.waypoints = {{0.0, {0.0, 0.0, 0.0}}, {5.0, {0.0, 0.0, 0.3}}};
  f.mismatch.mass_scale = 5.0;
  f.status = RolloutStatus::kDiverged;
  f.reason = FailureReason::kRotorRunaway;
  flights.push_back(f);

  f = {};
  f.name = "non_finite: a NaN plant inertia (refused by the CLI) turns the state into NaN";
  f.plant = PlantKind::kDesign;
  f.mismatch.inertia_scale = kNaN;
  f.waypoints = {{0.0, {0.0, 0.0, 1.0}}, {2.0, {1.0, 0.0, 1.0}}};
  f.status = RolloutStatus::kNonFinite;
  f.reason = FailureReason::kNonFinite;
  flights.push_back(f);
  return flights;
}

void expect_finite_failure_cost(const RolloutResult& r, const CostWeights& w,
                                const std::string& what) {
  const CostTerms t = cost_terms(r, w);
  for (const double term : {t.tracking, t.heading, t.saturation, t.chattering, t.failure}) {
    EXPECT_TRUE(std::isfinite(term)) << what;
    EXPECT_GE(term, 0.0) << what;
  }
  EXPECT_LE(t.tracking, kTermCap) << what;
  EXPECT_LE(t.chattering, kTermCap) << what;
  // Below every finished flight (at most 4 kTermCap), above none of the failures' bounds.
  EXPECT_GE(t.failure, w.failure_base) << what;
  EXPECT_LE(t.failure, w.failure_base + w.failure_per_unflown) << what;
  EXPECT_GT(t.total(), 4 * kTermCap) << what;
}

TEST(RolloutFaults, EachFaultEndsTheFlightWithItsStatusAndAFiniteCost) {
  const CostWeights weights;
  for (const Flight& f : faults()) {
    const RolloutResult r = fly_flight(f);
    EXPECT_EQ(r.status, f.status) << f.name << ": " << to_string(r.status);
    EXPECT_EQ(r.reason, f.reason) << f.name << ": " << to_string(r.reason);
    EXPECT_GT(r.failure_time_s, 0.0) << f.name;
    EXPECT_LT(r.failure_time_s, r.flight_duration_s) << f.name;
    EXPECT_LE(r.metrics.flown_time_s, r.flight_duration_s) << f.name;
    expect_finite_failure_cost(r, weights, f.name);
    // Graded: the failure term prices the unflown share.
    const double unflown = 1.0 - r.metrics.flown_time_s / r.flight_duration_s;
    EXPECT_NEAR(cost_terms(r, weights).failure,
                weights.failure_base + weights.failure_per_unflown * unflown, 1e-9)
        << f.name;
  }
}

TEST(RolloutFaults, ANonFiniteResultStillCostsAFiniteCappedPenalty) {
  // What a rollout that broke down might report: every metric NaN or infinite.
  RolloutResult r;
  r.status = RolloutStatus::kNonFinite;
  r.reason = FailureReason::kNonFinite;
  r.failure_time_s = 1.0;
  r.flight_duration_s = 10.0;
  r.metrics.rms_position_error_m = kNaN;
  r.metrics.rms_yaw_error_rad = kInf;
  r.metrics.saturation_fraction = -kInf;
  r.metrics.chattering_rad_s2 = kNaN;
  r.metrics.flown_time_s = kNaN;
  const CostWeights weights;
  const CostTerms t = cost_terms(r, weights);
  EXPECT_EQ(t.tracking, weights.tracking * kTermCap);  // NaN counts as the worst.
  EXPECT_EQ(t.heading, weights.heading * kTermCap);
  EXPECT_EQ(t.saturation, 0.0);
  EXPECT_EQ(t.chattering, weights.chattering * kTermCap);
  EXPECT_EQ(t.failure, weights.failure_base + weights.failure_per_unflown);  // Nothing flown.
  EXPECT_TRUE(std::isfinite(t.total()));
  // The largest weights the CLI accepts still give a finite cost.
  CostWeights heavy;
  heavy.tracking = heavy.heading = heavy.saturation = heavy.chattering = 1e6;
  heavy.failure_base = heavy.failure_per_unflown = 1e9;
  heavy.tracking_scale_m = 1e-300;
  EXPECT_TRUE(std::isfinite(cost_terms(r, heavy).total()));
}

// The published set on the design plant diverges (tilt) at a time that grows with kd: a region
// where every flight fails, graded by how far it got.
TuningProblem failing_problem(int scenarios, Aggregate aggregate) {
  TuningProblem p;
  p.options.hold_s = 0.0;
  Scenario base;
  base.plant = PlantKind::kDesign;
  p.scenarios = make_scenarios(base, scenarios, 7, {});
  p.aggregate = aggregate;
  return p;
}

SearchSpace kd_space(double lo, double hi) {
  GainBounds bounds = default_gain_bounds();
  bounds.lower[1] = lo;
  bounds.upper[1] = hi;
  std::array<bool, kGainCount> free{};
  free[gain_index("kd")] = true;
  return SearchSpace(bounds, free, true, published_gains());
}

TEST(RolloutFaults, FailuresRankByHowFarTheyFlew) {
  const TuningProblem problem = failing_problem(1, Aggregate::kMean);
  Evaluator evaluator(problem, 2);
  std::vector<Gains> candidates;
  for (const double kd : {0.1, 0.3, 0.6, 1.0, 1.2}) {
    Gains g = published_gains();
    g.kd = kd;
    candidates.push_back(g);
  }
  const std::vector<RolloutResult> flights = evaluator.fly_batch(candidates, 0);
  for (std::size_t i = 0; i < flights.size(); ++i) {
    ASSERT_NE(flights[i].status, RolloutStatus::kOk) << "kd " << candidates[i].kd;
    expect_finite_failure_cost(flights[i], problem.weights, "kd sweep");
    if (i > 0) {
      // Later failures cost less.
      EXPECT_GT(flights[i].failure_time_s, flights[i - 1].failure_time_s);
      EXPECT_LT(cost_terms(flights[i], problem.weights).total(),
                cost_terms(flights[i - 1], problem.weights).total());
    }
  }
}

struct Collect : TuneObserver {
  std::vector<Evaluation> evaluations;
  void on_evaluation(long, const Gains&, const Evaluation& e) override { evaluations.push_back(e); }
};

TEST(RolloutFaults, OptimisersOverARegionOfFailuresStayFiniteAndRanked) {
  struct Run {
    const char* algorithm;
    int scenarios;
    Aggregate aggregate;
  };
  for (const Run& run : {Run{"cmaes", 1, Aggregate::kMean}, Run{"random", 1, Aggregate::kMean},
                         Run{"bobyqa", 1, Aggregate::kMean}, Run{"cmaes", 3, Aggregate::kWorst},
                         Run{"sbplx", 2, Aggregate::kCvar}}) {
    const TuningProblem problem = failing_problem(run.scenarios, run.aggregate);
    Evaluator evaluator(problem, 2);
    const SearchSpace space = kd_space(0.1, 1.2);
    TuneSettings settings;
    settings.algorithm = run.algorithm;
    settings.budget_rollouts = 40 * run.scenarios;
    Collect collect;
    const TuneOutcome out = run_tune(evaluator, space, settings, collect);
    const std::string what = std::string(run.algorithm) + " x" + std::to_string(run.scenarios);
    ASSERT_FALSE(collect.evaluations.empty()) << what;
    double lowest = kInf, highest = 0.0;
    for (const Evaluation& e : collect.evaluations) {
      EXPECT_TRUE(std::isfinite(e.cost)) << what;
      EXPECT_GT(e.cost, 4 * kTermCap) << what;  // Every one failed...
      EXPECT_GE(e.failed_flights, 1) << what;
      lowest = std::min(lowest, e.cost);
      highest = std::max(highest, e.cost);
    }
    EXPECT_LT(lowest, highest) << what;  // ...and they are told apart.
    EXPECT_EQ(out.best.cost, lowest) << what;
    EXPECT_TRUE(std::isfinite(out.search.best_cost)) << what;
    // The search climbs toward the longer flights: kd near its upper bound.
    EXPECT_GT(out.best.gains.kd, 1.0) << what << ": best kd " << out.best.gains.kd;
  }
}

}  // namespace
}  // namespace quadtune
