// Random streams for the simulator, one per lane, that a batch of rollouts draws in lock-step.
//
// xoshiro256++ (Blackman and Vigna, "Scrambled linear pseudorandom number generators", 2021):
// four 64-bit words of state, shifts, rotations, xors and adds only, so four lanes advance in one
// AVX2 instruction each; seeded from a 64-bit seed by SplitMix64 as its authors advise. Normal
// deviates by the Box-Muller transform with the branch-free log, sqrt and sincos of
// core/lane_math.h. Why not <random> and Boost's ziggurat (which the tuner uses): those are
// scalar and branchy, and at 12 normals a control step their draws cost more than the flight.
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
  T uniform() {
    using B = BitsTraits<T>;
    return 2.0 - B::from((next_bits() >> 12) | 0x3ff0000000000000ULL);
  }

  // Two independent standard normal deviates (Box-Muller).
  void normal_pair(T& first, T& second) {
    using std::sqrt;
    const T radius = sqrt(-2.0 * math::log(uniform()));
    T sine, cosine;
    math::sincos(T(6.283185307179586 * uniform()), sine, cosine);
    first = radius * cosine;
    second = radius * sine;
  }

 private:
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
