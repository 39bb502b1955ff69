// analysis/bootstrap.h: percentile intervals against bootstrap
// distributions that can be enumerated by hand, against normal theory for
// study-size samples, determinism by seed, and bad input.
#include "analysis/bootstrap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "analysis/statistics.h"

namespace mg::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

BootstrapOptions options(double level, std::size_t resamples = 4000, std::uint64_t seed = 7) {
  BootstrapOptions o;
  o.level = level;
  o.resamples = resamples;
  o.seed = seed;
  return o;
}

// Paired differences d = {0, 1}: a resample of 2 pairs drawn with
// replacement has mean 0 (1/4), 0.5 (1/2) or 1 (1/4). The 10 % and 90 %
// quantiles of that distribution are 0 and 1, the 40 % and 60 % ones are
// both 0.5; with B = 4000 the sampled quantiles are those values except with
// a probability below 1e-20. Drawing without replacement, or resampling x
// and y separately, would give other intervals ([0.5, 0.5], and a spread of
// values -1 .. 1).
TEST(Bootstrap, PairedMeanFollowsTheEnumeratedBootstrapDistribution) {
  const std::vector<double> x = {3, 4};
  const std::vector<double> y = {3, 3};
  const BootstrapInterval wide = *bootstrap_paired_mean_difference(x, y, options(0.8));
  EXPECT_EQ(wide.estimate, 0.5);
  EXPECT_EQ(wide.lower, 0.0);
  EXPECT_EQ(wide.upper, 1.0);
  EXPECT_EQ(wide.level, 0.8);
  EXPECT_EQ(wide.resamples, 4000u);
  const BootstrapInterval narrow = *bootstrap_paired_mean_difference(x, y, options(0.2));
  EXPECT_EQ(narrow.lower, 0.5);
  EXPECT_EQ(narrow.upper, 0.5);
}

// x = {0, 1}, y = {5, 5}: mean(x*) - mean(y*) is -5, -4.5 or -4 with
// probabilities 1/4, 1/2, 1/4: the 80 % interval is [-5, -4].
TEST(Bootstrap, MeanDifferenceFollowsTheEnumeratedBootstrapDistribution) {
  const std::vector<double> x = {0, 1};
  const std::vector<double> y = {5, 5};
  const BootstrapInterval r = *bootstrap_mean_difference(x, y, options(0.8));
  EXPECT_EQ(r.estimate, -4.5);
  EXPECT_EQ(r.lower, -5.0);
  EXPECT_EQ(r.upper, -4.0);
}

// x = {1, 3}, y = {0, 2}; A12(x, y) = 3/4 (1 > 0, 3 > 0, 3 > 2 of 4 pairs).
// With kx the number of 3s in x* and ky the number of 2s in y* (each 0, 1,
// 2 with probabilities 1/4, 1/2, 1/4): A12* = (kx + (2 - kx)(2 - ky) / 2) / 2,
// so P(A12* = 0) = 1/16, P(0.5) = 4/16, P(0.75) = 4/16, P(1) = 7/16. The
// 10 % quantile lies in the 0.5 step (cumulative 1/16 .. 5/16), the 90 %
// one in the 1 step: the 80 % interval is [0.5, 1].
TEST(Bootstrap, A12FollowsTheEnumeratedBootstrapDistribution) {
  const std::vector<double> x = {1, 3};
  const std::vector<double> y = {0, 2};
  const BootstrapInterval r = *bootstrap_a12(x, y, options(0.8));
  EXPECT_EQ(r.estimate, 0.75);
  EXPECT_EQ(r.lower, 0.5);
  EXPECT_EQ(r.upper, 1.0);
}

