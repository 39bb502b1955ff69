// analysis/statistics.h: descriptive statistics, the Student-t interval of
// the mean and Holm's adjustment, on hand-computed and published examples.
#include "analysis/statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace mg::analysis {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// x = {2, 4, 4, 4, 5, 5, 7, 9}: sum 40, mean 5; squared deviations
// 9 + 1 + 1 + 1 + 0 + 0 + 4 + 16 = 32, s^2 = 32 / 7, s = 2.138089935299395;
// sorted, the middle values are 4 and 5, median 4.5.
const std::vector<double> kEight = {2, 4, 4, 4, 5, 5, 7, 9};

TEST(Descriptive, HandComputedValues) {
  EXPECT_DOUBLE_EQ(*mean(kEight), 5.0);
  EXPECT_DOUBLE_EQ(*sample_sd(kEight), std::sqrt(32.0 / 7.0));
  EXPECT_DOUBLE_EQ(*median(kEight), 4.5);
  const std::vector<double> odd = {9, 1, 5};
  EXPECT_DOUBLE_EQ(*median(odd), 5.0);
  const Range r = *min_max(kEight);
  EXPECT_EQ(r.min, 2.0);
  EXPECT_EQ(r.max, 9.0);
}

// The mean of values near 1e308 does not overflow, and a shift of 1e9 does
// not lose the spread of values 1 apart (the second pass).
TEST(Descriptive, LargeValuesKeepTheirMeanAndSpread) {
  const std::vector<double> huge = {1.5e308, 1.7e308, 1.6e308};
  EXPECT_NEAR(*mean(huge) / 1.6e308, 1.0, 1e-15);
  EXPECT_NEAR(*sample_sd(huge) / 1e307, 1.0, 1e-14);
  const std::vector<double> shifted = {1e9 + 1, 1e9 + 2, 1e9 + 3};
  EXPECT_DOUBLE_EQ(*mean(shifted), 1e9 + 2);
  EXPECT_DOUBLE_EQ(*sample_sd(shifted), 1.0);
}

// 95 %: 5 -+ t_{0.975,7} s / sqrt(8) = 5 -+ 2.3646242515927849 * sqrt(4/7)
// = [3.21251208176379, 6.787487918236209]; 90 % with t_{0.95,7}:
// [3.5678331919051978, 6.432166808094802]
// (scipy.stats.t.interval(level, 7, loc=5, scale=scipy.stats.sem(x))).
TEST(MeanInterval, StudentTIntervalOfHandExample) {
  const Interval ci = *mean_confidence_interval(kEight, 0.95);
  EXPECT_NEAR(ci.lower, 3.21251208176379, 1e-13);
  EXPECT_NEAR(ci.upper, 6.787487918236209, 1e-13);
  EXPECT_EQ(ci.level, 0.95);
  const Interval ci90 = *mean_confidence_interval(kEight, 0.90);
  EXPECT_NEAR(ci90.lower, 3.5678331919051978, 1e-13);
  EXPECT_NEAR(ci90.upper, 6.432166808094802, 1e-13);
}

// Student's (1908) sleep data (Cushny and Peebles), the extra hours of
// sleep of 10 patients under two drugs, here in tenths of hours so that
// the differences are exact: d = {-12, -24, -13, -13, 0, -10, -18, -8,
// -46, -14}. The paired t interval published for it (R's t.test on the
// `sleep` data set) is [-2.4598858, -0.7001142] hours; in full precision
// [-24.59885763276983, -7.001142367230175] tenths (scipy.stats.t.interval).
TEST(MeanInterval, StudentSleepDataMatchesThePublishedInterval) {
  const std::vector<double> d = {-12, -24, -13, -13, 0, -10, -18, -8, -46, -14};
  const Interval ci = *mean_confidence_interval(d, 0.95);
  EXPECT_NEAR(ci.lower, -24.59885763276983, 1e-12);
  EXPECT_NEAR(ci.upper, -7.001142367230175, 1e-12);
  EXPECT_NEAR(ci.lower / 10, -2.4598858, 5e-8);
  EXPECT_NEAR(ci.upper / 10, -0.7001142, 5e-8);
}

TEST(MeanInterval, AllEqualValuesGiveAPointInterval) {
  const std::vector<double> same = {3.25, 3.25, 3.25};
  const Interval ci = *mean_confidence_interval(same, 0.95);
  EXPECT_EQ(ci.lower, 3.25);
  EXPECT_EQ(ci.upper, 3.25);
  EXPECT_EQ(*sample_sd(same), 0.0);
}

