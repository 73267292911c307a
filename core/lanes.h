// Several rollouts advanced in lock-step: a value type holding one double per rollout ("lane").
//
// The dynamics and the controller are templates on their scalar type T. With T = double they
// fly one rollout; with T = Lanes<W> they fly W rollouts at once, and every operation is a loop
// over the lanes that the compiler turns into one vector instruction. Both instantiations run
// the same operations in the same order on each lane (no FMA contraction: -ffp-contract=off;
// the math functions of core/lane_math.h are code of their own), so lane i of a batch is
// bit-identical to the same rollout flown alone.
//
// Comparisons give a LaneMask; branches on values are select(mask, a, b). A branch on any() or
// all() of a mask may skip work that no lane needs, never change what a lane computes. The helpers
// below (select, any, all, lane) have double/bool overloads so that generic code compiles for both.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#if defined(__AVX__)
#include <immintrin.h>
#endif
#include <type_traits>

#include <Eigen/Core>

namespace quadtune {

// GCC/Clang vector extensions: a Lanes<W> is one W-wide vector value, so temporaries stay in
// registers and each operator is one (or, for W wider than the ISA, two) vector instructions.
// (The attribute does not take a dependent size, so each width is spelt out.)
template <int W>
struct VectorTypes;
template <>
struct VectorTypes<2> {
  typedef double Double __attribute__((vector_size(16), __may_alias__));
  typedef std::int64_t Mask __attribute__((vector_size(16), __may_alias__));
  typedef std::uint64_t Bits __attribute__((vector_size(16), __may_alias__));
};
template <>
struct VectorTypes<4> {
  typedef double Double __attribute__((vector_size(32), __may_alias__));
  typedef std::int64_t Mask __attribute__((vector_size(32), __may_alias__));
  typedef std::uint64_t Bits __attribute__((vector_size(32), __may_alias__));
};
template <>
struct VectorTypes<8> {
  typedef double Double __attribute__((vector_size(64), __may_alias__));
  typedef std::int64_t Mask __attribute__((vector_size(64), __may_alias__));
  typedef std::uint64_t Bits __attribute__((vector_size(64), __may_alias__));
};
template <int W>
using DoubleVector = typename VectorTypes<W>::Double;
template <int W>
using MaskVector = typename VectorTypes<W>::Mask;

template <int W>
struct LaneMask {
  MaskVector<W> bits;  // 0 or -1 per lane: the shape vector blends want.

  static LaneMask all_of(bool value) {
    LaneMask m;
    m.bits = MaskVector<W>{} + (value ? -1 : 0);
    return m;
  }
  bool operator[](int i) const { return bits[i] != 0; }
  void set(int i, bool value) { bits[i] = value ? -1 : 0; }
  friend LaneMask operator&&(const LaneMask& a, const LaneMask& b) { return {a.bits & b.bits}; }
  friend LaneMask operator||(const LaneMask& a, const LaneMask& b) { return {a.bits | b.bits}; }
  friend LaneMask operator!(const LaneMask& a) { return {~a.bits}; }
};

template <int W>
struct Lanes {
  DoubleVector<W> v;

  Lanes() = default;
  // Implicit broadcast, so that constants mix with lanes as they mix with doubles.
  Lanes(double x) : v(DoubleVector<W>{} + x) {}  // NOLINT(google-explicit-constructor)
  explicit Lanes(DoubleVector<W> x) : v(x) {}
  double& operator[](int i) { return reinterpret_cast<double*>(&v)[i]; }
  double operator[](int i) const { return v[i]; }

#define QUADTUNE_LANES_ARITHMETIC(op)                                                        \
  friend Lanes operator op(const Lanes& a, const Lanes& b) { return Lanes(a.v op b.v); }   \
  friend Lanes operator op(const Lanes& a, double b) { return Lanes(a.v op b); }           \
  friend Lanes operator op(double a, const Lanes& b) { return Lanes(a op b.v); }           \
  Lanes& operator op##=(const Lanes& b) {                                                   \
    v = v op b.v;                                                                           \
    return *this;                                                                           \
  }
  QUADTUNE_LANES_ARITHMETIC(+)
  QUADTUNE_LANES_ARITHMETIC(-)
  QUADTUNE_LANES_ARITHMETIC(*)
  QUADTUNE_LANES_ARITHMETIC(/)
#undef QUADTUNE_LANES_ARITHMETIC

  friend Lanes operator-(const Lanes& a) { return Lanes(-a.v); }

#define QUADTUNE_LANES_COMPARISON(op)                                                        \
  friend LaneMask<W> operator op(const Lanes& a, const Lanes& b) {                          \
    return {reinterpret_cast<MaskVector<W>>(a.v op b.v)};                                   \
  }                                                                                         \
  friend LaneMask<W> operator op(const Lanes& a, double b) {                                \
    return {reinterpret_cast<MaskVector<W>>(a.v op(DoubleVector<W>{} + b))};                \
  }
  QUADTUNE_LANES_COMPARISON(<)
  QUADTUNE_LANES_COMPARISON(<=)
  QUADTUNE_LANES_COMPARISON(>)
  QUADTUNE_LANES_COMPARISON(>=)
  QUADTUNE_LANES_COMPARISON(==)
#undef QUADTUNE_LANES_COMPARISON
};

