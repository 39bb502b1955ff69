// analysis/rank_tests.h: Mann-Whitney U, A12, the Wilcoxon signed-rank test
// and the rank-biserial correlation, against published examples, hand
// computations, scipy, brute-force enumeration of the null distributions,
// and their symmetries.
#include "analysis/rank_tests.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace mg::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- brute force ----

// The exact two-sided p of U by enumerating every way to choose which n1 of
// the N pooled ranks belong to x (samples without ties, N <= 20).
double brute_force_mann_whitney_p(const std::vector<double>& x, const std::vector<double>& y) {
  std::vector<double> pooled = x;
  pooled.insert(pooled.end(), y.begin(), y.end());
  std::vector<double> sorted = pooled;
  std::sort(sorted.begin(), sorted.end());
  auto rank_of = [&](double v) {
    return static_cast<int>(std::lower_bound(sorted.begin(), sorted.end(), v) - sorted.begin()) + 1;
  };
  const int n1 = static_cast<int>(x.size());
  const int n = static_cast<int>(pooled.size());
  int observed = -n1 * (n1 + 1) / 2;
  for (double v : x) observed += rank_of(v);
  std::uint64_t below = 0, above = 0, total = 0;
  for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
    if (__builtin_popcount(mask) != n1) continue;
    int u = -n1 * (n1 + 1) / 2;
    for (int r = 0; r < n; ++r) if (mask & (1u << r)) u += r + 1;
    ++total;
    if (u <= observed) ++below;
    if (u >= observed) ++above;
  }
  return std::min(1.0, 2.0 * static_cast<double>(std::min(below, above)) / static_cast<double>(total));
}

// The exact two-sided p of w_plus by enumerating all 2^n signs of the ranks
// 1..n (differences without ties or zeros).
double brute_force_signed_rank_p(const std::vector<double>& x, const std::vector<double>& y) {
  const int n = static_cast<int>(x.size());
  std::vector<double> magnitude(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) magnitude[i] = std::fabs(x[i] - y[i]);
  std::vector<double> sorted = magnitude;
  std::sort(sorted.begin(), sorted.end());
  int observed = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] <= y[i]) continue;
    observed += static_cast<int>(std::lower_bound(sorted.begin(), sorted.end(), magnitude[i]) - sorted.begin()) + 1;
  }
  std::uint64_t below = 0, above = 0;
  for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
    int w = 0;
    for (int r = 0; r < n; ++r) if (mask & (1u << r)) w += r + 1;
    if (w <= observed) ++below;
    if (w >= observed) ++above;
  }
  return std::min(1.0, 2.0 * static_cast<double>(std::min(below, above)) / static_cast<double>(1u << n));
}

// A12 by counting all n1 n2 pairs.
double brute_force_a12(const std::vector<double>& x, const std::vector<double>& y) {
  double wins = 0;
  for (double a : x) for (double b : y) wins += a > b ? 1.0 : (a == b ? 0.5 : 0.0);
  return wins / static_cast<double>(x.size() * y.size());
}

// ---- ranks ----

// {3, 1, 4, 1, 5}: sorted 1, 1, 3, 4, 5; the two 1s share (1 + 2) / 2.
TEST(AverageRanks, TiesShareTheMeanRank) {
  const std::vector<double> v = {3, 1, 4, 1, 5};
  const Ranks r = average_ranks(v);
  EXPECT_EQ(r.ranks, (std::vector<double>{3, 1.5, 4, 1.5, 5}));
  EXPECT_EQ(r.tie_sizes, (std::vector<std::size_t>{2}));
  const std::vector<double> w = {2, 2, 2, 7, 7};
  const Ranks s = average_ranks(w);
  EXPECT_EQ(s.ranks, (std::vector<double>{2, 2, 2, 4.5, 4.5}));
  EXPECT_EQ(s.tie_sizes, (std::vector<std::size_t>{3, 2}));
}