TEST(Describe, CollectsEverythingAndLeavesSpreadOutForOneValue) {
  const Summary s = *describe(kEight, 0.95);
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  ASSERT_TRUE(s.sd.has_value());
  EXPECT_DOUBLE_EQ(*s.sd, std::sqrt(32.0 / 7.0));
  EXPECT_DOUBLE_EQ(s.median, 4.5);
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
  ASSERT_TRUE(s.mean_ci.has_value());
  EXPECT_NEAR(s.mean_ci->lower, 3.21251208176379, 1e-13);

  const std::vector<double> one = {7.5};
  const Summary single = *describe(one);
  EXPECT_EQ(single.n, 1u);
  EXPECT_EQ(single.mean, 7.5);
  EXPECT_EQ(single.median, 7.5);
  EXPECT_FALSE(single.sd.has_value());
  EXPECT_FALSE(single.mean_ci.has_value());
}

TEST(Descriptive, BadSamplesAreNamedErrors) {
  const std::vector<double> empty;
  const std::vector<double> one = {1.0};
  const std::vector<double> with_nan = {1.0, kNaN, 2.0};
  const std::vector<double> with_inf = {1.0, 2.0, -kInf};
  EXPECT_EQ(mean(empty).status().message(), "x: empty sample");
  EXPECT_EQ(sample_sd(one).status().message(), "x: needs at least 2 values, got 1");
  EXPECT_EQ(mean_confidence_interval(one, 0.95).status().message(), "x: needs at least 2 values, got 1");
  EXPECT_EQ(median(with_nan).status().message(), "x[1]: NaN");
  EXPECT_EQ(mean(with_inf).status().message(), "x[2]: must be finite, got -inf");
  EXPECT_EQ(describe(with_inf).status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(min_max(empty).status().message(), "x: empty sample");
  EXPECT_EQ(mean_confidence_interval(kEight, 1.0).status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(mean_confidence_interval(kEight, kNaN).status().code(), Status::Code::kInvalidArgument);
  // Order statistics accept infinities, which rank like any value.
  EXPECT_EQ(*median(with_inf), 1.0);
  EXPECT_EQ(min_max(with_inf)->min, -kInf);
  const std::vector<double> opposite = {-kInf, kInf};
  EXPECT_EQ(median(opposite).status().code(), Status::Code::kInvalidArgument);
}

// p = {0.01, 0.04, 0.03, 0.005}, m = 4. Sorted: 0.005, 0.01, 0.03, 0.04;
// times m - j + 1 = 4, 3, 2, 1: 0.02, 0.03, 0.06, 0.04; running maximum:
// 0.02, 0.03, 0.06, 0.06. Back in input order: {0.03, 0.06, 0.06, 0.02}.
// (Plain Bonferroni would give {0.04, 0.16, 0.12, 0.02}; without the
// running maximum the last would be 0.04.)
TEST(Holm, HandComputedStepDown) {
  const std::vector<double> p = {0.01, 0.04, 0.03, 0.005};
  const std::vector<double> adjusted = *holm_adjust(p);
  ASSERT_EQ(adjusted.size(), 4u);
  EXPECT_NEAR(adjusted[0], 0.03, 1e-15);
  EXPECT_NEAR(adjusted[1], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[2], 0.06, 1e-15);
  EXPECT_NEAR(adjusted[3], 0.02, 1e-15);
}

// Six pairs of four settings: {0.5, 0.6, ...} scaled past 1 are capped;
// equal p-values get equal adjusted values whatever their order.
TEST(Holm, CapsAtOneAndTreatsEqualValuesAlike) {
  const std::vector<double> p = {0.5, 0.002, 0.6, 0.002, 0.01, 0.2};
  const std::vector<double> a = *holm_adjust(p);
  // Sorted 0.002, 0.002, 0.01, 0.2, 0.5, 0.6 times 6..1:
  // 0.012, 0.010 -> 0.012, 0.04, 0.6, 1.0 (capped), 0.6 -> 1.0.
  EXPECT_NEAR(a[1], 0.012, 1e-15);
  EXPECT_NEAR(a[3], 0.012, 1e-15);
  EXPECT_NEAR(a[4], 0.04, 1e-15);
  EXPECT_NEAR(a[5], 0.6, 1e-15);
  EXPECT_EQ(a[0], 1.0);
  EXPECT_EQ(a[2], 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_GE(a[i], p[i]);
}

TEST(Holm, EmptyAndBadInput) {
  const std::vector<double> none;
  EXPECT_TRUE(holm_adjust(none)->empty());
  const std::vector<double> single = {0.03};
  EXPECT_EQ(holm_adjust(single)->at(0), 0.03);
  const std::vector<double> bad = {0.1, kNaN};
  EXPECT_EQ(holm_adjust(bad).status().code(), Status::Code::kInvalidArgument);
  const std::vector<double> negative = {-0.1};
  EXPECT_EQ(holm_adjust(negative).status().code(), Status::Code::kInvalidArgument);
  const std::vector<double> above = {1.5};
  EXPECT_EQ(holm_adjust(above).status().code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace mg::analysis
