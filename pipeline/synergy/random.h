// Deterministic random numbers for the synergy room.
//
// Everything here is specified bit-for-bit (no std::*_distribution, whose
// output is implementation-defined), so a seed gives the same numbers with any
// standard library, any thread count and any scheduling:
//   MixSeed      SplitMix64 finaliser of (run seed, stream index) -> stream seed
//   Rng          std::mt19937_64 (fully specified by the standard) with
//                Uniform() in [0, 1) from the top 53 bits and Normal() by
//                Box–Muller (no cached second value, so the stream position
//                depends only on the number of calls).
#pragma once

#include <cstdint>
#include <random>

namespace msk {

// SplitMix64 finaliser (Steele, Lea & Flood 2014): a bijection of uint64 with
// good avalanche, used to derive independent per-restart seeds.
constexpr uint64_t SplitMix64(uint64_t z) {
  z += 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Seed of stream `index` (e.g. restart r) of a run seeded with `seed`.
// Fixed function of its two arguments: seed_r = SplitMix64(SplitMix64(seed) ^ SplitMix64(~index)).
constexpr uint64_t MixSeed(uint64_t seed, uint64_t index) {
  return SplitMix64(SplitMix64(seed) ^ SplitMix64(~index));
}

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Standard normal, Box–Muller on two uniforms (first of the pair only).
  double Normal();
  uint64_t Bits() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace msk