// NaN has no place in an order; the statistics refuse it before ranking,
// and average_ranks itself puts NaNs last, in one group, instead of
// leaving the sort with an inconsistent comparison.
TEST(AverageRanks, NaNsRankLastTogether) {
  const std::vector<double> v = {2, kNaN, 1, kNaN, 3};
  const Ranks r = average_ranks(v);
  EXPECT_EQ(r.ranks, (std::vector<double>{2, 4.5, 1, 4.5, 3}));
  EXPECT_EQ(r.tie_sizes, (std::vector<std::size_t>{2}));
  EXPECT_EQ(p_value_method_name(PValueMethod::kExact), "exact");
  EXPECT_EQ(p_value_method_name(PValueMethod::kNormal), "normal");
}

// ---- Mann-Whitney U ----

// Hollander and Wolfe (1973, p. 69), permeability constants of the human
// chorioamnion at term (x) and at 12-26 weeks (y), the example of R's
// wilcox.test, published as W = 35, one-sided p = 0.1272. Two-sided exact:
// 2 * 0.1272061272061272 = 0.2544122544122544 (scipy.stats.mannwhitneyu(x, y,
// method='exact')); the normal approximation with continuity correction
// gives 0.24462360512698333 (method='asymptotic', use_continuity=True).
const std::vector<double> kTerm = {0.80, 0.83, 1.89, 1.04, 1.45, 1.38, 1.91, 1.64, 0.73, 1.46};
const std::vector<double> kEarly = {1.15, 0.88, 0.90, 0.74, 1.21};

TEST(MannWhitney, HollanderWolfePermeabilityExample) {
  const MannWhitneyResult r = *mann_whitney_u(kTerm, kEarly);
  EXPECT_EQ(r.u1, 35.0);
  EXPECT_EQ(r.u2, 15.0);
  EXPECT_EQ(r.method, PValueMethod::kExact);
  EXPECT_FALSE(r.has_ties);
  EXPECT_NEAR(r.p_value, 0.2544122544122544, 1e-14);
  EXPECT_NEAR(r.p_value / 2, 0.1272, 5e-5);  // the published one-sided value
  const MannWhitneyResult normal = *mann_whitney_u(kTerm, kEarly, TestMethod::kNormal);
  EXPECT_EQ(normal.method, PValueMethod::kNormal);
  EXPECT_NEAR(normal.p_value, 0.24462360512698333, 1e-14);
}

// x = {3, 4}, y = {1, 2}: of the C(4, 2) = 6 equally likely rank sets of x
// only {3, 4} gives U = 4, so P(U >= 4) = 1/6 and p = 2/6.
TEST(MannWhitney, HandComputedTinyExample) {
  const std::vector<double> x = {3, 4};
  const std::vector<double> y = {1, 2};
  const MannWhitneyResult r = *mann_whitney_u(x, y);
  EXPECT_EQ(r.u1, 4.0);
  EXPECT_NEAR(r.p_value, 1.0 / 3.0, 1e-15);
}

// No ties, 7 against 9: U = 46, exact p = 0.14160839160839161, normal
// 0.13836234188025062 (scipy.stats.mannwhitneyu, method='exact' /
// 'asymptotic').
TEST(MannWhitney, ExactMatchesScipyWithoutTies) {
  const std::vector<double> x = {1.1, 2.5, 3.3, 4.0, 6.2, 7.9, 8.4};
  const std::vector<double> y = {0.2, 0.9, 1.6, 2.1, 2.8, 3.0, 3.9, 4.4, 5.0};
  const MannWhitneyResult r = *mann_whitney_u(x, y);
  EXPECT_EQ(r.u1, 46.0);
  EXPECT_EQ(r.method, PValueMethod::kExact);
  EXPECT_NEAR(r.p_value, 0.14160839160839161, 1e-14);
  EXPECT_NEAR(mann_whitney_u(x, y, TestMethod::kNormal)->p_value, 0.13836234188025062, 1e-14);
}

