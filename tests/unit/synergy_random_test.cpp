// The seeding functions are specified bit for bit (determinism across
// standard libraries and thread counts depends on it).
#include "pipeline/synergy/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace msk {
namespace {

TEST(Random, SplitMix64MatchesTheReferenceSequence) {
  // Vigna's splitmix64.c seeded with 0: first outputs.
  EXPECT_EQ(SplitMix64(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(SplitMix64(0x9E3779B97F4A7C15ULL), 0x6E789E6AA1B965F4ULL);
}

TEST(Random, RestartSeedsAreDistinctAndStable) {
  std::set<uint64_t> seen;
  for (uint64_t r = 0; r < 1000; ++r) seen.insert(MixSeed(42, r));
  EXPECT_EQ(seen.size(), 1000u);
  EXPECT_NE(MixSeed(1, 0), MixSeed(2, 0));
  EXPECT_EQ(MixSeed(7, 3), MixSeed(7, 3));
}

TEST(Random, UniformAndNormalMoments) {
  Rng rng(123);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  double umin = 1, umax = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    umin = std::min(umin, u);
    umax = std::max(umax, u);
    su += u;
    su2 += u * u;
    const double z = rng.Normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_GE(umin, 0.0);
  EXPECT_LT(umax, 1.0);
  // 5-sigma bounds of the sample moments.
  EXPECT_NEAR(su / n, 0.5, 5 * std::sqrt(1.0 / 12 / n));
  EXPECT_NEAR(su2 / n - (su / n) * (su / n), 1.0 / 12, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 5 / std::sqrt(n));
  EXPECT_NEAR(sn2 / n, 1.0, 5 * std::sqrt(2.0 / n));
}

}  // namespace
}  // namespace msk
