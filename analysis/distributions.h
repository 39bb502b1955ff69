// Distribution functions the tests and intervals of analysis/ need: the
// regularized incomplete beta function, the standard normal and Student's t
// distributions (docs/statistics.md, "Distributions").
//
// These are plain numeric functions in the manner of <cmath>: an argument
// outside the stated domain gives NaN (never a crash, never an assert), and
// the statistics built on them check their inputs and report a Status.
//
// Accuracy (checked against 40-digit arithmetic): about 1e-14 relative for
// Student's t up to 1e4 degrees of freedom; the continued fraction's first
// terms cancel for large df/2, so the error grows to about 1e-12 at 1e6.
//
// Thread rules: pure functions. They call std::lgamma, which in glibc also
// stores the sign of the result in the global `signgam`; nothing here reads
// it, so concurrent calls give correct results.
#pragma once

namespace mg::analysis {

// I_x(a, b) = B(x; a, b) / B(a, b), the regularized incomplete beta
// function, for a > 0, b > 0, 0 <= x <= 1; NaN otherwise.
double regularized_incomplete_beta(double a, double b, double x);

// Standard normal: P(Z <= z) and P(Z > z), accurate in both tails
// (from std::erfc). normal_cdf(-inf) = 0, normal_cdf(+inf) = 1; NaN gives NaN.
double normal_cdf(double z);
double normal_sf(double z);

// Student's t with df > 0 degrees of freedom (df need not be an integer):
// P(T <= t) and P(T > t), from
//   P(T > t) = I_{df/(df+t^2)}(df/2, 1/2) / 2   for t >= 0,
// with the complementary form I_{t^2/(df+t^2)}(1/2, df/2) where that is
// the more accurate one. NaN for df <= 0 or a NaN argument.
double student_t_cdf(double t, double df);
double student_t_sf(double t, double df);

// The p-quantile of Student's t: the t with P(T <= t) = p, for 0 < p < 1 and
// df > 0 (NaN otherwise). Found by bisection on student_t_sf down to
// adjacent doubles, so it is as exact as the distribution function.
double student_t_quantile(double p, double df);

}  // namespace mg::analysis