// Heavy ties, 12 against 15: U = 125.5. scipy.stats.mannwhitneyu(x, y,
// method='asymptotic', use_continuity=True): p = 0.08539438016972549.
// A wrong variant gives another number: no continuity correction
// 0.08102250161938736, no tie correction 0.08766879512992924, one-sided
// 0.042697190084862745.
TEST(MannWhitney, NormalApproximationWithTiesMatchesScipy) {
  const std::vector<double> x = {3, 5, 5, 6, 7, 7, 7, 8, 9, 9, 10, 12};
  const std::vector<double> y = {1, 2, 2, 3, 3, 5, 5, 5, 6, 6, 7, 8, 8, 9, 11};
  const MannWhitneyResult r = *mann_whitney_u(x, y);
  EXPECT_TRUE(r.has_ties);
  EXPECT_EQ(r.method, PValueMethod::kNormal);
  EXPECT_EQ(r.u1, 125.5);
  EXPECT_NEAR(r.p_value, 0.08539438016972549, 1e-13);
  EXPECT_GT(r.z, 0.0);
}

// The study's size: 115 runs per setting, x_i = (7919 i mod 1000) / 100,
// y_i = (104729 i + 13 mod 1000) / 100 + 0.8 (220 distinct values among 230).
// scipy.stats.mannwhitneyu(x, y, method='asymptotic', use_continuity=True): U = 5605,
// p = 0.045955538766902934.
TEST(MannWhitney, StudySizeMatchesScipy) {
  std::vector<double> x, y;
  for (int i = 0; i < 115; ++i) {
    x.push_back(static_cast<double>((i * 7919) % 1000) / 100);
    y.push_back(static_cast<double>((i * 104729 + 13) % 1000) / 100 + 0.8);
  }
  const MannWhitneyResult r = *mann_whitney_u(x, y);
  EXPECT_EQ(r.method, PValueMethod::kNormal);
  EXPECT_EQ(r.u1, 5605.0);
  EXPECT_NEAR(r.p_value, 0.045955538766902934, 1e-13);
}

TEST(MannWhitney, ExactAgreesWithBruteForceEnumeration) {
  const std::vector<std::vector<double>> xs = {{1, 2, 3, 4, 5, 6}, {7, 2, 9, 12, 5, 1}, {13, 14, 1, 3, 8, 10},
                                               {0.5, 11, 12, 13, 14, 2}, {4, 6, 8, 10, 12, 14}};
  for (const auto& x : xs) {
    std::vector<double> y;
    for (double v = 0.25; y.size() < 8; v += 1.5) y.push_back(v);  // 0.25, 1.75, 3.25, ...: never equal to x
    ASSERT_EQ(mann_whitney_u(x, y)->method, PValueMethod::kExact);
    EXPECT_NEAR(mann_whitney_u(x, y)->p_value, brute_force_mann_whitney_p(x, y), 1e-14);
    EXPECT_NEAR(mann_whitney_u(y, x)->p_value, brute_force_mann_whitney_p(y, x), 1e-14);
  }
}

TEST(MannWhitney, SwappingSamplesAndShiftingBoth) {
  const std::vector<double> x = {3, 5, 5, 6, 7, 7, 7, 8, 9, 9, 10, 12};
  const std::vector<double> y = {1, 2, 2, 3, 3, 5, 5, 5, 6, 6, 7, 8, 8, 9, 11};
  for (TestMethod m : {TestMethod::kAuto, TestMethod::kNormal}) {
    const MannWhitneyResult xy = *mann_whitney_u(x, y, m);
    const MannWhitneyResult yx = *mann_whitney_u(y, x, m);
    EXPECT_EQ(xy.u1 + xy.u2, 12.0 * 15.0);
    EXPECT_EQ(xy.u1, yx.u2);
    EXPECT_DOUBLE_EQ(xy.p_value, yx.p_value);
    EXPECT_DOUBLE_EQ(xy.z, -yx.z);
  }
  for (const auto& [a, b] : {std::pair{kTerm, kEarly}, std::pair{x, y}}) {
    std::vector<double> sa, sb;
    for (double v : a) sa.push_back(v * 4 + 1000);
    for (double v : b) sb.push_back(v * 4 + 1000);
    const MannWhitneyResult plain = *mann_whitney_u(a, b);
    const MannWhitneyResult moved = *mann_whitney_u(sa, sb);
    EXPECT_EQ(plain.u1, moved.u1);
    EXPECT_EQ(plain.p_value, moved.p_value);
  }
}

