#include "tuner/scenario_set.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace quadtune {
namespace {

TEST(ScenarioSet, NominalThenNominalWithSensorNoiseThenPerturbedWithinRanges) {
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
  double lowest = 2, highest = 0;
  int delays[2] = {0, 0};
  for (std::size_t i = 2; i < s.size(); ++i) {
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

TEST(ScenarioSet, WithoutSensorNoiseEveryScenarioButTheFirstIsPerturbed) {
  PerturbationRanges r;
  r.sensor_noise = 0.0;
  const std::vector<Scenario> s = make_scenarios(Scenario{}, 3, 7, r);
  EXPECT_EQ(scenario_kind(1, r), ScenarioKind::kPerturbed);
  EXPECT_NE(s[1].mismatch.mass_scale, 1.0);
  EXPECT_EQ(s[1].disturbances.noise.rate_rad_s, 0.0);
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
    if (i > 1) {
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
