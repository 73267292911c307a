#include "tuner/scenario_set.h"

#include <algorithm>
#include <cstdlib>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace quadtune {
namespace {

TEST(ScenarioSet, FirstIsNominalOthersPerturbedWithinRanges) {
  Scenario base;
  base.disturbances.noise.position_m = 1e-3;
  const PerturbationRanges r;
  const std::vector<Scenario> s = make_scenarios(base, 50, 7, r);
  ASSERT_EQ(s.size(), 50u);
  EXPECT_EQ(s[0].mismatch.mass_scale, 1.0);
  EXPECT_EQ(s[0].disturbances.wind.mean_m_s, Eigen::Vector3d::Zero());
  double lowest = 2, highest = 0;
  for (std::size_t i = 1; i < s.size(); ++i) {
    const PlantMismatch& m = s[i].mismatch;
    EXPECT_GE(m.mass_scale, 1 - r.mass);
    EXPECT_LE(m.mass_scale, 1 + r.mass);
    EXPECT_GE(m.motor_time_constant_scale, 1 - r.motor_time_constant);
    EXPECT_LE(m.motor_time_constant_scale, 1 + r.motor_time_constant);
    EXPECT_LE(s[i].disturbances.wind.mean_m_s.norm(), r.max_wind_m_s + 1e-15);
    EXPECT_EQ(s[i].disturbances.wind.mean_m_s.z(), 0.0);
    EXPECT_LE(s[i].disturbances.wind.gust_intensity_m_s, r.max_gust_intensity_m_s);
    EXPECT_EQ(s[i].disturbances.noise.position_m, 1e-3);  // The base's noise is kept.
    lowest = std::min(lowest, m.mass_scale);
    highest = std::max(highest, m.mass_scale);
  }
  EXPECT_LT(lowest, 0.9);  // The draws spread over the range.
  EXPECT_GT(highest, 1.1);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_NE(s[i].seed, s[i - 1].seed);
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
    if (i > 0) {
      EXPECT_NE(a[i].mismatch.mass_scale, c[i].mismatch.mass_scale);
    }
  }
}

TEST(ScenarioSet, AggregatesMeanWorstAndCvar) {
  std::vector<CostTerms> costs(4);
  for (int i = 0; i < 4; ++i) costs[i].tracking = (i + 1) * 1.0;  // 1, 2, 3, 4
  costs[1].failure = 10.0;                                        // scenario 1 costs 12
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kMean, 0.25).total(), (1 + 12 + 3 + 4) / 4.0);
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kWorst, 0.25).total(), 12.0);
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kCvar, 0.5).total(), (12 + 4) / 2.0);
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kCvar, 0.25).total(), 12.0);
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kCvar, 1.0).total(),
                   aggregate(costs, Aggregate::kMean, 0.25).total());
  EXPECT_EQ(parse_aggregate("worst"), Aggregate::kWorst);
  EXPECT_THROW(parse_aggregate("median"), std::invalid_argument);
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
  EXPECT_DOUBLE_EQ(aggregate(costs, Aggregate::kCvar, 0.07).total(), 96.0);
}

}  // namespace
}  // namespace quadtune
