// Random streams for the simulator, one per lane, that a batch of rollouts draws in lock-step.
//
// xoshiro256++ (Blackman and Vigna, "Scrambled linear pseudorandom number generators", 2021):
// four 64-bit words of state, shifts, rotations, xors and adds only, so all lanes advance in one
// vector instruction each; seeded from a 64-bit seed by SplitMix64 as its authors advise. Normal
// deviates by the Box-Muller transform with the branch-free log, sqrt and sine and cosine
// kernels of core/lane_math.h: exact, no table and no rejection, so every lane takes the same
// path. A vectorised ziggurat (lanes outside their box redrawn under a mask) was measured
// slower on the development CPU: its two table lookups per deviate are gathers at about two
// cycles a lane, and with eight lanes one draw in nine (256 layers) has a lane off the fast
// path; 2.8 ns a deviate per lane (1.65 with 2048 layers) against 1.1 for this. Why not <random>
// and Boost's ziggurat (which the tuner uses): those are scalar and branchy, and at 12 normals a
// control step their draws cost more than the flight.
// A lane's stream depends only on its seed, so a rollout draws the same numbers alone or in a
// batch.
#pragma once

#include <cstdint>
#include <type_traits>

#include "core/lane_math.h"
#include "core/lanes.h"
#include "core/random.h"

namespace quadtune {

template <typename T>
class LaneRandom {
 public:
  using Bits = BitsOf<T>;

  LaneRandom() = default;
  // seeds[i] seeds lane i (kLaneCount<T> entries).
  explicit LaneRandom(const std::uint64_t* seeds) {
    // The first four outputs of SplitMix64 seeded with seeds[l]: mix64(x) finalises x + gamma.
    constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ULL;
    for (int l = 0; l < kLaneCount<T>; ++l) {
      std::uint64_t k = 0;
      for (Bits* word : {&s0_, &s1_, &s2_, &s3_}) set_lane(*word, l, mix64(seeds[l] + kGamma * k++));
    }
  }

  // 64 random bits per lane.
  Bits next_bits() {
    const Bits result = rotl(s0_ + s3_, 23) + s0_;
    const Bits t = s1_ << 17;
    s2_ ^= s0_;
    s3_ ^= s1_;
    s1_ ^= s2_;
    s0_ ^= s3_;
    s2_ ^= t;
    s3_ = rotl(s3_, 45);
    return result;
  }

  // Uniform in (0, 1] with 52 random bits: 2 - [1, 2).
  T uniform() { return 2.0 - BitsTraits<T>::from((next_bits() >> 12) | kOneBits); }

  // Independent standard normal deviates in pairs (Box-Muller): a radius sqrt(-2 log u1) and a
  // uniform angle, (r cos a, r sin a). The angle is a quarter turn q from two random bits plus
  // z in [-pi/4, pi/4) from 52 more, so that sin z and cos z need no range reduction, and the
  // quarter turn maps (cos z, sin z) to (cos a, sin a) by a swap and sign changes. The pairs are
  // drawn in order (u1, then the angle's bits), and computed stage by stage across them, so that
  // the processor overlaps their long chains (a logarithm, a division, a square root).
  template <int N>
  void normals(T (&out)[N]) {
    static_assert(N % 2 == 0, "normals come in pairs");
    using std::sqrt;
    using B = BitsTraits<T>;
    constexpr int kPairs = N / 2;
    T radius[kPairs];
    Bits bits[kPairs];
    for (int p = 0; p < kPairs; ++p) {
      radius[p] = uniform();
      bits[p] = next_bits();
    }
    for (int p = 0; p < kPairs; ++p) radius[p] = sqrt(-2.0 * math::log(radius[p]));
    for (int p = 0; p < kPairs; ++p) {
      const T z = (B::from((bits[p] >> 12) | kOneBits) - 1.5) * math::kHalfPi;
      T s, c;
      math::detail::sincos_kernel(z, s, c);
      // q = 0: (c, s); 1: (-s, c); 2: (-c, -s); 3: (s, -c).
      const Bits q = bits[p] & 3;
      const MaskOf<T> even = B::zero(q & 1);
      const Bits negate_cos = ((q + 1) & 2) << 62, negate_sin = (q & 2) << 62;  // The sign bit.
      out[2 * p] = radius[p] * B::from(B::of(select(even, c, s)) ^ negate_cos);
      out[2 * p + 1] = radius[p] * B::from(B::of(select(even, s, c)) ^ negate_sin);
    }
  }

  // One pair: the same as the first two of normals().
  void normal_pair(T& first, T& second) {
    T n[2];
    normals(n);
    first = n[0];
    second = n[1];
  }

 private:
  static constexpr std::uint64_t kOneBits = 0x3ff0000000000000ULL;  // 1.0

  static Bits rotl(const Bits& x, int k) { return (x << k) | (x >> (64 - k)); }
  static void set_lane(Bits& word, int l, std::uint64_t value) {
    if constexpr (std::is_same_v<T, double>) {
      (void)l;
      word = value;
    } else {
      word[l] = value;
    }
  }

  Bits s0_{}, s1_{}, s2_{}, s3_{};
};

}  // namespace quadtune