namespace lanes_detail {

// x86 has vector sqrt and rounding; elsewhere (or without AVX) a loop over the lanes. A vector
// of the ISA's full width is handled whole: split into halves, it would be stored in two parts
// and read back as one, a load that store-to-load forwarding cannot serve.
template <int W, typename Scalar, typename Vector256, typename Vector512>
DoubleVector<W> per_lane(const DoubleVector<W>& a, Scalar scalar, Vector256 vector256,
                         Vector512 vector512) {
#if defined(__AVX512F__)
  if constexpr (W == 8) {
    return reinterpret_cast<DoubleVector<W>>(vector512(reinterpret_cast<__m512d>(a)));
  }
#endif
#if defined(__AVX__)
  if constexpr (W == 4) {
    return reinterpret_cast<DoubleVector<W>>(vector256(reinterpret_cast<__m256d>(a)));
  }
  if constexpr (W % 4 == 0) {
    DoubleVector<W> r;
    for (int i = 0; i < W; i += 4) {
      __m256d x;
      __builtin_memcpy(&x, reinterpret_cast<const double*>(&a) + i, sizeof x);
      const __m256d y = vector256(x);
      __builtin_memcpy(reinterpret_cast<double*>(&r) + i, &y, sizeof y);
    }
    return r;
  }
#endif
  (void)vector256;
  (void)vector512;
  DoubleVector<W> r;
  for (int i = 0; i < W; ++i) r[i] = scalar(a[i]);
  return r;
}

}  // namespace lanes_detail

#if defined(__AVX512F__)
#define QUADTUNE_VECTOR_512(body) [](__m512d x) { return body; }
#else
#define QUADTUNE_VECTOR_512(body) nullptr
#endif
#if defined(__AVX__)
#define QUADTUNE_VECTOR_256(body) [](__m256d x) { return body; }
#else
#define QUADTUNE_VECTOR_256(body) nullptr
#endif

// Per-lane functions found by argument-dependent lookup from generic code (`using std::sqrt;`).
// (AVX-512 in its zero-masked forms with every lane kept: GCC 12's unmasked intrinsics warn
// about the undefined value they pass through.)
template <int W>
Lanes<W> sqrt(const Lanes<W>& a) {
  return Lanes<W>(lanes_detail::per_lane<W>(
      a.v, [](double x) { return std::sqrt(x); }, QUADTUNE_VECTOR_256(_mm256_sqrt_pd(x)),
      QUADTUNE_VECTOR_512(_mm512_maskz_sqrt_pd(0xff, x))));
}
template <int W>
Lanes<W> floor(const Lanes<W>& a) {
  return Lanes<W>(lanes_detail::per_lane<W>(
      a.v, [](double x) { return std::floor(x); },
      QUADTUNE_VECTOR_256(_mm256_round_pd(x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)),
      QUADTUNE_VECTOR_512(
          _mm512_maskz_roundscale_pd(0xff, x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC))));
}
template <int W>
Lanes<W> ceil(const Lanes<W>& a) {
  return Lanes<W>(lanes_detail::per_lane<W>(
      a.v, [](double x) { return std::ceil(x); },
      QUADTUNE_VECTOR_256(_mm256_round_pd(x, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC)),
      QUADTUNE_VECTOR_512(
          _mm512_maskz_roundscale_pd(0xff, x, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC))));
}
#undef QUADTUNE_VECTOR_256
#undef QUADTUNE_VECTOR_512
// |a| and copysign by the sign bit, as libm does.
template <int W>
Lanes<W> abs(const Lanes<W>& a) {
  const MaskVector<W> magnitude = reinterpret_cast<MaskVector<W>>(a.v) & INT64_MAX;
  return Lanes<W>(reinterpret_cast<DoubleVector<W>>(magnitude));
}
template <int W>
Lanes<W> copysign(const Lanes<W>& magnitude, const Lanes<W>& sign) {
  const MaskVector<W> bits = (reinterpret_cast<MaskVector<W>>(magnitude.v) & INT64_MAX) |
                             (reinterpret_cast<MaskVector<W>>(sign.v) & INT64_MIN);
  return Lanes<W>(reinterpret_cast<DoubleVector<W>>(bits));
}
template <int W>
LaneMask<W> isfinite(const Lanes<W>& a) {
  // x - x is 0 for finite x and NaN otherwise: a branch-free finiteness test.
  return a - a == 0.0;
}

