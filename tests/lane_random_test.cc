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

// The definition of a seed's deviates, written out one pair at a time: pair p is the
// normal_pair() of substream p mod 8 (LaneRandom seeded with the seed at substream j).
class SeedDeviates {
 public:
  explicit SeedDeviates(std::uint64_t seed) {
    for (int j = 0; j < LaneNormals<double>::kSubstreams; ++j) substreams_.emplace_back(&seed, j);
  }
  double next() {
    if (pending_.empty()) {
      double a, b;
      substreams_[pair_++ % substreams_.size()].normal_pair(a, b);
      pending_.push_back(a);
      pending_.push_back(b);
    }
    const double x = pending_.front();
    pending_.pop_front();
    return x;
  }

 private:
  std::vector<LaneRandom<double>> substreams_;
  std::size_t pair_ = 0;
  std::deque<double> pending_;
};

TEST(LaneRandom, SubstreamZeroIsTheSeedsOwnStream) {
  const std::uint64_t seed = 9;
  LaneRandom<double> plain(&seed), zero(&seed, 0), one(&seed, 1);
  const auto wide = LaneRandom<Lanes<8>>::substreams_of(seed);
  EXPECT_EQ(plain.next_bits(), zero.next_bits());
  auto lanes = wide;
  const auto bits = lanes.next_bits();
  LaneRandom<double> again(&seed, 0), first(&seed, 1);
  EXPECT_EQ(bits[0], again.next_bits());
  EXPECT_EQ(bits[1], first.next_bits());
  EXPECT_NE(one.next_bits(), LaneRandom<double>(&seed).next_bits());
}

// LaneNormals hands lane i its seed's deviates, five at a time here (so that calls straddle the
// blocks of 96 and take the one-by-one path there): for lanes with different seeds (substream j
// of every lane in one vector) and with one seed (one set of substreams, drawn once).
template <int W>
void expect_lane_normals_follow_their_seeds(bool one_seed) {
  std::uint64_t seeds[W];
  for (int l = 0; l < W; ++l) seeds[l] = one_seed ? 5 : 1 + l % 3;
  LaneNormals<Lanes<W>> batch(seeds);
  std::vector<SeedDeviates> alone;
  for (int l = 0; l < W; ++l) alone.emplace_back(seeds[l]);
  for (int i = 0; i < 1000; ++i) {
    Lanes<W> x[5];
    batch.next(x);
    for (int l = 0; l < W; ++l) {
      for (int k = 0; k < 5; ++k) {
        ASSERT_EQ(x[k][l], alone[l].next()) << "draw " << i << " lane " << l;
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
  SeedDeviates expected(seed);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(normals.next(), expected.next()) << i;
}

// The interleaved stream is a standard normal sequence: its moments, and no correlation between
// neighbours (which come from different substreams within a round and from one substream across
// rounds).
TEST(LaneNormals, TheInterleavedStreamIsStandardNormalAndUncorrelated) {
  const std::uint64_t seed = 3;
  LaneNormals<double> normals(&seed);
  const int n = 400000;
  std::vector<double> x(n);
  for (double& v : x) v = normals.next();
  double mean = 0, var = 0;
  for (double v : x) mean += v;
  mean /= n;
  for (double v : x) var += (v - mean) * (v - mean);
  var /= n;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / n));
  for (const int lag : {1, 2, 15, 16, 17}) {
    double c = 0;
    for (int i = 0; i + lag < n; ++i) c += (x[i] - mean) * (x[i + lag] - mean);
    EXPECT_NEAR(c / (n - lag) / var, 0.0, 5.0 / std::sqrt(n)) << "lag " << lag;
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
