// Seeded randomness without hidden state.
//
// No global engine: every stream comes from an engine seeded from a tuple such as
// (run seed, candidate index, scenario index), so a draw never depends on which thread made it or
// on what ran before, and any rollout can be replayed alone. std::mt19937_64 is specified bit for
// bit by the C++ standard; Boost's normal_distribution is header code, so the normal deviates are
// the same with every standard library (std::normal_distribution's algorithm is not specified).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <random>

#include <boost/random/normal_distribution.hpp>

namespace quadtune {

using RandomEngine = std::mt19937_64;

// SplitMix64's finaliser (Steele, Lea, Flood 2014): a bijective 64-bit mix.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// One seed from an ordered tuple; distinct tuples give unrelated streams.
constexpr std::uint64_t derive_seed(std::initializer_list<std::uint64_t> parts) {
  std::uint64_t h = 0x5175616474756e65ULL;  // "Quadtune"
  for (std::uint64_t part : parts) h = mix64(h ^ mix64(part));
  return h;
}

// A uniform deviate in [0, 1): the canonical conversion of the engine's top 53 bits, the same
// on every platform (std::uniform_real_distribution's algorithm is left to the library).
inline double uniform01(RandomEngine& engine) {
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

// Standard normal deviates from an engine.
class NormalSampler {
 public:
  double operator()(RandomEngine& engine) { return distribution_(engine); }

 private:
  boost::random::normal_distribution<double> distribution_{0.0, 1.0};
};

}  // namespace quadtune
