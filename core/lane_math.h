// Elementary functions for double and for Lanes<W>: the same code, so the same bits. Within a
// lane they are branch-free; a branch on any()/all() only skips a path that no lane takes.
//
// Why not libm: glibc's sin, atan2, asin are scalar; its vector variants (libmvec) give other
// results than the scalar ones and differ between ISA levels, so a batch of rollouts could not
// reproduce a single rollout bit for bit. These are written once as templates from +, -, *, /,
// sqrt and floor (all exactly rounded by IEEE 754) and select(), so a lane computes exactly what
// the scalar code computes. Accuracy against glibc, worst of 2e6 random points over the ranges
// the simulator uses (measured once): sin, cos, log 1 ulp, asin (on [-1, 1]) and atan2 2 ulp,
// atan 3 ulp; tests/lane_math_test.cc checks 2e5 points against these bounds or tighter ones.
//
// sin, cos: reduction to z = x - k pi/2 with pi/2 split in three parts of 33, 33 and 53 bits
// (Cody and Waite; k pi/2_1 is exact for |k| < 2^20, i.e. |x| < 1.6e6), then fdlibm's degree-13
// and degree-14 minimax polynomials for sin z and cos z on |z| <= pi/4, and the quadrant k mod 4.
// atan: |x| > 1 maps to pi/2 - atan(1/|x|); t = n / d in [0, 1] is reduced around c in
// {0, 1/2, 1} with atan t = atan c + atan(u), u = (t - c) / (1 + t c) = (n - c d) / (d + c n),
// one division, leaving |u| <= 1/4 for the series u - u^3/3 + ... to the u^27 term (remainder
// below 1e-17 u). atan2: n / d = min(|x|, |y|) / max(|x|, |y|), then the octant.
// asin: the kernel of fdlibm's e_asin.c (Sun Microsystems 1993, freely redistributable): asin x =
// x + x R(x^2) for |x| < 1/2 with its rational minimax R (1 ulp), and pi/2 - 2 asin(sqrt z),
// z = (1 - |x|) / 2, with the same R above. fdlibm splits sqrt z into high and low parts for
// 1/2 <= |x| < 0.975 to stay under 1 ulp there; without the split this is 2 ulp (the desired
// tilts of a flight are far below asin 1/2 = 30 degrees, where the first form applies).
#pragma once

#include <cmath>

#include "core/lanes.h"

