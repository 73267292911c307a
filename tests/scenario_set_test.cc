#include "tuner/scenario_set.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/trajectory_spec.h"
#include "tuner/evaluator.h"

namespace quadtune {
namespace {

TEST(ScenarioSet, NominalThenNominalWithSensorNoiseThenHardestCornerThenPerturbedWithinRanges) {
  Scenario base;
  base.disturbances.noise.position_m = 1e-3;
  const PerturbationRanges r;
  const std::vector<Scenario> s = make_scenarios(base, 50, 7, r);
  ASSERT_EQ(s.size(), 50u);
  EXPECT_EQ(scenario_kind(0, r), ScenarioKind::kNominal);
  EXPECT_EQ(s[0].mismatch.mass_scale, 1.0);
  EXPECT_EQ(s[0].disturbances.wind.mean_m_s, Eigen::Vector3d::Zero());
  EXPECT_EQ(s[0].disturbances.noise.rate_rad_s, 0.0);  // The base's noise alone.
  EXPECT_EQ(s[0].seed, base.seed);
  // Scenario 1: the nominal plant, flown with a Crazyflie's sensors.
  EXPECT_EQ(scenario_kind(1, r), ScenarioKind::kNominalWithSensorNoise);
  EXPECT_EQ(s[1].mismatch.mass_scale, 1.0);
  EXPECT_EQ(s[1].disturbances.control_delay_steps, 0);
  EXPECT_EQ(s[1].disturbances.noise.rate_rad_s, crazyflie_sensor_noise().rate_rad_s);
  // Added in quadrature to the base's noise.
  EXPECT_DOUBLE_EQ(s[1].disturbances.noise.position_m,
                   std::hypot(1e-3, crazyflie_sensor_noise().position_m));
  // Scenario 2: the corner of the box with the least authority, with sensor noise.
  EXPECT_EQ(scenario_kind(2, r), ScenarioKind::kHardestCorner);
  EXPECT_EQ(s[2].mismatch.mass_scale, 1 + r.mass);
  EXPECT_EQ(s[2].mismatch.inertia_scale, 1 + r.inertia);
  EXPECT_EQ(s[2].mismatch.thrust_coefficient_scale, 1 - r.thrust_coefficient);
  EXPECT_EQ(s[2].mismatch.moment_coefficient_scale, 1 - r.moment_coefficient);
  EXPECT_EQ(s[2].mismatch.motor_time_constant_scale, 1 + r.motor_time_constant);
  EXPECT_EQ(s[2].disturbances.control_delay_steps, r.max_control_delay_steps);
  EXPECT_EQ(s[2].disturbances.noise.rate_rad_s, s[1].disturbances.noise.rate_rad_s);
  double lowest = 2, highest = 0;
  int delays[2] = {0, 0};
  for (std::size_t i = 3; i < s.size(); ++i) {
    EXPECT_EQ(scenario_kind(static_cast<int>(i), r), ScenarioKind::kPerturbed);
    const PlantMismatch& m = s[i].mismatch;
    EXPECT_GE(m.mass_scale, 1 - r.mass);
    EXPECT_LE(m.mass_scale, 1 + r.mass);
    EXPECT_GE(m.motor_time_constant_scale, 1 - r.motor_time_constant);
    EXPECT_LE(m.motor_time_constant_scale, 1 + r.motor_time_constant);
    EXPECT_LE(s[i].disturbances.wind.mean_m_s.norm(), r.max_wind_m_s + 1e-15);
    EXPECT_EQ(s[i].disturbances.wind.mean_m_s.z(), 0.0);
    EXPECT_LE(s[i].disturbances.wind.gust_intensity_m_s, r.max_gust_intensity_m_s);
    EXPECT_EQ(s[i].disturbances.noise.rate_rad_s, s[1].disturbances.noise.rate_rad_s);
    const int delay = s[i].disturbances.control_delay_steps;
    ASSERT_TRUE(delay == 0 || delay == 1) << delay;
    ++delays[delay];
    lowest = std::min(lowest, m.mass_scale);
    highest = std::max(highest, m.mass_scale);
  }
  EXPECT_LT(lowest, 1 - 0.8 * r.mass);  // The draws spread over the range.
  EXPECT_GT(highest, 1 + 0.8 * r.mass);
  EXPECT_GT(delays[0], 10);  // Both delays are drawn.
  EXPECT_GT(delays[1], 10);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_NE(s[i].seed, s[i - 1].seed);
}

TEST(ScenarioSet, WithoutSensorNoiseTheCornerComesFirstAndWithoutCornerAllAreDrawn) {
  PerturbationRanges r;
  r.sensor_noise = 0.0;
  const std::vector<Scenario> s = make_scenarios(Scenario{}, 3, 7, r);
  EXPECT_EQ(scenario_kind(1, r), ScenarioKind::kHardestCorner);
  EXPECT_EQ(s[1].mismatch.mass_scale, 1 + r.mass);
  EXPECT_EQ(s[1].disturbances.noise.rate_rad_s, 0.0);
  EXPECT_EQ(scenario_kind(2, r), ScenarioKind::kPerturbed);
  r.hardest_corner = false;
  const std::vector<Scenario> drawn = make_scenarios(Scenario{}, 3, 7, r);
  EXPECT_EQ(scenario_kind(1, r), ScenarioKind::kPerturbed);
  EXPECT_NE(drawn[1].mismatch.mass_scale, 1.0);
  EXPECT_NE(drawn[1].mismatch.mass_scale, 1 + r.mass);
  EXPECT_EQ(drawn[2].mismatch.mass_scale, s[2].mismatch.mass_scale);  // The same draw as before.
}

TEST(ScenarioSet, TheValidationStreamHasNoCorner) {
  const PerturbationRanges r;
  const std::vector<Scenario> v = make_scenarios(Scenario{}, 40, 7, r, ScenarioStream::kValidation);
  for (int i = 2; i < 40; ++i) {
    EXPECT_EQ(scenario_kind(i, r, ScenarioStream::kValidation), ScenarioKind::kPerturbed);
    EXPECT_NE(v[i].mismatch.mass_scale, 1 + r.mass) << i;
  }
}

TEST(ScenarioSet, DeterministicFromTheSeedAndPrefixStable) {
  const Scenario base;
  const auto a = make_scenarios(base, 8, 3, {});
  const auto b = make_scenarios(base, 8, 3, {});
  const auto c = make_scenarios(base, 8, 4, {});
  const auto longer = make_scenarios(base, 12, 3, {});
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(a[i].mismatch.mass_scale, b[i].mismatch.mass_scale);
    EXPECT_EQ(a[i].seed, b[i].seed);
    EXPECT_EQ(a[i].mismatch.inertia_scale, longer[i].mismatch.inertia_scale);
    if (i > 2) {  // Past the nominal plants and the corner, which every seed shares.
      EXPECT_NE(a[i].mismatch.mass_scale, c[i].mismatch.mass_scale);
    }
  }
}

// Held-out plants come from streams the training plants never use: the same run seed gives
// another set, with only the nominal plant in common.
TEST(ScenarioSet, ValidationPlantsDifferFromTrainingPlants) {
  const Scenario base;
  const auto training = make_scenarios(base, 16, 3, {});
  const auto validation = make_scenarios(base, 16, 3, {}, ScenarioStream::kValidation);
  EXPECT_EQ(validation[0].seed, training[0].seed);
  for (int i = 1; i < 16; ++i) {
    EXPECT_NE(validation[i].seed, training[i].seed);
    for (int j = 2; j < 16 && i > 1; ++j) {
      EXPECT_NE(validation[i].mismatch.mass_scale, training[j].mismatch.mass_scale);
    }
  }
  EXPECT_EQ(make_scenarios(base, 16, 3, {}, ScenarioStream::kValidation)[5].mismatch.mass_scale,
            validation[5].mismatch.mass_scale);
}

TEST(ScenarioSet, AggregatesMeanWorstAndCvar) {
  CostWeights w;
  w.failure_base = 10.0;
  std::vector<CostTerms> costs(4);
  for (int i = 0; i < 4; ++i) costs[i].tracking = (i + 1) * 1.0;  // 1, 2, 3, 4
  costs[1].failure = 10.5;  // Scenario 1 failed: base 10, graded 0.5; it costs 12.5.
  // The performance terms are averaged; the failure's base counts once, its grade is averaged.
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kMean, 0.25, w).total(),
                   (1 + 2 + 3 + 4) / 4.0 + 10.0 + 0.5 / 4.0);
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kWorst, 0.25, w).total(), 12.5);
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kCvar, 0.5, w).total(),
                   (2 + 4) / 2.0 + 10.0 + 0.5 / 2.0);
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kCvar, 0.25, w).total(), 12.5);
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kCvar, 1.0, w).total(),
                   aggregate(costs, Aggregate::kMean, 0.25, w).total());
  EXPECT_EQ(aggregated_scenarios(costs, Aggregate::kCvar, 0.5), (std::vector<int>{1, 3}));
  EXPECT_EQ(parse_aggregate("worst"), Aggregate::kWorst);
  EXPECT_THROW(parse_aggregate("median"), std::invalid_argument);
}

