// Bootstrap confidence intervals (Efron and Tibshirani 1993) for the
// comparisons of two settings (docs/statistics.md, "Bootstrap"): the
// difference of means and the A12 of two independent samples, and the mean
// of paired differences.
//
// Method: B resamples, each drawn with replacement from each sample
// separately (from the pairs, for paired samples), the statistic computed on
// every resample, and the percentile interval: the (1 - level) / 2 and
// (1 + level) / 2 quantiles of the B values, a quantile taken as the linear
// interpolation between order statistics (q-quantile at position
// (B - 1) q, 0-based, of the sorted values). The estimate is the statistic
// of the original samples.
//
// Deterministic: resample k draws its indices from an Rng stream derived
// from options.seed and the kind of interval (proto/rng.h), so the same
// samples, seed and B give the same interval on every machine.
//
// Bad input is never a crash: a sample of fewer than 2 values (its
// resamples would all be the same), a NaN or infinity where means are
// taken, resamples = 0 or a level outside (0, 1) give an invalid_argument
// Status. All-equal samples give an interval of width 0.
//
// Cost: B (n1 + n2) draws for the means, B (n1 + n2) log(n1 + n2) for A12.
//
// Thread rules: pure functions (each call makes its own Rng).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "proto/status.h"

namespace mg::analysis {

struct BootstrapOptions {
  std::size_t resamples = 10000;  // B; at least 1, and 1000 or more for a 95 % interval worth reading
  double level = 0.95;
  std::uint64_t seed = 1;
};

struct BootstrapInterval {
  double estimate = 0.0;  // the statistic of the samples given
  double lower = 0.0;
  double upper = 0.0;
  double level = 0.0;
  std::size_t resamples = 0;
};

// mean(x) - mean(y) for independent samples.
// REQUIRES: n1, n2 >= 2, all values finite.
Result<BootstrapInterval> bootstrap_mean_difference(std::span<const double> x, std::span<const double> y,
                                                    const BootstrapOptions& options = {});

// A12(x, y) (analysis/rank_tests.h) for independent samples.
// REQUIRES: n1, n2 >= 2, no NaN (+-inf allowed).
Result<BootstrapInterval> bootstrap_a12(std::span<const double> x, std::span<const double> y,
                                        const BootstrapOptions& options = {});

// mean(x_i - y_i) for paired samples; the pairs are resampled.
// REQUIRES: x.size() == y.size() >= 2, all values finite.
Result<BootstrapInterval> bootstrap_paired_mean_difference(std::span<const double> x, std::span<const double> y,
                                                           const BootstrapOptions& options = {});

}  // namespace mg::analysis
