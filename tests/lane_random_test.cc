#include "core/lane_random.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

#include <gtest/gtest.h>

#include "sim/disturbances.h"

namespace quadtune {
namespace {

// The standard normal CDF.
double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

std::vector<double> draw_normals(std::uint64_t seed, int n) {
  LaneRandom<double> random(&seed);
  std::vector<double> x(n);
  for (int i = 0; i < n; i += 2) random.normal_pair(x[i], x[i + 1]);
  return x;
}

TEST(LaneRandom, NormalsHaveTheMomentsOfAStandardNormal) {
  constexpr int n = 1000000;
  double sum = 0, sum2 = 0, sum3 = 0, sum4 = 0, beyond_3 = 0, beyond_5 = 0;
  for (const double x : draw_normals(17, n)) {
    sum += x;
    sum2 += x * x;
    sum3 += x * x * x;
    sum4 += x * x * x * x;
    beyond_3 += std::abs(x) > 3.0;
    beyond_5 += std::abs(x) > 5.0;
  }
  // Standard errors at n = 1e6: mean 1e-3, variance 1.4e-3, skewness 2.4e-3, kurtosis 5e-3.
  EXPECT_NEAR(sum / n, 0.0, 5e-3);
  EXPECT_NEAR(sum2 / n, 1.0, 7e-3);
  EXPECT_NEAR(sum3 / n, 0.0, 1.2e-2);
  EXPECT_NEAR(sum4 / n, 3.0, 3e-2);
  EXPECT_NEAR(beyond_3 / n, 0.0026998, 3e-4);  // Two-sided tail beyond 3 sigma.
  EXPECT_LE(beyond_5, 6.0);                    // 0.57 expected.
}

// Kolmogorov-Smirnov against the normal CDF: sqrt(n) D exceeds 1.63 with probability 0.01.
TEST(LaneRandom, NormalsPassKolmogorovSmirnov) {
  constexpr int n = 1000000;
  std::vector<double> x = draw_normals(23, n);
  std::sort(x.begin(), x.end());
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    const double cdf = normal_cdf(x[i]);
    d = std::max({d, (i + 1.0) / n - cdf, cdf - static_cast<double>(i) / n});
  }
  EXPECT_LT(std::sqrt(n) * d, 1.63);
}

// Chi-square over 200 bins of equal probability, so that the tails are binned as finely as the
// centre: at 199 degrees of freedom it exceeds 249.4 with probability 0.01.
TEST(LaneRandom, NormalsPassChiSquareOnEquiprobableBins) {
  constexpr int n = 2000000, bins = 200;
  std::vector<double> count(bins, 0.0);
  for (const double x : draw_normals(29, n)) {
    count[std::min(bins - 1, static_cast<int>(normal_cdf(x) * bins))] += 1.0;
  }
  double chi2 = 0.0;
  const double expected = static_cast<double>(n) / bins;
  for (const double c : count) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 249.4);
}

// The two members of a pair are independent: their correlation, and that of their squares
// (zero for independent normals, not for merely uncorrelated ones), vanish.
TEST(LaneRandom, PairsAreIndependent) {
  constexpr int n = 1000000;
  const std::vector<double> x = draw_normals(31, 2 * n);
  double product = 0.0, squares = 0.0;
  for (int i = 0; i < 2 * n; i += 2) {
    product += x[i] * x[i + 1];
    squares += (x[i] * x[i] - 1.0) * (x[i + 1] * x[i + 1] - 1.0);
  }
  EXPECT_NEAR(product / n, 0.0, 5e-3);        // Standard error 1e-3.
  EXPECT_NEAR(squares / n / 2.0, 0.0, 5e-3);  // Standard error 1e-3 (variance of x^2 is 2).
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

template <int W>
void expect_lanes_are_their_own_streams() {
  std::uint64_t seeds[W];
  for (int l = 0; l < W; ++l) seeds[l] = 1 + l % 3;  // Lanes 0 and 3 share a seed.
  LaneRandom<Lanes<W>> lanes(seeds);
  std::vector<LaneRandom<double>> alone;
  for (int l = 0; l < W; ++l) alone.emplace_back(&seeds[l]);
  for (int i = 0; i < 1000; ++i) {
    Lanes<W> a, b;
    lanes.normal_pair(a, b);
    const Lanes<W> u = lanes.uniform();
    for (int l = 0; l < W; ++l) {
      double x, y;
      alone[l].normal_pair(x, y);
      ASSERT_EQ(a[l], x) << "draw " << i << " lane " << l;
      ASSERT_EQ(b[l], y) << "draw " << i << " lane " << l;
      ASSERT_EQ(u[l], alone[l].uniform()) << "draw " << i << " lane " << l;
    }
    EXPECT_EQ(a[0], a[3]);  // Same seed, same stream.
    EXPECT_NE(a[0], a[1]);
  }
}

TEST(LaneRandom, EachLaneIsItsOwnStream) {
  expect_lanes_are_their_own_streams<4>();
  expect_lanes_are_their_own_streams<8>();
}

// LaneNormals hands lane i the deviates of LaneRandom seeded with seeds[i], in normal_pair()'s
// order, three at a time here (blocks of 96 do not split evenly): for lanes with different seeds
// (a stream per lane) and with one seed (one stream, drawn once).
template <int W>
void expect_lane_normals_follow_their_seeds(bool one_seed) {
  std::uint64_t seeds[W];
  for (int l = 0; l < W; ++l) seeds[l] = one_seed ? 5 : 1 + l % 3;
  LaneNormals<Lanes<W>> batch(seeds);
  std::vector<LaneRandom<double>> alone;
  for (int l = 0; l < W; ++l) alone.emplace_back(&seeds[l]);
  std::deque<double> expected[W];  // Lane l's deviates, drawn in pairs, not yet compared.
  for (int i = 0; i < 1000; ++i) {
    Lanes<W> x[3];
    batch.next(x);
    for (int l = 0; l < W; ++l) {
      while (expected[l].size() < 3) {
        double a, b;
        alone[l].normal_pair(a, b);
        expected[l].push_back(a);
        expected[l].push_back(b);
      }
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(x[k][l], expected[l].front()) << "draw " << i << " lane " << l;
        expected[l].pop_front();
      }
    }
  }
}

TEST(LaneNormals, EachLaneGetsItsSeedsDeviates) {
  for (const bool one_seed : {false, true}) {
    expect_lane_normals_follow_their_seeds<4>(one_seed);
    expect_lane_normals_follow_their_seeds<8>(one_seed);
  }
  // A lone flight's.
  const std::uint64_t seed = 11;
  LaneNormals<double> normals(&seed);
  LaneRandom<double> random(&seed);
  for (int i = 0; i < 500; ++i) {
    double a, b;
    random.normal_pair(a, b);
    ASSERT_EQ(normals.next(), a);
    ASSERT_EQ(normals.next(), b);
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