// One plant of many that violates a constraint (or fails) puts the candidate below every
// candidate within the constraints on all plants, however good its other flights: the ranking of
// tuner/cost.h holds for the aggregate of a set, not only for one flight.
TEST(ScenarioSet, OnePenalisedPlantRanksTheSetBelowEveryCleanSet) {
  const CostWeights w;
  std::vector<CostTerms> clean(8), violating(8), failing(8);
  for (int i = 0; i < 8; ++i) {
    clean[i].tracking = kTermCap;  // As bad as a flight within the constraints can be.
    clean[i].heading = kTermCap;
    clean[i].saturation = kTermCap;
    clean[i].chattering = kTermCap;
    violating[i].tracking = 0.01;
    failing[i].tracking = 0.01;
  }
  violating[5].constraint = w.constraint_base + w.constraint_per_violation * 0.001;
  failing[2].failure = w.failure_base + w.failure_per_unflown * 0.001;
  std::vector<CostTerms> all_violating = violating;
  for (CostTerms& t : all_violating) t.constraint = w.constraint_base + w.constraint_per_violation;
  for (const Aggregate how : {Aggregate::kMean, Aggregate::kWorst, Aggregate::kCvar}) {
    const double c = aggregate(clean, how, 0.25, w).total();
    const double v = aggregate(violating, how, 0.25, w).total();
    const double f = aggregate(failing, how, 0.25, w).total();
    EXPECT_LT(c, v) << to_string(how);
    EXPECT_LT(v, f) << to_string(how);
    EXPECT_LT(aggregate(all_violating, how, 0.25, w).total(), f) << to_string(how);
  }
  // More violating plants cost more.
  std::vector<CostTerms> two = violating;
  two[6].constraint = violating[5].constraint;
  EXPECT_LT(aggregate(violating, Aggregate::kMean, 0.25, w).total(),
            aggregate(two, Aggregate::kMean, 0.25, w).total());
}