// 20 against 20 without ties, the largest automatic exact case: U = 158,
// exact p = 0.2648318063465328, normal 0.2616164678785774 (scipy).
TEST(MannWhitney, ExactAndNormalAgreeForModerateSamples) {
  std::vector<double> x, y;
  for (int i = 0; i < 20; ++i) {
    x.push_back(i * 1.1);
    y.push_back(i + 3.3 + 0.013 * i);
  }
  const MannWhitneyResult exact = *mann_whitney_u(x, y);
  const MannWhitneyResult normal = *mann_whitney_u(x, y, TestMethod::kNormal);
  EXPECT_EQ(exact.method, PValueMethod::kExact);
  EXPECT_EQ(exact.u1, 158.0);
  EXPECT_NEAR(exact.p_value, 0.2648318063465328, 1e-13);
  EXPECT_NEAR(normal.p_value, 0.2616164678785774, 1e-13);
  EXPECT_NEAR(exact.p_value, normal.p_value, 0.01);
  // One more value and the automatic choice is the normal approximation.
  x.push_back(100.5);
  EXPECT_EQ(mann_whitney_u(x, y)->method, PValueMethod::kNormal);
  EXPECT_EQ(mann_whitney_u(x, y, TestMethod::kExact)->method, PValueMethod::kExact);
}

TEST(MannWhitney, DegenerateAndBadInput) {
  const std::vector<double> same = {2, 2, 2, 2};
  const std::vector<double> same2 = {2, 2, 2};
  const MannWhitneyResult flat = *mann_whitney_u(same, same2);
  EXPECT_EQ(flat.p_value, 1.0);
  EXPECT_EQ(flat.z, 0.0);
  EXPECT_EQ(flat.u1, 6.0);
  const std::vector<double> one = {1};
  const std::vector<double> other = {2};
  EXPECT_EQ(mann_whitney_u(one, other)->p_value, 1.0);  // P(U <= 0) = 1/2, doubled
  const std::vector<double> empty;
  EXPECT_EQ(mann_whitney_u(empty, other).status().message(), "x: empty sample");
  const std::vector<double> with_nan = {1, kNaN};
  EXPECT_EQ(mann_whitney_u(one, with_nan).status().message(), "y[1]: NaN");
  EXPECT_EQ(mann_whitney_u(same, other, TestMethod::kExact).status().code(), Status::Code::kInvalidArgument);
  std::vector<double> big(51);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<double>(i);
  EXPECT_EQ(mann_whitney_u(big, other, TestMethod::kExact).status().code(), Status::Code::kInvalidArgument);
  // Failed runs given -inf rank below everything.
  const std::vector<double> failed = {-kInf, -kInf, 3, 4};
  const std::vector<double> fine = {1, 2, 5};
  EXPECT_EQ(mann_whitney_u(failed, fine)->u1, 0 + 0 + 2 + 2);
}

// ---- A12 ----

