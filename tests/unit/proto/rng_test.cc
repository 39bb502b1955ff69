#include "proto/rng.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <vector>

#include <gtest/gtest.h>

namespace mg {
namespace {

TEST(Rng, MatchesTheSplitMix64Reference) {
  // SplitMix64 (Steele, Lea, Flood 2014; Vigna's reference C) from seed 0
  // and from seed 1234567: output n of a stream is that of SplitMix64 seeded
  // with the key.
  Rng zero(0);
  EXPECT_EQ(zero.next_u64(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(zero.next_u64(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(zero.next_u64(), 0x06c45d188009454fULL);
  Rng r(1234567);
  EXPECT_EQ(r.next_u64(), 6457827717110365317ULL);
  EXPECT_EQ(r.next_u64(), 3203168211198807973ULL);
  EXPECT_EQ(r.next_u64(), 9817491932198370423ULL);
}

TEST(Rng, SameKeyGivesSameStream) {
  Rng a(0xfeedULL);
  Rng b(0xfeedULL);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
  Rng c(0xfeeeULL);
  Rng d(0xfeedULL);
  int same = 0;
  for (int i = 0; i < 1000; ++i) same += c.next_u64() == d.next_u64() ? 1 : 0;
  EXPECT_EQ(same, 0);
}

TEST(Rng, DeriveSeparatesPurposesAndParts) {
  const std::uint64_t seed = 12345;
  std::set<std::uint64_t> keys = {
      Rng::derive(seed, "tournaments"), Rng::derive(seed, "mutation"),
      Rng::derive(seed, "tournaments", {1}), Rng::derive(seed, "tournaments", {2}),
      Rng::derive(seed, "tournaments", {1, 2}), Rng::derive(seed, "tournaments", {2, 1}),
      Rng::derive(seed, "tournaments", {1, 0}), Rng::derive(seed, {1}), Rng::derive(seed, {1, 0}),
      Rng::derive(seed, {0, 1}), Rng::derive(seed, {}), Rng::derive(seed + 1, "tournaments"),
      Rng::derive(seed, ""), seed,
  };
  EXPECT_EQ(keys.size(), 14u);
  EXPECT_EQ(Rng::derive(seed, "tournaments", {3, 4}), Rng::derive(seed, "tournaments", {3, 4}));
}

TEST(Rng, ChildIsIndependentAndDoesNotAdvanceTheParent) {
  Rng parent(99);
  const RngState before = parent.state();
  Rng child = parent.child("vision", {7});
  EXPECT_EQ(parent.state(), before);
  EXPECT_EQ(child.state().key, Rng::derive(99, "vision", {7}));
  EXPECT_NE(child.next_u64(), parent.next_u64());
}

TEST(Rng, ResumesFromItsState) {
  Rng a(2024);
  for (int i = 0; i < 17; ++i) a.next_u64();
  (void)a.normal();
  Rng b(a.state());
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.next_u64(), b.next_u64());
  EXPECT_EQ(a.state().counter, b.state().counter);
}

TEST(Rng, BelowStaysInBoundsAndIsRoughlyUniform) {
  Rng r(5);
  for (std::uint64_t n : {1ULL, 2ULL, 3ULL, 7ULL, 1000ULL, (1ULL << 63) + 1, ~0ULL}) {
    for (int i = 0; i < 2000; ++i) ASSERT_LT(r.below(n), n);
  }
  // Chi-square over 10 bins, 100000 draws: 9 degrees of freedom, p = 0.001 at 27.9.
  constexpr int kBins = 10;
  constexpr int kDraws = 100000;
  std::vector<int> counts(kBins, 0);
  for (int i = 0; i < kDraws; ++i) ++counts[r.below(kBins)];
  double chi2 = 0.0;
  const double expected = static_cast<double>(kDraws) / kBins;
  for (int c : counts) chi2 += (c - expected) * (c - expected) / expected;
  EXPECT_LT(chi2, 27.9);
  // A bound just above 2^63 is where modulo without rejection is most biased:
  // about half the draws would fall below 2^63 - 1 twice as often.
  int low = 0;
  const std::uint64_t big = (1ULL << 63) + (1ULL << 62);
  for (int i = 0; i < 20000; ++i) low += r.below(big) < big / 2 ? 1 : 0;
  EXPECT_NEAR(low / 20000.0, 0.5, 0.02);
}

TEST(Rng, DistributionsStayInTheirRanges) {
  Rng r(77);
  bool lo_seen = false;
  bool hi_seen = false;
  double sum = 0.0;
  double sum_sq = 0.0;
  constexpr int kDraws = 50000;
  for (int i = 0; i < kDraws; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    const double v = r.uniform(-2.0, 3.0);
    ASSERT_GE(v, -2.0);
    ASSERT_LT(v, 3.0);
    const int k = r.range(-3, 3);
    ASSERT_GE(k, -3);
    ASSERT_LE(k, 3);
    lo_seen |= k == -3;
    hi_seen |= k == 3;
    const double z = r.normal();
    ASSERT_TRUE(std::isfinite(z));
    sum += z;
    sum_sq += z * z;
  }
  EXPECT_TRUE(lo_seen && hi_seen);
  EXPECT_NEAR(sum / kDraws, 0.0, 0.03);
  EXPECT_NEAR(sum_sq / kDraws, 1.0, 0.03);
  EXPECT_EQ(r.range(5, 5), 5);
  EXPECT_EQ(r.range(std::numeric_limits<int>::min(), std::numeric_limits<int>::min()),
            std::numeric_limits<int>::min());
  const int wide = r.range(std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  (void)wide;  // the full int range is accepted
}

TEST(Rng, BernoulliClampsItsProbability) {
  Rng r(8);
  int hits = 0;
  for (int i = 0; i < 1000; ++i) {
    EXPECT_FALSE(r.bernoulli(0.0));
    EXPECT_FALSE(r.bernoulli(-1.0));
    EXPECT_TRUE(r.bernoulli(1.0));
    EXPECT_TRUE(r.bernoulli(2.0));
    hits += r.bernoulli(0.25) ? 1 : 0;
  }
  EXPECT_NEAR(hits / 1000.0, 0.25, 0.05);
}

}  // namespace
}  // namespace mg