TEST(ScenarioSet, CvarCountIsTheExactCeilingOfAlphaTimesN) {
  // alpha as the user writes it, "0.01" ... "0.99", parsed to the nearest double; the exact
  // ceil(k n / 100) in integers. Plain std::ceil(alpha * n) gets 27 of these pairs wrong
  // (0.07 x 100 = 7.000000000000001 averages 8 scenarios).
  for (int k = 1; k <= 99; ++k) {
    const std::string text = fmt::format("0.{:02d}", k);
    const double alpha = std::strtod(text.c_str(), nullptr);
    for (int n = 1; n <= 200; ++n) {
      const int exact = std::max(1, (k * n + 99) / 100);
      ASSERT_EQ(cvar_count(alpha, n), exact) << "alpha " << text << ", n " << n;
    }
  }
  EXPECT_EQ(cvar_count(1.0, 7), 7);
  EXPECT_EQ(cvar_count(1e-6, 7), 1);
  EXPECT_EQ(cvar_count(0.0700001, 100), 8);  // Above 7 by more than rounding: 8.
}

TEST(ScenarioSet, CvarAveragesCvarCountScenarios) {
  std::vector<CostTerms> costs(100);
  for (int i = 0; i < 100; ++i) costs[i].tracking = i;  // The costliest 7 are 93..99.
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kCvar, 0.07, CostWeights{}).total(), 96.0);
}

}  // namespace
}  // namespace quadtune

