// Descriptive statistics of one sample, the Student-t confidence interval
// of its mean, and the Holm-Bonferroni adjustment of a family of p-values
// (docs/statistics.md). The rank tests and effect sizes are in
// analysis/rank_tests.h, the bootstrap intervals in analysis/bootstrap.h.
//
// Bad input is never a crash: every function checks its sample
// (analysis/sample.h) and returns an invalid_argument Status naming the
// problem ("x: needs at least 2 values, got 1"); an all-equal sample is not
// an error (sd 0, an interval of width 0).
//
// Thread rules: pure functions.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include "proto/status.h"

namespace mg::analysis {

// The arithmetic mean (sum x_i) / n. REQUIRES: n >= 1, all values finite.
Result<double> mean(std::span<const double> x);

// The sample standard deviation s = sqrt(sum (x_i - mean)^2 / (n - 1))
// (Bessel's correction). REQUIRES: n >= 2, all values finite.
Result<double> sample_sd(std::span<const double> x);

// The median: the middle value of the sorted sample, or the mean of the two
// middle values when n is even. REQUIRES: n >= 1, no NaN (infinities allowed;
// the mean of -inf and +inf as the two middle values is refused).
Result<double> median(std::span<const double> x);

struct Range {
  double min = 0.0;
  double max = 0.0;
};
// The smallest and largest value. REQUIRES: n >= 1, no NaN (infinities allowed).
Result<Range> min_max(std::span<const double> x);

// A two-sided confidence interval [lower, upper] at `level` (0.95 for 95 %).
struct Interval {
  double lower = 0.0;
  double upper = 0.0;
  double level = 0.0;
};

// The Student-t interval of the mean:
//   mean -+ t_{(1+level)/2, n-1} * s / sqrt(n),
// t the quantile of Student's t with n - 1 degrees of freedom
// (analysis/distributions.h). An all-equal sample gives [mean, mean].
// REQUIRES: n >= 2, all values finite, 0 < level < 1.
Result<Interval> mean_confidence_interval(std::span<const double> x, double level);

// All of the above at once, for a table row. sd and mean_ci are empty when
// n = 1 (they need two values); the rest as above.
struct Summary {
  std::size_t n = 0;
  double mean = 0.0;
  std::optional<double> sd;
  double median = 0.0;
  double min = 0.0;
  double max = 0.0;
  std::optional<Interval> mean_ci;
};
// REQUIRES: n >= 1, all values finite, 0 < level < 1.
Result<Summary> describe(std::span<const double> x, double level = 0.95);

// Holm's step-down adjustment of m p-values (Holm 1979). With p sorted
// ascending as p_(1) <= ... <= p_(m),
//   adjusted_(i) = max_{j <= i} min(1, (m - j + 1) p_(j)),
// which is monotone in the sorted order and at most 1; the result is given
// back in the order of the input. Equal p-values get equal adjusted values.
// Reject hypothesis i at family-wise level alpha when adjusted[i] <= alpha.
// REQUIRES: every p in [0, 1] (NaN refused). An empty input gives an empty result.
Result<std::vector<double>> holm_adjust(std::span<const double> p);

}  // namespace mg::analysis
