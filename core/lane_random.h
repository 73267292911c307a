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

  // Independent standard normal deviates in pairs (Box-Muller), two draws a pair: see
  // box_muller(). The pairs are computed stage by stage across them, so that the processor
  // overlaps their long chains (a logarithm, a division, a square root).
  template <int N>
  void normals(T (&out)[N]) {
    static_assert(N % 2 == 0, "normals come in pairs");
    constexpr int kPairs = N / 2;
    Bits radius[kPairs], angle[kPairs];
    for (int p = 0; p < kPairs; ++p) {
      radius[p] = next_bits();
      angle[p] = next_bits();
    }
    box_muller(radius, angle, out);
  }

  // The pairs of two draws each, (radius[p], angle[p]) -> (out[2p], out[2p + 1]): a radius
  // sqrt(-2 log u1), u1 = uniform in (0, 1] from the first draw, and a uniform angle a from the
  // second, (r cos a, r sin a). The angle is a quarter turn q from two bits plus z in
  // [-pi/4, pi/4) from 52 more, so that sin z and cos z need no range reduction, and the quarter
  // turn maps (cos z, sin z) to (cos a, sin a) by a swap and sign changes.
  template <int kPairs>
  static void box_muller(const Bits (&radius_bits)[kPairs], const Bits (&angle_bits)[kPairs],
                         T (&out)[2 * kPairs]) {
    using std::sqrt;
    using B = BitsTraits<T>;
    T radius[kPairs];
    for (int p = 0; p < kPairs; ++p) {
      radius[p] = sqrt(-2.0 * math::log(T(2.0 - B::from((radius_bits[p] >> 12) | kOneBits))));
    }
    for (int p = 0; p < kPairs; ++p) {
      const Bits& bits = angle_bits[p];
      const T z = (B::from((bits >> 12) | kOneBits) - 1.5) * math::kHalfPi;
      T s, c;
      math::detail::sincos_kernel(z, s, c);
      // q = 0: (c, s); 1: (-s, c); 2: (-c, -s); 3: (s, -c).
      const Bits q = bits & 3;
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

// Standard normal deviates for the lanes of a batch, handed out in sequence: lane i gets the
// deviates of LaneRandom seeded with seeds[i], in the order normals() draws them, whatever
// batch it is in. Drawn ahead in blocks of kBlock. Where every lane has the same seed (the
// common random numbers of a tune: candidates flown on one scenario) the lanes share one
// stream: its deviates are drawn once and broadcast, its pairs computed eight at a time across
// the block; otherwise each lane draws its own in a vector of lanes.
template <typename T>
class LaneNormals {
 public:
  // seeds[i] seeds lane i (kLaneCount<T> entries).
  explicit LaneNormals(const std::uint64_t* seeds) : lanes_(seeds), stream_(&seeds[0]) {
    for (int l = 1; l < kLaneCount<T>; ++l) shared_ = shared_ && seeds[l] == seeds[0];
  }

  // The next deviate of each lane.
  T next() {
    if (next_ == kBlock) refill();
    const int i = next_++;
    return shared_ ? T(shared_block_[i]) : lane_block_[i];
  }
  // The next N deviates of each lane, in order: out[0] first. In one piece while the block
  // holds them (a consumer of twelve or three at a time always finds them there).
  template <int N>
  void next(T (&out)[N]) {
    if (next_ + N > kBlock) {
      for (T& x : out) x = next();
      return;
    }
    if (shared_) {
      for (int i = 0; i < N; ++i) out[i] = T(shared_block_[next_ + i]);
    } else {
      for (int i = 0; i < N; ++i) out[i] = lane_block_[next_ + i];
    }
    next_ += N;
  }

 private:
  static constexpr int kBlock = 96;  // Eight control steps of the odometry noise's twelve.
  static constexpr int kWidth = 8;   // Pairs computed together from the one shared stream.
  static_assert(kBlock % (2 * kWidth) == 0);

  void refill() {
    next_ = 0;
    if (!shared_) {
      for (int k = 0; k < kBlock; k += 12) {
        T twelve[12];
        lanes_.normals(twelve);
        for (int i = 0; i < 12; ++i) lane_block_[k + i] = twelve[i];
      }
      return;
    }
    // Every draw of the block first, then the pairs eight at a time: a vector load of words
    // stored one by one just before would wait for them (store-to-load forwarding fails).
    constexpr int kPairs = kBlock / 2;
    alignas(64) std::uint64_t radius_words[kPairs], angle_words[kPairs];
    for (int p = 0; p < kPairs; ++p) {
      radius_words[p] = stream_.next_bits();
      angle_words[p] = stream_.next_bits();
    }
    using Wide = LaneRandom<Lanes<kWidth>>;
    constexpr int kVectors = kPairs / kWidth;
    typename Wide::Bits radius[kVectors], angle[kVectors];
    __builtin_memcpy(radius, radius_words, sizeof radius);
    __builtin_memcpy(angle, angle_words, sizeof angle);
    Lanes<kWidth> pairs[2 * kVectors];  // pairs[2v][p], pairs[2v + 1][p]: pair kWidth v + p.
    Wide::box_muller(radius, angle, pairs);
    for (int v = 0; v < kVectors; ++v) {
      for (int p = 0; p < kWidth; ++p) {
        shared_block_[2 * (kWidth * v + p)] = pairs[2 * v][p];
        shared_block_[2 * (kWidth * v + p) + 1] = pairs[2 * v + 1][p];
      }
    }
  }

  bool shared_ = true;
  LaneRandom<T> lanes_;         // Each lane's stream, where the seeds differ.
  LaneRandom<double> stream_;   // The one stream, where they do not.
  int next_ = kBlock;
  T lane_block_[kBlock];
  double shared_block_[kBlock];
};

}  // namespace quadtune
