#include "core/lane_random.h"

#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "sim/disturbances.h"

namespace quadtune {
namespace {

TEST(LaneRandom, NormalsHaveTheMomentsOfAStandardNormal) {
  const std::uint64_t seed = 17;
  LaneRandom<double> random(&seed);
  constexpr int kPairs = 500000;
  double sum = 0, sum2 = 0, sum3 = 0, sum4 = 0, beyond_3 = 0;
  for (int i = 0; i < kPairs; ++i) {
    double a, b;
    random.normal_pair(a, b);
    for (const double x : {a, b}) {
      sum += x;
      sum2 += x * x;
      sum3 += x * x * x;
      sum4 += x * x * x * x;
      beyond_3 += std::abs(x) > 3.0;
    }
  }
  const double n = 2.0 * kPairs;
  // Standard errors at n = 1e6: mean 1e-3, variance 1.4e-3, skewness 2.4e-3, kurtosis 5e-3.
  EXPECT_NEAR(sum / n, 0.0, 5e-3);
  EXPECT_NEAR(sum2 / n, 1.0, 7e-3);
  EXPECT_NEAR(sum3 / n, 0.0, 1.2e-2);
  EXPECT_NEAR(sum4 / n, 3.0, 3e-2);
  EXPECT_NEAR(beyond_3 / n, 0.0026998, 3e-4);  // Two-sided tail beyond 3 sigma.
}

TEST(LaneRandom, UniformsStayInsideTheOpenClosedInterval) {
  const std::uint64_t seed = 3;
  LaneRandom<double> random(&seed);
  double lo = 1.0, hi = 0.0, sum = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double u = random.uniform();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_GT(lo, 0.0);
  EXPECT_LE(hi, 1.0);
  EXPECT_NEAR(sum / 200000, 0.5, 3e-3);
}

TEST(LaneRandom, EachLaneIsItsOwnStream) {
  const std::uint64_t seeds[4] = {1, 2, 3, 1};
  LaneRandom<Lanes<4>> lanes(seeds);
  LaneRandom<double> alone_1(&seeds[0]);
  LaneRandom<double> alone_3(&seeds[2]);
  for (int i = 0; i < 1000; ++i) {
    Lanes<4> a, b;
    lanes.normal_pair(a, b);
    double x, y;
    alone_1.normal_pair(x, y);
    EXPECT_EQ(a[0], x);
    EXPECT_EQ(b[0], y);
    EXPECT_EQ(a[3], x);  // Same seed, same stream.
    alone_3.normal_pair(x, y);
    EXPECT_EQ(a[2], x);
    EXPECT_NE(a[0], a[1]);
  }
}

TEST(GustField, StationaryWithTheConfiguredVarianceAndCorrelation) {
  WindConfig config;
  config.mean_m_s = {0.1, 0.0, 0.0};
  config.gust_intensity_m_s = 0.2;
  config.gust_time_constant_s = 0.5;
  const WindConfig* configs[1] = {&config};
  const std::uint64_t seed = 9;
  GustField<double> field(configs, 1e-3, &seed);
  constexpr int kSteps = 2000000;  // 2000 s, 4000 correlation times.
  double sum = 0, sum2 = 0, lag = 0, previous = 0;
  for (int k = 0; k < kSteps; ++k) {
    const double g = field.next()[0] - 0.1;
    sum += g;
    sum2 += g * g;
    if (k > 0) lag += g * previous;
    previous = g;
  }
  const double var = sum2 / kSteps - (sum / kSteps) * (sum / kSteps);
  EXPECT_NEAR(std::sqrt(var), 0.2, 0.01);
  EXPECT_NEAR(sum / kSteps, 0.0, 0.01);
  // One-step correlation exp(-h / tau).
  EXPECT_NEAR(lag / (kSteps - 1) / (sum2 / kSteps), std::exp(-1e-3 / 0.5), 1e-3);
}

TEST(GustField, WithoutGustsTheWindIsExactlyTheMean) {
  WindConfig calm;
  calm.mean_m_s = {-0.0, 0.3, 0.0};
  WindConfig gusty = calm;
  gusty.gust_intensity_m_s = 0.1;
  const WindConfig* configs[4] = {&calm, &gusty, &calm, &gusty};
  const std::uint64_t seeds[4] = {1, 2, 3, 4};
  GustField<Lanes<4>> field(configs, 1e-3, seeds);
  for (int k = 0; k < 100; ++k) {
    const Vec3<Lanes<4>> w = field.next();
    EXPECT_EQ(w[1][0], 0.3);
    EXPECT_TRUE(std::signbit(w[0][0]));  // Not even the sign of a zero changes.
    EXPECT_NE(w[1][1], 0.3);
  }
}

}  // namespace
}  // namespace quadtune