namespace quadtune {
namespace {

// The perturbed training plants fly the families in turn, each a spec drawn from its family;
// the nominal scenarios and the corner fly the base trajectory.
TEST(ScenarioSet, PerturbedTrainingPlantsFlyTheFamiliesInTurn) {
  PerturbationRanges r;
  r.trajectory_families = {"base:time-scale=0.5..1", "step:dx=-1..1:duration=1..4"};
  const ScenarioSet set = make_scenario_set(Scenario{}, 7, 3, r, ScenarioStream::kTraining);
  ASSERT_EQ(set.scenarios.size(), 7u);
  ASSERT_EQ(set.trajectories.size(), 7u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(set.trajectories[k], "") << k;  // Nominals, corner.
  EXPECT_EQ(set.kinds[2], ScenarioKind::kHardestCorner);
  for (int k = 3; k < 7; ++k) {
    EXPECT_EQ(set.kinds[k], ScenarioKind::kPerturbed);
    const std::string& t = set.trajectories[k];
    EXPECT_EQ(t.rfind(k % 2 == 1 ? "base:time-scale=" : "step:", 0), 0u) << t;
  }
  // The plants are make_scenarios' own; the draws are the seed's alone.
  const std::vector<Scenario> plain = make_scenarios(Scenario{}, 7, 3, r);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(set.scenarios[k].seed, plain[k].seed);
  EXPECT_EQ(make_scenario_set(Scenario{}, 7, 3, r, ScenarioStream::kTraining).trajectories,
            set.trajectories);
  EXPECT_NE(make_scenario_set(Scenario{}, 7, 4, r, ScenarioStream::kTraining).trajectories,
            set.trajectories);
  // A base time scale flies the base trajectory scaled.
  const QuinticTrajectory base = default_trajectory();
  const QuinticTrajectory scaled = scenario_trajectory(base, set.trajectories[3]);
  const double scale = std::stod(set.trajectories[3].substr(16));
  EXPECT_DOUBLE_EQ(scaled.end_time(), base.end_time() * scale);
  EXPECT_EQ(scenario_trajectory(base, "").end_time(), base.end_time());
}

// The validation stream's held-out groups follow its plants: trajectories on the nominal plant,
// then wide plants drawn from the wider box, none of them like training's.
TEST(ScenarioSet, HeldOutGroupsFollowTheValidationPlants) {
  PerturbationRanges r;
  r.trajectory_families = {"circle:segment=1..2", "figure8:size=0.3..0.6"};
  HeldOutGroups held_out;
  held_out.trajectories = 3;
  held_out.families = r.trajectory_families;
  held_out.wide_plants = 4;
  held_out.wide = r;
  held_out.wide.mass = 0.4;
  const ScenarioSet set =
      make_scenario_set(Scenario{}, 5, 9, r, ScenarioStream::kValidation, held_out);
  ASSERT_EQ(set.scenarios.size(), 12u);
  // The validation plants themselves fly the base: families are for training and the groups.
  for (int k = 0; k < 5; ++k) EXPECT_EQ(set.trajectories[k], "");
  for (int k = 5; k < 8; ++k) {
    EXPECT_EQ(set.kinds[k], ScenarioKind::kHeldOutTrajectory);
    EXPECT_EQ(set.scenarios[k].mismatch.mass_scale, 1.0);  // The nominal plant.
    EXPECT_EQ(set.trajectories[k].rfind(k % 2 == 1 ? "circle:" : "figure8:", 0), 0u);
  }
  bool beyond_training_box = false;
  for (int k = 8; k < 12; ++k) {
    EXPECT_EQ(set.kinds[k], ScenarioKind::kWidePlant);
    const double mass = set.scenarios[k].mismatch.mass_scale;
    EXPECT_GE(mass, 0.6);
    EXPECT_LE(mass, 1.4);
    beyond_training_box = beyond_training_box || std::abs(mass - 1.0) > r.mass;
    EXPECT_GT(set.scenarios[k].disturbances.noise.position_m, 0.0);  // Sensor noise.
  }
  EXPECT_TRUE(beyond_training_box);
  // A training set holds no held-out groups.
  EXPECT_EQ(make_scenario_set(Scenario{}, 5, 9, r, ScenarioStream::kTraining).scenarios.size(), 5u);
}

TEST(ScenarioSet, BadFamiliesAreNamed) {
  EXPECT_NO_THROW(validate_trajectory_families({"base", "base:time-scale=0.5..2"}));
  try {
    validate_trajectory_families({"base:dx=1"});
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("takes time-scale only"), std::string::npos) << e.what();
  }
  EXPECT_THROW(validate_trajectory_families({"step:duration=4..1"}), std::invalid_argument);
  HeldOutGroups g;
  g.trajectories = 2;
  EXPECT_THROW(validate(g), std::invalid_argument);  // Nothing to draw them from.
}

}  // namespace
}  // namespace quadtune