namespace quadtune::math {

inline constexpr double kPi = 3.141592653589793;          // 0x1.921fb54442d18p+1
inline constexpr double kHalfPi = 1.5707963267948966;     // 0x1.921fb54442d18p+0
inline constexpr double kQuarterPi = 0.7853981633974483;  // 0x1.921fb54442d18p-1
inline constexpr double kTwoOverPi = 0.6366197723675814;  // 0x1.45f306dc9c883p-1
inline constexpr double kAtanHalf = 0.4636476090008061;   // atan(1/2), 0x1.dac670561bb4fp-2
// pi/2 = kHalfPi1 + kHalfPi2 + kHalfPi3 to 130 bits; the first two have 33 significant bits.
inline constexpr double kHalfPi1 = 0x1.921fb544p+0;
inline constexpr double kHalfPi2 = 0x1.0b4611a6p-34;
inline constexpr double kHalfPi3 = 0x1.3198a2e037073p-69;
// Below this |x| the nearest multiple of pi/2 is 0 (x 2/pi + 1/2 < 1 after rounding).
inline constexpr double kNoReduction = 0.78;

namespace detail {

// (sin z - z) / z^3 and (cos z - 1 + z^2/2) / z^4 on |z| <= pi/4 as polynomials in zz = z^2:
// the minimax coefficients of fdlibm's __kernel_sin and __kernel_cos (Sun Microsystems 1993,
// freely redistributable), |error| below 2^-58 relative.
template <typename T>
T sin_tail(const T& zz) {
  T p = 1.58969099521155010221e-10;
  p = -2.50507602534068634195e-08 + zz * p;
  p = 2.75573137070700676789e-06 + zz * p;
  p = -1.98412698298579493134e-04 + zz * p;
  p = 8.33333333332248946124e-03 + zz * p;
  p = -1.66666666666666324348e-01 + zz * p;
  return p;
}

template <typename T>
T cos_tail(const T& zz) {
  T p = -1.13596475577881948265e-11;
  p = 2.08757232129817482790e-09 + zz * p;
  p = -2.75573143513906633035e-07 + zz * p;
  p = 2.48015872894767294178e-05 + zz * p;
  p = -1.38888888888741095749e-03 + zz * p;
  p = 4.16666666666666019037e-02 + zz * p;
  return p;
}

// (atan u - u) / u^3 for |u| <= 1/4: -1/3 + u^2/5 - ... - u^24/27, a polynomial of degree 12
// in x = u^2 by Estrin's scheme (pairs, then x^2, x^4, x^8): six dependent steps where Horner's
// takes twenty-four, and the CrazyS odometry's three atan2 sit on the path to the controller.
template <typename T>
T atan_tail(const T& x) {
  const T x2 = x * x;
  const T x4 = x2 * x2;
  const T x8 = x4 * x4;
  const T e0 = -1.0 / 3.0 + x * (1.0 / 5.0);
  const T e1 = -1.0 / 7.0 + x * (1.0 / 9.0);
  const T e2 = -1.0 / 11.0 + x * (1.0 / 13.0);
  const T e3 = -1.0 / 15.0 + x * (1.0 / 17.0);
  const T e4 = -1.0 / 19.0 + x * (1.0 / 21.0);
  const T e5 = -1.0 / 23.0 + x * (1.0 / 25.0);
  const T f0 = e0 + x2 * e1;
  const T f1 = e2 + x2 * e3;
  const T f2 = e4 + x2 * e5;
  return (f0 + x4 * f1) + x8 * (f2 + x4 * (-1.0 / 27.0));
}

}  // namespace detail

namespace detail {

// cos z, and sin z with it, for |z| <= pi/4.
template <typename T>
T cos_kernel(const T& z) {
  const T zz = z * z;
  // 1 - zz/2 loses the low bits of zz/2; fdlibm's compensation adds them back.
  const T half_zz = 0.5 * zz;
  const T w = 1.0 - half_zz;
  return w + (((1.0 - w) - half_zz) + (zz * zz) * cos_tail(zz));
}
template <typename T>
void sincos_kernel(const T& z, T& s, T& c) {
  const T zz = z * z;
  s = z + (z * zz) * sin_tail(zz);
  c = cos_kernel(z);
}

}  // namespace detail

// Where every lane's |x| < 0.78 < pi/4 (the tilt angles of a flight, say), k = 0: z = x
// without the reduction, the same bits.
template <typename T>
void sincos(const T& x, T& sine, T& cosine) {
  using std::abs;
  using std::floor;
  if (all(abs(x) < kNoReduction)) {
    detail::sincos_kernel(x, sine, cosine);
    return;
  }
  const T k = floor(x * kTwoOverPi + 0.5);  // Nearest multiple of pi/2.
  const T z = ((x - k * kHalfPi1) - k * kHalfPi2) - k * kHalfPi3;
  T s, c;
  detail::sincos_kernel(z, s, c);
  // Quadrant q = k mod 4: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s).
  const T q = k - 4.0 * floor(k * 0.25);
  const auto odd = (q == 1.0) || (q == 3.0);
  const T s0 = select(odd, c, s);
  const T c0 = select(odd, s, c);
  sine = select(q >= 2.0, T(-s0), s0);
  cosine = select((q == 1.0) || (q == 2.0), T(-c0), c0);
}

template <typename T>
T sin(const T& x) {
  T s, c;
  sincos(x, s, c);
  return s;
}

// The cosine alone: where every lane's x lies in an even quadrant only the cosine polynomial is
// needed, and below kNoReduction (the tilt angles of a flight) not even the reduction. The same
// bits as sincos.
template <typename T>
T cos(const T& x) {
  using std::abs;
  using std::floor;
  if (all(abs(x) < kNoReduction)) return detail::cos_kernel(x);
  const T k = floor(x * kTwoOverPi + 0.5);
  const T q = k - 4.0 * floor(k * 0.25);
  if (any((q == 1.0) || (q == 3.0))) {
    T s, c;
    sincos(x, s, c);
    return c;
  }
  const T c = detail::cos_kernel(T(((x - k * kHalfPi1) - k * kHalfPi2) - k * kHalfPi3));
  return select(q == 2.0, T(-c), c);
}

namespace detail {

// atan(n / d) for 0 <= n <= d, d > 0.
template <typename T>
T atan_unit(const T& n, const T& d) {
  const auto near_one = n > 0.75 * d;
  const auto near_half = (n > 0.25 * d) && !near_one;
  const T atan_c = select(near_one, T(kQuarterPi), select(near_half, T(kAtanHalf), T(0.0)));
  // c d and c n by selection, not product: exact, and 0 (not 0 * inf = NaN) where c = 0.
  const T cd = select(near_one, d, select(near_half, T(0.5 * d), T(0.0)));
  const T cn = select(near_one, n, select(near_half, T(0.5 * n), T(0.0)));
  const T u = (n - cd) / (d + cn);
  return atan_c + (u + u * (u * u) * atan_tail(T(u * u)));
}

// fdlibm's R(z) = (asin(sqrt z) - sqrt z) / sqrt z for z in [0, 1/4], as z pS(z) / qS(z).
// Estrin's scheme (pairs, then powers z^2 and z^4) instead of Horner's: half the dependent
// steps, and the controller waits on this for its desired roll and pitch.
template <typename T>
T asin_ratio(const T& z) {
  const T z2 = z * z;
  const T z4 = z2 * z2;
  const T p = ((1.66666666666666657415e-01 + z * -3.25565818622400915405e-01) +
               z2 * (2.01212532134862925881e-01 + z * -4.00555345006794114027e-02)) +
              z4 * (7.91534994289814532176e-04 + z * 3.47933107596021167570e-05);
  const T q = ((1.0 + z * -2.40339491173441421878e+00) +
               z2 * (2.02094576023350569471e+00 + z * -6.88283971605453293030e-01)) +
              z4 * 7.70381505559019352791e-02;
  return (z * p) / q;
}

}  // namespace detail

template <typename T>
T atan(const T& x) {
  using std::abs;
  using std::copysign;
  const T a = abs(x);
  const auto large = a > 1.0;
  // atan(1 / a) = atan_unit(1, a): n and d swap instead of a division.
  const T r = detail::atan_unit(select(large, T(1.0), a), select(large, a, T(1.0)));
  return copysign(select(large, T(kHalfPi - r), r), x);
}

// One division, min(|x|, |y|) / max(|x|, |y|), so the quotient is rounded once.
template <typename T>
T atan2(const T& y, const T& x) {
  using std::abs;
  using std::copysign;
  const T ax = abs(x), ay = abs(y);
  const auto steep = ay > ax;
  const T num = select(steep, ax, ay), den = select(steep, ay, ax);
  // atan2(0, 0) = 0: n / d = 0 / 1 there.
  const auto origin = den == 0.0;
  T r = detail::atan_unit(select(origin, T(0.0), num), select(origin, T(1.0), den));
  r = select(steep, T(kHalfPi - r), r);
  r = select(x < 0.0 || (x == 0.0 && copysign(T(1.0), x) < 0.0), T(kPi - r), r);
  return copysign(r, y);
}

// Natural logarithm for normal positive x (no zero, subnormal, infinity or NaN handling: the
// simulator takes it of uniforms in (0, 1] only): fdlibm's e_log.c (Sun Microsystems 1993,
// freely redistributable) in the single-formula form of FreeBSD's k_log.h. x = 2^e (1 + f)
// with 1 + f in [sqrt(1/2), sqrt(2)), s = f / (2 + f), and log(1 + f) = f - hfsq + s (hfsq + R)
// with hfsq = f^2 / 2 and R(s^2) the minimax polynomial of degree 7 for 2 atanh(s) / s - 2 - ...
// (error below 2^-58.45); ln 2 in two parts, the first with 32 bits so that e ln2_hi is exact.
template <typename T>
T log(const T& x) {
  using Bits = BitsTraits<T>;
  const BitsOf<T> bits = Bits::of(x);
  constexpr std::uint64_t kMantissa = 0x000fffffffffffffULL, kOne = 0x3ff0000000000000ULL;
  T m = Bits::from((bits & kMantissa) | kOne);  // In [1, 2).
  // The exponent as a double: (bits >> 52) is below 2^11, so adding 2^52's pattern and
  // subtracting 2^52 converts it exactly without an integer-to-double instruction.
  const T biased = Bits::from((bits >> 52) | 0x4330000000000000ULL) - 4503599627370496.0;
  const auto high = m > 1.4142135623730951;
  m = select(high, T(0.5 * m), m);
  const T e = (biased - 1023.0) + select(high, T(1.0), T(0.0));
  const T f = m - 1.0;  // Exact (Sterbenz).
  const T s = f / (2.0 + f);
  const T z = s * s, w = z * z;
  const T t1 = w * (3.999999999940941908e-01 +
                    w * (2.222219843214978396e-01 + w * 1.531383769920937332e-01));
  const T t2 = z * (6.666666666666735130e-01 +
                    w * (2.857142874366239149e-01 +
                         w * (1.818357216161805012e-01 + w * 1.479819860511658591e-01)));
  const T r = t2 + t1;
  const T hfsq = 0.5 * (f * f);
  constexpr double kLn2High = 6.93147180369123816490e-01, kLn2Low = 1.90821492927058770002e-10;
  return e * kLn2High - ((hfsq - (s * (hfsq + r) + e * kLn2Low)) - f);
}

// For |x| <= 1. The square root and the upper range are only computed when some lane needs
// them; each lane's result is the same either way.
template <typename T>
[[gnu::always_inline]] inline T asin(const T& x) {
  using std::abs;
  using std::copysign;
  using std::sqrt;
  constexpr double kHalfPiLow = 6.12323399573676603587e-17;  // pi/2 - kHalfPi
  const T a = abs(x);
  const auto small = a < 0.5;
  const T z = select(small, T(x * x), T(0.5 * (1.0 - a)));
  const T r = detail::asin_ratio(z);
  const T near_zero = x + x * r;
  if (all(small)) return near_zero;
  const T s = sqrt(z);
  const T near_one = kHalfPi - (2.0 * (s + s * r) - kHalfPiLow);
  return select(small, near_zero, T(copysign(near_one, x)));
}

}  // namespace quadtune::math
