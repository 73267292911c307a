#include "core/lane_math.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "core/scalar.h"

namespace quadtune {
namespace {

// Distance in units in the last place between two doubles of the same sign.
double ulp_error(double actual, double expected) {
  if (actual == expected) return 0.0;
  if (expected == 0.0) return std::abs(actual) / std::ldexp(1.0, -1074);
  return std::abs(actual - expected) / std::abs(std::nextafter(expected, 2 * expected) - expected);
}

template <typename F, typename G>
double worst_ulp(F ours, G reference, double lo, double hi, int n, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = u(engine);
    worst = std::max(worst, ulp_error(ours(x), reference(x)));
  }
  return worst;
}

TEST(LaneMath, SineAndCosineWithinTwoUlp) {
  auto s = [](double x) { return math::sin(x); };
  auto c = [](double x) { return math::cos(x); };
  auto ss = [](double x) { return std::sin(x); };
  auto cc = [](double x) { return std::cos(x); };
  EXPECT_LE(worst_ulp(s, ss, -4.0, 4.0, 200000, 1), 2.0);
  EXPECT_LE(worst_ulp(c, cc, -4.0, 4.0, 200000, 2), 2.0);
  // Far from the origin the quadrant reduction carries the accuracy (absolute, near zeros).
  for (double x = -1e4; x < 1e4; x += 0.37) {
    EXPECT_NEAR(math::sin(x), std::sin(x), 1e-15) << x;
    EXPECT_NEAR(math::cos(x), std::cos(x), 1e-15) << x;
  }
  EXPECT_EQ(math::sin(0.0), 0.0);
  EXPECT_EQ(math::cos(0.0), 1.0);
  EXPECT_TRUE(std::isnan(math::sin(std::numeric_limits<double>::quiet_NaN())));
}

TEST(LaneMath, ArcTangentsWithinThreeUlp) {
  auto a = [](double x) { return math::atan(x); };
  auto aa = [](double x) { return std::atan(x); };
  EXPECT_LE(worst_ulp(a, aa, -1.5, 1.5, 200000, 3), 2.0);
  EXPECT_LE(worst_ulp(a, aa, -1e3, 1e3, 200000, 4), 2.0);
  EXPECT_EQ(math::atan(std::numeric_limits<double>::infinity()), math::kHalfPi);
  auto as = [](double x) { return math::asin(x); };
  auto aas = [](double x) { return std::asin(x); };
  EXPECT_LE(worst_ulp(as, aas, -1.0, 1.0, 200000, 5), 2.0);
  EXPECT_LE(worst_ulp(as, aas, -0.5, 0.5, 200000, 10), 1.0);  // x + x R(x^2) alone.
  EXPECT_NEAR(math::asin(1.0), std::asin(1.0), 1e-16);
  EXPECT_NEAR(math::asin(-1.0), std::asin(-1.0), 1e-16);
}

TEST(LaneMath, Atan2CoversEveryQuadrant) {
  std::mt19937_64 engine(6);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double y = u(engine), x = u(engine);
    worst = std::max(worst, ulp_error(math::atan2(y, x), std::atan2(y, x)));
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(math::atan2(0.0, 0.0), 0.0);
  EXPECT_EQ(math::atan2(1.0, 0.0), math::kHalfPi);
  EXPECT_EQ(math::atan2(-1.0, 0.0), -math::kHalfPi);
  EXPECT_EQ(math::atan2(0.0, -1.0), math::kPi);
  EXPECT_EQ(math::atan2(-0.0, -1.0), -math::kPi);
}

TEST(LaneMath, LogarithmWithinOneUlp) {
  auto l = [](double x) { return math::log(x); };
  auto ll = [](double x) { return std::log(x); };
  EXPECT_LE(worst_ulp(l, ll, 1e-16, 1.0, 200000, 7), 1.0);
  EXPECT_LE(worst_ulp(l, ll, 0.5, 2.0, 200000, 8), 1.0);
  EXPECT_LE(worst_ulp(l, ll, 1.0, 1e300, 200000, 9), 1.0);
  EXPECT_EQ(math::log(1.0), 0.0);
}

TEST(LaneMath, WrapAngleLandsInTheHalfOpenTurn) {
  constexpr double kTwoPi = 2.0 * math::kPi;
  for (double a = -20.0; a <= 20.0; a += 0.0137) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -math::kPi) << a;
    EXPECT_LE(w, math::kPi) << a;
    EXPECT_NEAR(std::remainder(w - a, kTwoPi), 0.0, 1e-12) << a;  // Whole turns only.
    // Inside +-3 the fast path returns the angle, as the formula does.
    if (std::abs(a) < 3.0) {
      EXPECT_EQ(w, a);
    }
  }
  // The fast path (a lone angle) and the formula (the same angle beside one past +-3) agree bit
  // for bit, -0 included (both give +0).
  for (double angle : {-0.0, 0.0, -1e-300, 1e-300, -2.9, 2.9, -2.9999999999999996}) {
    Lanes<4> beside(angle);
    beside[3] = 3.5;
    const double fast = wrap_angle(angle), formula = wrap_angle(beside)[0];
    EXPECT_EQ(std::bit_cast<std::uint64_t>(fast), std::bit_cast<std::uint64_t>(formula)) << angle;
  }
  EXPECT_FALSE(std::signbit(wrap_angle(-0.0)));
  EXPECT_NEAR(wrap_angle(3.5), 3.5 - kTwoPi, 1e-15);
  EXPECT_NEAR(wrap_angle(-3.5), -3.5 + kTwoPi, 1e-15);
  // One lane past the fast path's range sends all four through the formula: each lane still
  // gets what it gets alone.
  Lanes<4> a;
  for (int i = 0; i < 4; ++i) a[i] = -2.9 + 2.1 * i;  // -2.9, -0.8, 1.3, 3.4
  const Lanes<4> w = wrap_angle(a);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(w[i], wrap_angle(a[i])) << i;
}