// x = {1, 2, 3}, y = {2, 2, 4}: 1 beats nothing; 2 ties two 2s (1); 3
// beats two 2s (2): A12 = 3 / 9.
TEST(A12, HandComputedWithTies) {
  const std::vector<double> x = {1, 2, 3};
  const std::vector<double> y = {2, 2, 4};
  EXPECT_DOUBLE_EQ(*vargha_delaney_a12(x, y), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(*vargha_delaney_a12(y, x), 2.0 / 3.0);
  // The permeability example: U = 35 of 50 pairs.
  EXPECT_DOUBLE_EQ(*vargha_delaney_a12(kTerm, kEarly), 0.7);
}

TEST(A12, MatchesPairCountingAndItsMirror) {
  const std::vector<double> x = {3, 5, 5, 6, 7, 7, 7, 8, 9, 9, 10, 12};
  const std::vector<double> y = {1, 2, 2, 3, 3, 5, 5, 5, 6, 6, 7, 8, 8, 9, 11};
  EXPECT_NEAR(*vargha_delaney_a12(x, y), brute_force_a12(x, y), 1e-15);
  EXPECT_NEAR(*vargha_delaney_a12(x, y) + *vargha_delaney_a12(y, x), 1.0, 1e-15);
  EXPECT_EQ(*vargha_delaney_a12(x, x), 0.5);
  const std::vector<double> neg = {-kInf, 1};
  EXPECT_NEAR(*vargha_delaney_a12(neg, y), brute_force_a12(neg, y), 1e-15);
  const std::vector<double> empty;
  EXPECT_EQ(vargha_delaney_a12(x, empty).status().message(), "y: empty sample");
}

TEST(A12, MagnitudeLabelsAreSymmetricAndIncludeTheirLowerBound) {
  auto label = [](double a) { return *a12_magnitude(a); };
  EXPECT_EQ(label(0.5), EffectMagnitude::kNegligible);
  EXPECT_EQ(label(0.559), EffectMagnitude::kNegligible);
  EXPECT_EQ(label(0.56), EffectMagnitude::kSmall);
  EXPECT_EQ(label(0.44), EffectMagnitude::kSmall);
  EXPECT_EQ(label(0.639), EffectMagnitude::kSmall);
  EXPECT_EQ(label(0.64), EffectMagnitude::kMedium);
  EXPECT_EQ(label(0.36), EffectMagnitude::kMedium);
  EXPECT_EQ(label(0.709), EffectMagnitude::kMedium);
  EXPECT_EQ(label(0.71), EffectMagnitude::kLarge);
  EXPECT_EQ(label(0.29), EffectMagnitude::kLarge);
  EXPECT_EQ(label(0.0), EffectMagnitude::kLarge);
  EXPECT_EQ(label(1.0), EffectMagnitude::kLarge);
  EXPECT_EQ(label(0.441), EffectMagnitude::kNegligible);
  // 14 of 25 pairs: 0.56 as a computed A12.
  EXPECT_EQ(label(14.0 / 25.0), EffectMagnitude::kSmall);
  EXPECT_EQ(label(1.0 - 14.0 / 25.0), EffectMagnitude::kSmall);
  EXPECT_EQ(effect_magnitude_name(EffectMagnitude::kMedium), "medium");
  EXPECT_EQ(a12_magnitude(kNaN).status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(a12_magnitude(1.2).status().code(), Status::Code::kInvalidArgument);
}

// ---- Wilcoxon signed-rank ----

// Hollander and Wolfe (1973, p. 29f.), Hamilton depression scale of 9
// patients at the first (x) and second (y) visit, the example of R's
// wilcox.test (published: V = 40, one-sided p = 0.01953). By hand: |d| =
// 0.952, 0.147, 1.022, 0.43, 0.62, 0.59, 0.49, 0.08, 0.01 get ranks 8, 3,
// 9, 4, 7, 6, 5, 2, 1; the negative ones are 0.147 and 0.08: w_minus = 5,
// w_plus = 40. The subsets of {1..9} with sum <= 5 are {}, 1, 2, 3, 12, 4,
// 13, 5, 14, 23: 10 of 512, so p = 2 * 10 / 512 = 0.0390625. The normal
// approximation: E = 22.5, Var = 9 * 10 * 19 / 24 = 71.25,
// z = (40 - 22.5 - 0.5) / sqrt(71.25), p = 0.04401098401295143
// (scipy.stats.wilcoxon(x, y, method='asymptotic', correction=True)). Rank-biserial:
// (40 - 5) / 45.
const std::vector<double> kFirst = {1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30};
const std::vector<double> kSecond = {0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29};

TEST(Wilcoxon, HollanderWolfeDepressionExample) {
  const WilcoxonResult r = *wilcoxon_signed_rank(kFirst, kSecond);
  EXPECT_EQ(r.n, 9u);
  EXPECT_EQ(r.zeros, 0u);
  EXPECT_EQ(r.w_plus, 40.0);
  EXPECT_EQ(r.w_minus, 5.0);
  EXPECT_EQ(r.method, PValueMethod::kExact);
  EXPECT_DOUBLE_EQ(r.p_value, 20.0 / 512.0);
  EXPECT_NEAR(r.p_value / 2, 0.01953, 5e-6);  // the published one-sided value
  EXPECT_DOUBLE_EQ(r.rank_biserial, 35.0 / 45.0);
  const WilcoxonResult normal = *wilcoxon_signed_rank(kFirst, kSecond, TestMethod::kNormal);
  EXPECT_NEAR(normal.z, 17.0 / std::sqrt(71.25), 1e-14);
  EXPECT_NEAR(normal.p_value, 0.04401098401295143, 1e-14);
}

// 12 pairs without ties: w_minus = 7, exact p = 0.00927734375 (= 38 / 4096),
// normal 0.01347119701821317 (scipy.stats.wilcoxon, method='exact' /
// method='asymptotic', correction=True; without the continuity correction
// 0.012063323418854825).
TEST(Wilcoxon, ExactMatchesScipyWithoutTies) {
  const std::vector<double> x = {5.1, 3.2, 7.7, 6.0, 4.4, 8.1, 5.9, 6.6, 7.3, 4.8, 5.5, 6.9};
  const std::vector<double> y = {4.0, 3.9, 6.1, 6.35, 3.1, 7.05, 5.0, 5.45, 7.5, 4.15, 4.3, 5.2};
  const WilcoxonResult r = *wilcoxon_signed_rank(x, y);
  EXPECT_EQ(r.w_minus, 7.0);
  EXPECT_EQ(r.method, PValueMethod::kExact);
  EXPECT_NEAR(r.p_value, 0.00927734375, 1e-15);
  EXPECT_NEAR(wilcoxon_signed_rank(x, y, TestMethod::kNormal)->p_value, 0.01347119701821317, 1e-14);
}

// Zeros and ties, 16 pairs: d = {2, 0, -2, 4, 0, 3, 4, 0, 0, 4, 4, -2, 4, 4, 0, 2}.
// Pratt by hand: the 5 zeros take ranks 1..5; |d| = 2 (4 of them) ranks
// 6..9, mean 7.5; |d| = 3 rank 10; |d| = 4 (6 of them) ranks 11..16, mean
// 13.5. w_minus = 2 * 7.5 = 15, w_plus = 2 * 7.5 + 10 + 6 * 13.5 = 106;
// E = (106 + 15) / 2 = 60.5; Var = (4 * 7.5^2 + 10^2 + 6 * 13.5^2) / 4
// = 354.625; z = (106 - 60.5 - 0.5) / sqrt(354.625) = 2.3896144697553523,
// p = 0.01686606703602429 (scipy.stats.wilcoxon(x, y, zero_method='pratt',
// method='asymptotic', correction=True)). Dropping the zeros instead would give
// p = 0.012374099294697877 (zero_method='wilcox'), no continuity
// correction 0.015684919934064588. Rank-biserial (106 - 15) / 136.
TEST(Wilcoxon, PrattZerosAndTiesMatchHandComputationAndScipy) {
  const std::vector<double> x = {12, 15, 11, 18, 14, 14, 20, 9, 13, 16, 17, 10, 15, 19, 12, 14};
  const std::vector<double> y = {10, 15, 13, 14, 14, 11, 16, 9, 13, 12, 13, 12, 11, 15, 12, 12};
  const WilcoxonResult r = *wilcoxon_signed_rank(x, y);
  EXPECT_EQ(r.zeros, 5u);
  EXPECT_TRUE(r.has_ties);
  EXPECT_EQ(r.method, PValueMethod::kNormal);
  EXPECT_EQ(r.w_plus, 106.0);
  EXPECT_EQ(r.w_minus, 15.0);
  EXPECT_NEAR(r.z, 2.3896144697553523, 1e-13);
  EXPECT_NEAR(r.p_value, 0.01686606703602429, 1e-13);
  EXPECT_DOUBLE_EQ(r.rank_biserial, 91.0 / 136.0);
  EXPECT_DOUBLE_EQ(*matched_pairs_rank_biserial(x, y), 91.0 / 136.0);
  EXPECT_EQ(wilcoxon_signed_rank(x, y, TestMethod::kExact).status().code(), Status::Code::kInvalidArgument);
}

// Student's sleep data (see statistics_test.cc), in tenths of hours: one
// zero and one tie; every non-zero difference negative. Pratt: the zero
// takes rank 1, the others 2..10 with the tied 13s at 5.5; w_plus = 0,
// E = 54 / 2 = 27, Var = (4 + 9 + 16 + 2 * 30.25 + 49 + 64 + 81 + 100) / 4
// = 95.875, z = -26.5 / sqrt(95.875) = -2.706407482297276,
// p = 0.006801553132897053 (scipy.stats.wilcoxon, zero_method='pratt',
// method='asymptotic', correction=True). Dropping the zero instead (the
// rule of R's wilcox.test) gives 0.009090698015925044
// (zero_method='wilcox'), so the two rules are told apart.
TEST(Wilcoxon, StudentSleepDataWithPratt) {
  const std::vector<double> g1 = {7, -16, -2, -12, -1, 34, 37, 8, 0, 20};
  const std::vector<double> g2 = {19, 8, 11, 1, -1, 44, 55, 16, 46, 34};
  const WilcoxonResult r = *wilcoxon_signed_rank(g1, g2);
  EXPECT_EQ(r.zeros, 1u);
  EXPECT_EQ(r.w_plus, 0.0);
  EXPECT_EQ(r.w_minus, 54.0);
  EXPECT_NEAR(r.z, -2.706407482297276, 1e-13);
  EXPECT_NEAR(r.p_value, 0.006801553132897053, 1e-14);
  EXPECT_DOUBLE_EQ(r.rank_biserial, -54.0 / 55.0);
}

// 115 pairs: x_i = (7919 i mod 1000) / 100, y_i = x_i + ((31 i mod 17) - 7) / 4
// (7 zero differences, many ties): scipy.stats.wilcoxon(x, y,
// zero_method='pratt', method='asymptotic', correction=True):
// p = 0.04468632303701204 (zeros dropped: 0.039899819319849476; no
// continuity correction: 0.04453795109272128).
TEST(Wilcoxon, StudySizeMatchesScipy) {
  std::vector<double> x, y;
  for (int i = 0; i < 115; ++i) {
    x.push_back(static_cast<double>((i * 7919) % 1000) / 100);
    y.push_back(x.back() + static_cast<double>((i * 31) % 17 - 7) / 4);
  }
  const WilcoxonResult r = *wilcoxon_signed_rank(x, y);
  EXPECT_EQ(r.zeros, 7u);
  EXPECT_EQ(r.method, PValueMethod::kNormal);
  EXPECT_NEAR(r.p_value, 0.04468632303701204, 1e-13);
}

TEST(Wilcoxon, ExactAgreesWithBruteForceEnumeration) {
  const std::vector<double> y(10, 0.0);
  const std::vector<std::vector<double>> xs = {
      {1, 2, 3, 4, 5, 6, 7, 8, 9, 10},       {-1, 2, -3, 4, -5, 6, -7, 8, -9, 10},
      {-1, -2, -3, 4, 5, 6, 7, 8, 9, -10},  {1.5, -2.5, 3.5, -4.5, 5.5, -6.5, -7.5, 8.5, 9.5, -0.5},
      {-10, -9, -8, -7, 6, 5, 4, 3, 2, -1}, {-1, -2, -3, -4, -5, -6, -7, -8, -9, 10}};
  for (const auto& x : xs) {
    const WilcoxonResult r = *wilcoxon_signed_rank(x, y);
    EXPECT_EQ(r.method, PValueMethod::kExact);
    EXPECT_NEAR(r.p_value, brute_force_signed_rank_p(x, y), 1e-14);
  }
}

TEST(Wilcoxon, SwapShiftAndExactAgainstNormal) {
  const WilcoxonResult xy = *wilcoxon_signed_rank(kFirst, kSecond);
  const WilcoxonResult yx = *wilcoxon_signed_rank(kSecond, kFirst);
  EXPECT_EQ(xy.w_plus, yx.w_minus);
  EXPECT_EQ(xy.p_value, yx.p_value);
  EXPECT_EQ(xy.rank_biserial, -yx.rank_biserial);
  // The same shift of both members of every pair changes no difference's rank.
  const std::vector<double> x = {12, 15, 11, 18, 14, 14, 20, 9, 13, 16, 17, 10, 15, 19, 12, 14};
  const std::vector<double> y = {10, 15, 13, 14, 14, 11, 16, 9, 13, 12, 13, 12, 11, 15, 12, 12};
  std::vector<double> sx, sy;
  for (double v : x) sx.push_back(v + 64);
  for (double v : y) sy.push_back(v + 64);
  EXPECT_EQ(wilcoxon_signed_rank(x, y)->p_value, wilcoxon_signed_rank(sx, sy)->p_value);
  // 40 pairs without ties: exact p = 0.06616061626664305, normal
  // 0.06654465496858146 (scipy.stats.wilcoxon(d, method='exact' /
  // 'asymptotic', correction=True)), within 0.001 of each other.
  std::vector<double> a, b(40, 0.0);
  for (int i = 1; i <= 40; ++i) a.push_back(i % 3 == 0 ? -i : i);
  const double exact = wilcoxon_signed_rank(a, b)->p_value;
  const double normal = wilcoxon_signed_rank(a, b, TestMethod::kNormal)->p_value;
  EXPECT_NEAR(exact, 0.06616061626664305, 1e-14);
  EXPECT_NEAR(normal, 0.06654465496858146, 1e-14);
  EXPECT_NEAR(exact, normal, 0.001);
}

TEST(Wilcoxon, DegenerateAndBadInput) {
  const std::vector<double> same = {4, 4, 4};
  const WilcoxonResult flat = *wilcoxon_signed_rank(same, same);
  EXPECT_EQ(flat.zeros, 3u);
  EXPECT_EQ(flat.p_value, 1.0);
  EXPECT_EQ(flat.z, 0.0);
  EXPECT_EQ(flat.rank_biserial, 0.0);
  const std::vector<double> one = {2};
  const std::vector<double> other = {1};
  EXPECT_EQ(wilcoxon_signed_rank(one, other)->p_value, 1.0);  // P(W >= 1) = 1/2, doubled
  EXPECT_EQ(wilcoxon_signed_rank(one, same).status().message(),
            "x, y: paired samples need equal sizes, got 1 and 3");
  const std::vector<double> empty;
  EXPECT_EQ(wilcoxon_signed_rank(empty, empty).status().message(), "x: empty sample");
  const std::vector<double> with_inf = {1, kInf, 3};
  EXPECT_EQ(wilcoxon_signed_rank(same, with_inf).status().message(), "y[1]: must be finite, got inf");
  EXPECT_EQ(matched_pairs_rank_biserial(one, same).status().code(), Status::Code::kInvalidArgument);
  std::vector<double> big(201, 1.0), zero(201, 0.0);
  for (std::size_t i = 0; i < big.size(); ++i) big[i] = static_cast<double>(i + 1);
  EXPECT_EQ(wilcoxon_signed_rank(big, zero, TestMethod::kExact).status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(wilcoxon_signed_rank(big, zero)->method, PValueMethod::kNormal);
}

}  // namespace
}  // namespace mg::analysis