namespace quadtune {
namespace {

// Each scenario flies its own trajectory, and the reference scales are the reference's RMS
// error there (a tenth of the fixed scale at least; the fixed scale where it fails).
TEST(ScenarioSet, ScenariosFlyTheirTrajectoriesAndTheReferenceSetsTheirScales) {
  TuningProblem p;
  p.options.hold_s = 1.0;
  p.scenarios = make_scenarios(Scenario{}, 3, 1, PerturbationRanges{});
  p.scenario_trajectories = {trajectory_from_spec("step:dx=0.5:duration=2:takeoff=2:settle=1"),
                             trajectory_from_spec("step:dx=0:duration=1:takeoff=3:settle=0"),
                             trajectory_from_spec("step:dx=1:duration=0.2:takeoff=2:settle=1")};
  Evaluator evaluator(p, 1);
  const std::vector<RolloutResult> flights = evaluator.fly_batch({published_gains()}, 0);
  for (int k = 0; k < 3; ++k) {
    const RolloutResult alone =
        fly({p.model, published_gains(), p.scenario_trajectories[k], p.scenarios[k], p.options});
    EXPECT_EQ(flights[k].metrics.rms_position_error_m, alone.metrics.rms_position_error_m) << k;
    EXPECT_EQ(flights[k].flight_duration_s, p.scenario_trajectories[k].end_time() + 1.0);
  }
  const std::vector<double> scales = reference_tracking_scales(p, published_gains(), 2);
  ASSERT_EQ(scales.size(), 3u);
  const double floor = kReferenceScaleFloor * p.weights.tracking_scale_m;
  for (int k = 0; k < 3; ++k) {
    const double rms = flights[k].metrics.rms_position_error_m;
    if (flights[k].status == RolloutStatus::kOk) {
      EXPECT_EQ(scales[k], std::max(rms, floor)) << k;
    } else {
      EXPECT_EQ(scales[k], p.weights.tracking_scale_m) << k;
    }
  }
  EXPECT_EQ(scales[1], floor);  // A hover tracked to well under the floor.
  // Priced with the scales, each scenario's tracking term is the weight times its RMS ratio.
  p.tracking_scales_m = scales;
  Evaluator scaled(p, 1);
  const Evaluation e = scaled.evaluate({published_gains()}, 0).front();
  double expected = 0.0;
  for (int k = 0; k < 3; ++k) {
    expected += p.weights.tracking * flights[k].metrics.rms_position_error_m / scales[k];
  }
  EXPECT_NEAR(e.terms.tracking, expected / 3.0, 1e-12);
  p.tracking_scales_m = {1.0};
  EXPECT_THROW(Evaluator(p, 1), std::invalid_argument);  // One scale per scenario.
}

}  // namespace
}  // namespace quadtune