// Every lane of a W-wide vector against the same function of its double. W = 8 takes the
// AVX-512 instructions in a v4 build, two AVX2 halves in a v3 one.
template <int W>
void expect_lanes_match_doubles() {
  using L = Lanes<W>;
  L x;
  for (int i = 0; i < W; ++i) x[i] = -3.0 + 0.77 * (i % 4) + 0.1 * (i / 4);
  L s, c;
  math::sincos(x, s, c);
  const L a2 = math::atan2(s, L(c - 0.3));
  const L as = math::asin(L(s * 0.999));
  const L lg = math::log(L(c * c + 0.01));
  const L root = sqrt(L(x + 3.5)), down = floor(L(3.3 * x)), up = ceil(L(3.3 * x));
  // Lanes in odd quadrants (here half of them) take cos's full path, the others its short one.
  const L cs = math::cos(x);
  L tilt;
  for (int i = 0; i < W; ++i) tilt[i] = -0.7 + 0.45 * (i % 4) + 0.05 * (i / 4);
  const L ct = math::cos(tilt);
  for (int i = 0; i < W; ++i) {
    double si, ci;
    math::sincos(x[i], si, ci);
    EXPECT_EQ(s[i], si);
    EXPECT_EQ(c[i], ci);
    EXPECT_EQ(a2[i], math::atan2(si, ci - 0.3));
    EXPECT_EQ(as[i], math::asin(si * 0.999));
    EXPECT_EQ(lg[i], math::log(ci * ci + 0.01));
    EXPECT_EQ(root[i], std::sqrt(x[i] + 3.5));
    EXPECT_EQ(down[i], std::floor(3.3 * x[i]));
    EXPECT_EQ(up[i], std::ceil(3.3 * x[i]));
    EXPECT_EQ(cs[i], ci);
    double st, ctt;
    math::sincos(tilt[i], st, ctt);
    EXPECT_EQ(ct[i], ctt);
    EXPECT_EQ(math::cos(tilt[i]), ctt);
  }
}

// any() and all() of every mask of four and of eight lanes.
template <int W>
void expect_any_and_all_of_every_mask() {
  for (unsigned bits = 0; bits < (1u << W); ++bits) {
    LaneMask<W> m = LaneMask<W>::all_of(false);
    for (int i = 0; i < W; ++i) m.set(i, (bits >> i) & 1u);
    EXPECT_EQ(any(m), bits != 0) << bits;
    EXPECT_EQ(all(m), bits == (1u << W) - 1) << bits;
  }
}

TEST(LaneMath, AnyAndAllOfEveryMask) {
  expect_any_and_all_of_every_mask<2>();
  expect_any_and_all_of_every_mask<4>();
  expect_any_and_all_of_every_mask<8>();
}

TEST(LaneMath, LanesComputeExactlyWhatDoublesCompute) {
  expect_lanes_match_doubles<4>();
  expect_lanes_match_doubles<8>();
}

}  // namespace
}  // namespace quadtune
