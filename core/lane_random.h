// Random streams for the simulator, one per lane, that a batch of rollouts draws in lock-step.
//
// xoshiro256++ (Blackman and Vigna, "Scrambled linear pseudorandom number generators", 2021):
// four 64-bit words of state, shifts, rotations, xors and adds only, so all lanes advance in one
// vector instruction each; seeded from a 64-bit seed by SplitMix64 as its authors advise. Normal
// deviates by the Box-Muller transform with the branch-free log, sqrt and sine and cosine
// kernels of core/lane_math.h: exact, no table and no rejection, so every lane takes the same
// path. Not a vectorised ziggurat (lanes outside their box redrawn under a mask): its two table
// lookups per deviate are gathers, and with eight lanes one draw in nine (256 layers) has a lane
// off the fast path, so that it is the slower of the two. Not <random> or Boost's ziggurat (which
// the tuner uses): those are scalar and branchy, and at 12 normals a control step their draws
// would cost more than the flight.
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
  // seeds[i] seeds lane i (kLaneCount<T> entries): its state is outputs 4 substream .. 4 substream
  // + 3 of SplitMix64 seeded with seeds[i] (substream 0: the first four).
  explicit LaneRandom(const std::uint64_t* seeds, int substream = 0) {
    for (int l = 0; l < kLaneCount<T>; ++l) seed_lane(l, seeds[l], substream);
  }
  // Lane j is substream j of the one seed (kLaneCount<T> substreams).
  static LaneRandom substreams_of(std::uint64_t seed) {
    LaneRandom random;
    for (int l = 0; l < kLaneCount<T>; ++l) random.seed_lane(l, seed, l);
    return random;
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

  void seed_lane(int l, std::uint64_t seed, int substream) {
    // mix64(x) finalises x + gamma: output k of SplitMix64 seeded with `seed` is
    // mix64(seed + gamma k).
    constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ULL;
    std::uint64_t k = 4 * static_cast<std::uint64_t>(substream);
    for (Bits* word : {&s0_, &s1_, &s2_, &s3_}) set_lane(*word, l, mix64(seed + kGamma * k++));
  }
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

// Standard normal deviates for the lanes of a batch, handed out in sequence. The deviates of a
// seed are one stream made of kSubstreams xoshiro256++ substreams (LaneRandom substreams 0..7
// of the seed), interleaved pair by pair: pair p (deviates 2p and 2p + 1) is the Box-Muller pair
// (normal_pair()) that substream p mod 8 draws next. Eight substreams, so that the one stream of
// a seed draws eight pairs with each vector instruction: where every lane has the same seed (the
// common random numbers of a tune: candidates flown on one scenario) the lanes share it, drawn
// once and broadcast; a single xoshiro stream there cost more than the Box-Muller transform,
// its next word waiting on the last (a chain of about ten instructions a word). Where the seeds
// differ, substream j of every lane advances in one vector, so that lane i gets its seed's
// deviates in the lanes' own layout. Lane i's deviates depend only on seeds[i], whatever batch it
// is in and whatever the vector width. Drawn ahead in blocks of kBlock.
template <typename T>
class LaneNormals {
 public:
  static constexpr int kSubstreams = 8;

  // seeds[i] seeds lane i (kLaneCount<T> entries).
  explicit LaneNormals(const std::uint64_t* seeds)
      : stream_(LaneRandom<Lanes<kSubstreams>>::substreams_of(seeds[0])) {
    for (int l = 1; l < kLaneCount<T>; ++l) shared_ = shared_ && seeds[l] == seeds[0];
    if (!shared_) {
      for (int j = 0; j < kSubstreams; ++j) lanes_[j] = LaneRandom<T>(seeds, j);
    }
  }

  // Whether every lane draws the same deviates (one seed for all).
  bool shared() const { return shared_; }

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
  static constexpr int kRound = 2 * kSubstreams;  // The deviates of one pair per substream.
  static_assert(kBlock % kRound == 0);

  void refill() {
    next_ = 0;
    constexpr int kRounds = kBlock / kRound;
    using Wide = LaneRandom<Lanes<kSubstreams>>;
    if (!shared_) {
      // Two substreams at a time, their draws transformed three rounds (six pairs) at a time as
      // they come. Eight states at once do not fit in registers (they spill); fewer pairs at a
      // time overlap the transform's long chains less (bench/micro_benchmarks.cc,
      // OdometryNormals, times the refill against the one-stream refill).
      using Bits = typename LaneRandom<T>::Bits;
      constexpr int kChunkRounds = 3;
      static_assert(kRounds % kChunkRounds == 0);
      for (int j = 0; j < kSubstreams; j += 2) {
        LaneRandom<T> first = lanes_[j], second = lanes_[j + 1];
        for (int r0 = 0; r0 < kRounds; r0 += kChunkRounds) {
          Bits radius[2 * kChunkRounds], angle[2 * kChunkRounds];
          for (int k = 0; k < kChunkRounds; ++k) {
            radius[2 * k] = first.next_bits();
            angle[2 * k] = first.next_bits();
            radius[2 * k + 1] = second.next_bits();
            angle[2 * k + 1] = second.next_bits();
          }
          T pairs[4 * kChunkRounds];  // Round r0 + k: pairs[4k .. 4k + 3], substream j first.
          LaneRandom<T>::box_muller(radius, angle, pairs);
          for (int k = 0; k < kChunkRounds; ++k) {
            for (int i = 0; i < 4; ++i)
              lane_block_[kRound * (r0 + k) + 2 * j + i] = pairs[4 * k + i];
          }
        }
        lanes_[j] = first;
        lanes_[j + 1] = second;
      }
      return;
    }
    // Every round's draws first, then the transform of all of them: the pairs of one round are
    // the lanes of one vector.
    typename Wide::Bits radius[kRounds], angle[kRounds];
    for (int r = 0; r < kRounds; ++r) {
      radius[r] = stream_.next_bits();
      angle[r] = stream_.next_bits();
    }
    Lanes<kSubstreams> pairs[2 * kRounds];  // pairs[2r][j], pairs[2r + 1][j]: pair j of round r.
    Wide::box_muller(radius, angle, pairs);
    for (int r = 0; r < kRounds; ++r) {
      for (int j = 0; j < kSubstreams; ++j) {
        shared_block_[kRound * r + 2 * j] = pairs[2 * r][j];
        shared_block_[kRound * r + 2 * j + 1] = pairs[2 * r + 1][j];
      }
    }
  }

  bool shared_ = true;
  LaneRandom<Lanes<kSubstreams>> stream_;  // The one seed's substreams, where the seeds agree.
  LaneRandom<T> lanes_[kSubstreams];       // Substream j of each lane, where they do not.
  int next_ = kBlock;
  T lane_block_[kBlock];
  double shared_block_[kBlock];
};

}  // namespace quadtune