template <int W>
Lanes<W> select(const LaneMask<W>& m, const Lanes<W>& a, const Lanes<W>& b) {
  return Lanes<W>(m.bits ? a.v : b.v);
}
template <int W>
LaneMask<W> select(const LaneMask<W>& m, const LaneMask<W>& a, const LaneMask<W>& b) {
  return {m.bits ? a.bits : b.bits};
}
namespace lanes_detail {

// One bit per lane (its sign bit: set where the lane is -1), in one instruction on x86.
template <int W>
unsigned lane_bits(const LaneMask<W>& m) {
#if defined(__AVX512DQ__)
  if constexpr (W == 8) return _mm512_movepi64_mask(reinterpret_cast<__m512i>(m.bits));
#endif
#if defined(__AVX__)
  if constexpr (W % 4 == 0) {
    unsigned bits = 0;
    for (int i = 0; i < W; i += 4) {
      __m256d quarter;
      __builtin_memcpy(&quarter, reinterpret_cast<const std::int64_t*>(&m.bits) + i,
                       sizeof quarter);
      bits |= static_cast<unsigned>(_mm256_movemask_pd(quarter)) << i;
    }
    return bits;
  }
#endif
  unsigned bits = 0;
  for (int i = 0; i < W; ++i) bits |= (m.bits[i] != 0 ? 1u : 0u) << i;
  return bits;
}

}  // namespace lanes_detail

template <int W>
bool any(const LaneMask<W>& m) {
  return lanes_detail::lane_bits(m) != 0;
}
template <int W>
bool all(const LaneMask<W>& m) {
  return lanes_detail::lane_bits(m) == (1u << W) - 1;
}

// The same vocabulary for one lane.
inline double select(bool m, double a, double b) { return m ? a : b; }
inline bool select(bool m, bool a, bool b) { return m ? a : b; }
inline bool any(bool m) { return m; }
inline bool all(bool m) { return m; }

// The mask type of a scalar type, and the number of lanes.
template <typename T>
struct LaneTraits {
  using Mask = bool;
  static constexpr int kWidth = 1;
};
template <int W>
struct LaneTraits<Lanes<W>> {
  using Mask = LaneMask<W>;
  static constexpr int kWidth = W;
};
template <typename T>
using MaskOf = typename LaneTraits<T>::Mask;
template <typename T>
inline constexpr int kLaneCount = LaneTraits<T>::kWidth;

// The 64 bits of each lane as unsigned integers, for generators and bit-level tricks:
// std::uint64_t for a double, a vector of them for lanes; zero() is the lanes whose bits are 0.
template <typename T>
struct BitsTraits {
  using Bits = std::uint64_t;
  static Bits of(double x) { return std::bit_cast<std::uint64_t>(x); }
  static double from(Bits b) { return std::bit_cast<double>(b); }
  static bool zero(Bits b) { return b == 0; }
};
template <int W>
struct BitsTraits<Lanes<W>> {
  using Bits = typename VectorTypes<W>::Bits;
  static Bits of(const Lanes<W>& x) { return reinterpret_cast<Bits>(x.v); }
  static Lanes<W> from(Bits b) { return Lanes<W>(reinterpret_cast<DoubleVector<W>>(b)); }
  static LaneMask<W> zero(Bits b) { return {reinterpret_cast<MaskVector<W>>(b == 0)}; }
};
template <typename T>
using BitsOf = typename BitsTraits<T>::Bits;

// A mask with every lane set to `value`.
template <typename T>
MaskOf<T> uniform_mask(bool value) {
  if constexpr (std::is_same_v<MaskOf<T>, bool>) {
    return value;
  } else {
    return MaskOf<T>::all_of(value);
  }
}

// Lane i of a value (i is 0 for a double).
inline double& lane(double& x, int) { return x; }
inline double lane(const double& x, int) { return x; }
inline bool lane(bool m, int) { return m; }
template <int W>
double& lane(Lanes<W>& x, int i) {
  return x[i];
}
template <int W>
double lane(const Lanes<W>& x, int i) {
  return x.v[i];
}
template <int W>
bool lane(const LaneMask<W>& m, int i) {
  return m.bits[i] != 0;
}

}  // namespace quadtune

// Eigen containers of lanes: fixed-size matrices of Lanes<W> for the state and the geometry.
// Only element-wise operations are used on them; products and reductions are written out in
// code so that their order is the same for double and for lanes.
namespace Eigen {
template <int W>
struct NumTraits<quadtune::Lanes<W>> : NumTraits<double> {
  using Real = quadtune::Lanes<W>;
  using NonInteger = quadtune::Lanes<W>;
  using Nested = quadtune::Lanes<W>;
  using Literal = quadtune::Lanes<W>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = W,
    MulCost = W
  };
};
template <int W, typename BinaryOp>
struct ScalarBinaryOpTraits<quadtune::Lanes<W>, double, BinaryOp> {
  using ReturnType = quadtune::Lanes<W>;
};
template <int W, typename BinaryOp>
struct ScalarBinaryOpTraits<double, quadtune::Lanes<W>, BinaryOp> {
  using ReturnType = quadtune::Lanes<W>;
};
}  // namespace Eigen