// For 115 runs per setting the bootstrap distribution of a mean difference
// is close to normal with standard error sqrt(((n1-1)/n1) s1^2 / n1 +
// ((n2-1)/n2) s2^2 / n2) (the bootstrap's plug-in variance), so the 95 %
// percentile interval is close to the estimate -+ 1.96 of that.
TEST(Bootstrap, StudySizeMeanDifferenceAgreesWithNormalTheory) {
  std::vector<double> x, y;
  for (int i = 0; i < 115; ++i) {
    x.push_back(static_cast<double>((i * 7919) % 1000) / 100);
    y.push_back(static_cast<double>((i * 104729 + 13) % 1000) / 100 + 0.8);
  }
  const double n = 115;
  const double sx = *sample_sd(x);
  const double sy = *sample_sd(y);
  const double se = std::sqrt((n - 1) / n * (sx * sx + sy * sy) / n);
  const BootstrapInterval r = *bootstrap_mean_difference(x, y, options(0.95, 4000));
  EXPECT_DOUBLE_EQ(r.estimate, *mean(x) - *mean(y));
  EXPECT_NEAR(r.lower, r.estimate - 1.959963984540054 * se, 0.1 * se);
  EXPECT_NEAR(r.upper, r.estimate + 1.959963984540054 * se, 0.1 * se);
  // The same for the paired form of the same numbers (differences x_i - y_i).
  std::vector<double> d;
  for (std::size_t i = 0; i < x.size(); ++i) d.push_back(x[i] - y[i]);
  const double sed = std::sqrt((n - 1) / n) * *sample_sd(d) / std::sqrt(n);
  const BootstrapInterval p = *bootstrap_paired_mean_difference(x, y, options(0.95, 4000));
  EXPECT_NEAR(p.lower, p.estimate - 1.959963984540054 * sed, 0.1 * sed);
  EXPECT_NEAR(p.upper, p.estimate + 1.959963984540054 * sed, 0.1 * sed);
  // A12 of the same samples: the interval holds the estimate and lies in (0, 1).
  const BootstrapInterval a = *bootstrap_a12(x, y, options(0.95, 2000));
  EXPECT_LT(a.lower, a.estimate);
  EXPECT_GT(a.upper, a.estimate);
  EXPECT_GT(a.lower, 0.0);
  EXPECT_LT(a.upper, 1.0);
}

TEST(Bootstrap, SameSeedSameIntervalOtherSeedOtherInterval) {
  const std::vector<double> x = {1.2, 3.4, 2.2, 5.0, 4.1, 0.3, 2.8};
  const std::vector<double> y = {0.2, 1.4, 2.0, 1.1, 3.9, 0.7};
  const std::vector<double> z = {1.0, 3.0, 2.5, 4.4, 4.0, 0.9, 2.1};
  const BootstrapInterval a = *bootstrap_mean_difference(x, y, options(0.95, 500, 11));
  const BootstrapInterval b = *bootstrap_mean_difference(x, y, options(0.95, 500, 11));
  const BootstrapInterval c = *bootstrap_mean_difference(x, y, options(0.95, 500, 12));
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_TRUE(a.lower != c.lower || a.upper != c.upper);
  const BootstrapInterval p1 = *bootstrap_paired_mean_difference(x, z, options(0.9, 500, 3));
  const BootstrapInterval p2 = *bootstrap_paired_mean_difference(x, z, options(0.9, 500, 3));
  EXPECT_EQ(p1.lower, p2.lower);
  EXPECT_EQ(p1.upper, p2.upper);
  const BootstrapInterval e1 = *bootstrap_a12(x, y, options(0.9, 500, 3));
  const BootstrapInterval e2 = *bootstrap_a12(x, y, options(0.9, 500, 3));
  EXPECT_EQ(e1.lower, e2.lower);
  EXPECT_EQ(e1.upper, e2.upper);
}

TEST(Bootstrap, EqualValuesAndBadInput) {
  const std::vector<double> same = {2, 2, 2};
  const std::vector<double> other = {1, 1};
  const BootstrapInterval flat = *bootstrap_mean_difference(same, other, options(0.95, 200));
  EXPECT_EQ(flat.lower, 1.0);
  EXPECT_EQ(flat.upper, 1.0);
  const BootstrapInterval a12 = *bootstrap_a12(same, other, options(0.95, 200));
  EXPECT_EQ(a12.lower, 1.0);
  EXPECT_EQ(a12.upper, 1.0);
  const std::vector<double> one = {1};
  EXPECT_EQ(bootstrap_mean_difference(one, same).status().message(), "x: needs at least 2 values, got 1");
  EXPECT_EQ(bootstrap_a12(same, one).status().message(), "y: needs at least 2 values, got 1");
  EXPECT_EQ(bootstrap_paired_mean_difference(same, other).status().message(),
            "x, y: paired samples need equal sizes, got 3 and 2");
  const std::vector<double> with_nan = {1, kNaN};
  EXPECT_EQ(bootstrap_a12(with_nan, same).status().message(), "x[1]: NaN");
  EXPECT_EQ(bootstrap_mean_difference(same, other, options(0.95, 0)).status().message(),
            "resamples: must be at least 1, got 0");
  EXPECT_EQ(bootstrap_mean_difference(same, other, options(1.0)).status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(bootstrap_mean_difference(same, other, options(kNaN)).status().code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace mg::analysis
