// Rank tests and effect sizes for comparing two settings of a study
// (docs/statistics.md): the Mann-Whitney U test and the Vargha-Delaney A12
// for independent samples, the Wilcoxon signed-rank test and the
// matched-pairs rank-biserial correlation for paired samples.
//
// Ties get average ranks everywhere. p-values are two-sided. Each test uses
// its exact null distribution when the samples are small and free of ties
// (and, for the signed-rank test, of zero differences), and the normal
// approximation with tie and continuity correction otherwise; the result
// says which one was used.
//
// Bad input is never a crash: an empty sample, a NaN, unequal lengths of
// paired samples or an exact distribution asked for where it does not apply
// give an invalid_argument Status naming the problem. Samples whose values
// are all equal are not an error: the statistic is at its null mean and
// p = 1.
//
// Thread rules: pure functions.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "proto/status.h"

namespace mg::analysis {

// Average ranks: rank 1 for the smallest value; a group of t equal values
// shares the mean of the t ranks it covers. tie_sizes lists every group
// with t >= 2 (in ascending order of value). The statistics refuse NaN
// before they rank; given NaNs anyway, this ranks them after every number,
// as one group of equal values.
struct Ranks {
  std::vector<double> ranks;           // ranks[i] is the rank of values[i]
  std::vector<std::size_t> tie_sizes;  // sizes of the groups of equal values
};
Ranks average_ranks(std::span<const double> values);

enum class TestMethod {
  kAuto,    // exact where the test documents it, normal approximation otherwise
  kExact,   // the exact null distribution; refused where it does not apply
  kNormal,  // the normal approximation with tie and continuity correction
};

enum class PValueMethod { kExact, kNormal };
std::string_view p_value_method_name(PValueMethod method);  // "exact", "normal"

// ---- Independent samples ----

struct MannWhitneyResult {
  double u1 = 0.0;       // U of x: #{(i, j): x_i > y_j} + #{x_i == y_j} / 2
  double u2 = 0.0;       // U of y: n1 n2 - u1
  double z = 0.0;        // normal approximation: (u1 - n1 n2 / 2), continuity-corrected, / sigma
  double p_value = 1.0;  // two-sided
  PValueMethod method = PValueMethod::kExact;
  bool has_ties = false;  // a value occurs more than once in x and y together
};

// The Mann-Whitney U test (Wilcoxon rank-sum test) of x against y.
// u1 = R1 - n1 (n1 + 1) / 2, R1 the sum of x's average ranks in the pooled
// sample. Two-sided p-value:
// - exact (kAuto when there are no ties and n1 <= 20 and n2 <= 20; kExact
//   when there are no ties and n1, n2 <= 50): p = min(1, 2 min(P(U <= u1),
//   P(U >= u1))) under the permutation distribution of U, computed by the
//   recurrence on the largest value of the pooled sample;
// - normal: z = sign(u1 - mu) max(0, |u1 - mu| - 1/2) / sigma, mu = n1 n2 / 2,
//   sigma^2 = n1 n2 / 12 (N + 1 - sum(t^3 - t) / (N (N - 1))), N = n1 + n2,
//   t the tie group sizes; p = 2 P(Z > |z|). All values equal (sigma = 0):
//   z = 0, p = 1.
// REQUIRES: n1, n2 >= 1, no NaN (+-inf allowed: only the order matters).
Result<MannWhitneyResult> mann_whitney_u(std::span<const double> x, std::span<const double> y,
                                         TestMethod method = TestMethod::kAuto);

// The Vargha-Delaney A12 (Vargha and Delaney 2000): the probability that a
// value drawn from x is greater than one drawn from y, ties counting half:
//   A12 = (#{x_i > y_j} + #{x_i == y_j} / 2) / (n1 n2) = u1 / (n1 n2).
// 0.5 means no difference; A12(x, y) = 1 - A12(y, x).
// REQUIRES: n1, n2 >= 1, no NaN (+-inf allowed).
Result<double> vargha_delaney_a12(std::span<const double> x, std::span<const double> y);

// The conventional magnitude of an A12 (Vargha and Delaney 2000), from
// a = max(A12, 1 - A12): negligible a < 0.56, small a < 0.64, medium
// a < 0.71, large otherwise. The comparisons allow 1e-9 of rounding, so a
// value and its mirror image (0.44 and 0.56) get the same label and the
// boundaries themselves belong to the larger magnitude.
enum class EffectMagnitude { kNegligible, kSmall, kMedium, kLarge };
// REQUIRES: 0 <= a12 <= 1 (NaN refused).
Result<EffectMagnitude> a12_magnitude(double a12);
std::string_view effect_magnitude_name(EffectMagnitude m);  // "negligible", "small", ...

// ---- Paired samples ----

struct WilcoxonResult {
  std::size_t n = 0;      // pairs
  std::size_t zeros = 0;  // pairs with x_i == y_i
  double w_plus = 0.0;    // sum of the ranks of |d_i| over d_i = x_i - y_i > 0
  double w_minus = 0.0;   // the same over d_i < 0
  double z = 0.0;         // normal approximation, continuity-corrected
  double p_value = 1.0;   // two-sided
  PValueMethod method = PValueMethod::kExact;
  bool has_ties = false;  // two non-zero |d_i| are equal
  // The matched-pairs rank-biserial correlation (w_plus - w_minus) / (n (n + 1) / 2).
  double rank_biserial = 0.0;
};

// The Wilcoxon signed-rank test of the differences d_i = x_i - y_i.
// Zero differences by Pratt's method (Pratt 1959): all n |d_i| are ranked,
// zeros included (they take the lowest ranks), and the zeros' ranks then
// count for neither w_plus nor w_minus. Ties among the |d_i| get average
// ranks. Under the null hypothesis each non-zero difference is positive or
// negative with probability 1/2, independently:
//   E[w_plus] = sum r_i / 2,  Var[w_plus] = sum r_i^2 / 4  (sums over d_i != 0),
// which for n distinct non-zero differences are n (n + 1) / 4 and
// n (n + 1) (2n + 1) / 24, and include the tie and zero corrections otherwise.
// Two-sided p-value:
// - exact (kAuto when there are no ties and no zeros and n <= 50; kExact
//   when there are no ties and no zeros and n <= 200): p = min(1, 2 min(
//   P(W <= w_plus), P(W >= w_plus))) under the distribution of the sum of a
//   uniformly random subset of {1, ..., n};
// - normal: z = sign(w_plus - E) max(0, |w_plus - E| - 1/2) / sqrt(Var),
//   p = 2 P(Z > |z|). All differences zero (Var = 0): z = 0, p = 1.
// REQUIRES: x.size() == y.size() >= 1, all values finite (the differences
// are subtracted).
Result<WilcoxonResult> wilcoxon_signed_rank(std::span<const double> x, std::span<const double> y,
                                            TestMethod method = TestMethod::kAuto);

// The matched-pairs rank-biserial correlation (Kerby 2014) with the same
// Pratt ranks as wilcoxon_signed_rank:
//   r = (w_plus - w_minus) / (n (n + 1) / 2),
// the share of the total rank sum that favours x minus the share that
// favours y. In [-1, 1]: 1 when every x_i > y_i, -1 when every x_i < y_i,
// 0 when the two balance or all differences are zero; zero differences
// keep their ranks in the denominator, so pairs without difference pull r
// towards 0. r(x, y) = -r(y, x). Without zeros it is Kerby's
// (w_plus - w_minus) / (w_plus + w_minus).
// REQUIRES: x.size() == y.size() >= 1, all values finite.
Result<double> matched_pairs_rank_biserial(std::span<const double> x, std::span<const double> y);

}  // namespace mg::analysis
