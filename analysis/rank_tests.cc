#include "analysis/rank_tests.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "analysis/distributions.h"
#include "analysis/sample.h"

namespace mg::analysis {
namespace {

// Where the exact distributions are used (see rank_tests.h).
constexpr std::size_t kMannWhitneyAutoExact = 20;
constexpr std::size_t kMannWhitneyMaxExact = 50;
constexpr std::size_t kWilcoxonAutoExact = 50;
constexpr std::size_t kWilcoxonMaxExact = 200;

// Two-sided p from a null distribution pmf[k] = P(S = k) and an observed
// integral statistic s: min(1, 2 min(P(S <= s), P(S >= s))).
double two_sided_exact(const std::vector<double>& pmf, std::size_t s) {
  double below = 0.0;
  for (std::size_t k = 0; k <= s; ++k) below += pmf[k];
  double above = 0.0;
  for (std::size_t k = s; k < pmf.size(); ++k) above += pmf[k];
  return std::min(1.0, 2.0 * std::min(below, above));
}

// The null distribution of U for samples of n1 and n2 distinct values:
// P(U = u), u = 0 .. n1 n2. With i values of x and j of y left, the largest
// of them is an x with probability i / (i + j), and then it exceeds all j
// values of y: P_{i,j}(u) = i/(i+j) P_{i-1,j}(u - j) + j/(i+j) P_{i,j-1}(u).
// Probabilities rather than counts keep every term positive and in range.
std::vector<double> mann_whitney_pmf(std::size_t n1, std::size_t n2) {
  // row[j] holds P_{i,j} for the current i.
  std::vector<std::vector<double>> row(n2 + 1, std::vector<double>{1.0});
  for (std::size_t i = 1; i <= n1; ++i) {
    std::vector<std::vector<double>> next(n2 + 1);
    next[0] = {1.0};
    for (std::size_t j = 1; j <= n2; ++j) {
      std::vector<double> pmf(i * j + 1, 0.0);
      const double total = static_cast<double>(i + j);
      const double px = static_cast<double>(i) / total;
      const double py = static_cast<double>(j) / total;
      for (std::size_t u = 0; u < row[j].size(); ++u) pmf[u + j] += px * row[j][u];
      for (std::size_t u = 0; u < next[j - 1].size(); ++u) pmf[u] += py * next[j - 1][u];
      next[j] = std::move(pmf);
    }
    row = std::move(next);
  }
  return row[n2];
}

// The null distribution of the signed-rank sum for n distinct non-zero
// differences: the sum of a uniformly random subset of {1, ..., n}.
std::vector<double> signed_rank_pmf(std::size_t n) {
  std::vector<double> pmf(n * (n + 1) / 2 + 1, 0.0);
  pmf[0] = 1.0;
  std::size_t top = 0;
  for (std::size_t k = 1; k <= n; ++k) {
    top += k;
    for (std::size_t s = top; s >= k; --s) pmf[s] = 0.5 * pmf[s] + 0.5 * pmf[s - k];
    for (std::size_t s = std::min(k, top + 1); s-- > 0;) pmf[s] *= 0.5;
  }
  return pmf;
}

// Continuity-corrected z: the deviation moved 1/2 towards 0, never past it.
double corrected_z(double deviation, double sd) {
  if (sd <= 0.0) return 0.0;
  const double magnitude = std::max(0.0, std::fabs(deviation) - 0.5) / sd;
  return deviation < 0.0 ? -magnitude : magnitude;
}

double two_sided_normal(double z) { return std::min(1.0, 2.0 * normal_sf(std::fabs(z))); }

// u1 of x against y from the pooled ranks, with the pooled tie groups.
struct PooledU {
  double u1 = 0.0;
  std::vector<std::size_t> tie_sizes;
};
PooledU pooled_u(std::span<const double> x, std::span<const double> y) {
  std::vector<double> pooled(x.begin(), x.end());
  pooled.insert(pooled.end(), y.begin(), y.end());
  Ranks r = average_ranks(pooled);
  const double r1 = std::accumulate(r.ranks.begin(), r.ranks.begin() + static_cast<std::ptrdiff_t>(x.size()), 0.0);
  const double n1 = static_cast<double>(x.size());
  return {r1 - n1 * (n1 + 1.0) / 2.0, std::move(r.tie_sizes)};
}

Status check_method(TestMethod method, bool ties, bool zeros, std::size_t n, std::size_t limit,
                    std::string_view test) {
  if (method != TestMethod::kExact) return Status::ok();
  const std::string name(test);
  if (ties) return Status::invalid_argument(name + ": the exact distribution needs samples without ties");
  if (zeros) return Status::invalid_argument(name + ": the exact distribution needs no zero differences");
  if (n > limit) {
    return Status::invalid_argument(name + ": the exact distribution is computed for at most " +
                                    std::to_string(limit) + " values per sample, got " + std::to_string(n));
  }
  return Status::ok();
}

Status check_pairs(std::span<const double> x, std::span<const double> y) {
  MG_RETURN_IF_ERROR(check_sample(x, "x", 1, Values::kFinite));
  MG_RETURN_IF_ERROR(check_sample(y, "y", 1, Values::kFinite));
  if (x.size() != y.size()) {
    return Status::invalid_argument("x, y: paired samples need equal sizes, got " + std::to_string(x.size()) +
                                    " and " + std::to_string(y.size()));
  }
  return Status::ok();
}

// The Pratt signed ranks of d = x - y: w_plus, w_minus, and the null moments.
struct SignedRanks {
  std::size_t zeros = 0;
  double w_plus = 0.0;
  double w_minus = 0.0;
  double mean = 0.0;      // E[w_plus]
  double variance = 0.0;  // Var[w_plus]
  bool ties = false;      // among the non-zero |d|
};
SignedRanks signed_ranks(std::span<const double> x, std::span<const double> y) {
  std::vector<double> magnitude(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) magnitude[i] = std::fabs(x[i] - y[i]);
  const Ranks r = average_ranks(magnitude);
  SignedRanks s;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = x[i] - y[i];
    if (d == 0.0) {
      ++s.zeros;
      continue;
    }
    (d > 0.0 ? s.w_plus : s.w_minus) += r.ranks[i];
    s.mean += r.ranks[i] / 2.0;
    s.variance += r.ranks[i] * r.ranks[i] / 4.0;
  }
  // The zeros form one tie group of their own (when there are two or more).
  const std::size_t zero_groups = s.zeros >= 2 ? 1 : 0;
  s.ties = r.tie_sizes.size() > zero_groups;
  return s;
}

}  // namespace

Ranks average_ranks(std::span<const double> values) {
  // A total order: NaN after every number, NaNs equal among themselves.
  auto less = [&](std::size_t a, std::size_t b) {
    const bool nan_a = std::isnan(values[a]);
    const bool nan_b = std::isnan(values[b]);
    return nan_a || nan_b ? (!nan_a && nan_b) : values[a] < values[b];
  };
  auto same = [&](std::size_t a, std::size_t b) { return !less(a, b) && !less(b, a); };
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), less);
  Ranks r;
  r.ranks.resize(values.size());
  for (std::size_t start = 0; start < order.size();) {
    std::size_t end = start + 1;
    while (end < order.size() && same(order[end], order[start])) ++end;
    // Positions start .. end-1 hold ranks start+1 .. end; their mean:
    const double rank = static_cast<double>(start + 1 + end) / 2.0;
    for (std::size_t k = start; k < end; ++k) r.ranks[order[k]] = rank;
    if (end - start >= 2) r.tie_sizes.push_back(end - start);
    start = end;
  }
  return r;
}

std::string_view p_value_method_name(PValueMethod method) {
  return method == PValueMethod::kExact ? "exact" : "normal";
}

Result<MannWhitneyResult> mann_whitney_u(std::span<const double> x, std::span<const double> y,
                                         TestMethod method) {
  MG_RETURN_IF_ERROR(check_sample(x, "x", 1, Values::kOrdered));
  MG_RETURN_IF_ERROR(check_sample(y, "y", 1, Values::kOrdered));
  const PooledU pooled = pooled_u(x, y);
  const double n1 = static_cast<double>(x.size());
  const double n2 = static_cast<double>(y.size());
  MannWhitneyResult res;
  res.u1 = pooled.u1;
  res.u2 = n1 * n2 - pooled.u1;
  res.has_ties = !pooled.tie_sizes.empty();
  const std::size_t larger = std::max(x.size(), y.size());
  MG_RETURN_IF_ERROR(check_method(method, res.has_ties, false, larger, kMannWhitneyMaxExact, "mann_whitney_u"));

  const double total = n1 + n2;
  double tie_sum = 0.0;
  for (std::size_t t : pooled.tie_sizes) {
    const double td = static_cast<double>(t);
    tie_sum += td * td * td - td;
  }
  const double variance = n1 * n2 / 12.0 * ((total + 1.0) - tie_sum / (total * (total - 1.0)));
  res.z = corrected_z(res.u1 - n1 * n2 / 2.0, std::sqrt(std::max(0.0, variance)));

  const bool exact = method == TestMethod::kExact ||
                     (method == TestMethod::kAuto && !res.has_ties && larger <= kMannWhitneyAutoExact);
  if (exact) {
    res.method = PValueMethod::kExact;
    // Without ties u1 is an integer.
    res.p_value = two_sided_exact(mann_whitney_pmf(x.size(), y.size()), static_cast<std::size_t>(res.u1));
  } else {
    res.method = PValueMethod::kNormal;
    res.p_value = two_sided_normal(res.z);
  }
  return res;
}

Result<double> vargha_delaney_a12(std::span<const double> x, std::span<const double> y) {
  MG_RETURN_IF_ERROR(check_sample(x, "x", 1, Values::kOrdered));
  MG_RETURN_IF_ERROR(check_sample(y, "y", 1, Values::kOrdered));
  return pooled_u(x, y).u1 / (static_cast<double>(x.size()) * static_cast<double>(y.size()));
}

Result<EffectMagnitude> a12_magnitude(double a12) {
  if (!(a12 >= 0.0 && a12 <= 1.0)) {
    return Status::invalid_argument("a12: must be in [0, 1], got " + std::to_string(a12));
  }
  constexpr double kSlack = 1e-9;
  const double a = std::max(a12, 1.0 - a12);
  if (a < 0.56 - kSlack) return EffectMagnitude::kNegligible;
  if (a < 0.64 - kSlack) return EffectMagnitude::kSmall;
  if (a < 0.71 - kSlack) return EffectMagnitude::kMedium;
  return EffectMagnitude::kLarge;
}

std::string_view effect_magnitude_name(EffectMagnitude m) {
  switch (m) {
    case EffectMagnitude::kNegligible: return "negligible";
    case EffectMagnitude::kSmall: return "small";
    case EffectMagnitude::kMedium: return "medium";
    case EffectMagnitude::kLarge: return "large";
  }
  return "unknown";
}

Result<WilcoxonResult> wilcoxon_signed_rank(std::span<const double> x, std::span<const double> y,
                                            TestMethod method) {
  MG_RETURN_IF_ERROR(check_pairs(x, y));
  const SignedRanks s = signed_ranks(x, y);
  WilcoxonResult res;
  res.n = x.size();
  res.zeros = s.zeros;
  res.w_plus = s.w_plus;
  res.w_minus = s.w_minus;
  res.has_ties = s.ties;
  const double n = static_cast<double>(res.n);
  res.rank_biserial = (s.w_plus - s.w_minus) / (n * (n + 1.0) / 2.0);
  MG_RETURN_IF_ERROR(check_method(method, s.ties, s.zeros > 0, res.n, kWilcoxonMaxExact, "wilcoxon_signed_rank"));

  res.z = corrected_z(s.w_plus - s.mean, std::sqrt(s.variance));
  const bool exact = method == TestMethod::kExact ||
                     (method == TestMethod::kAuto && !s.ties && s.zeros == 0 && res.n <= kWilcoxonAutoExact);
  if (exact) {
    res.method = PValueMethod::kExact;
    // Without ties and zeros the ranks are 1..n and w_plus is an integer.
    res.p_value = two_sided_exact(signed_rank_pmf(res.n), static_cast<std::size_t>(s.w_plus));
  } else {
    res.method = PValueMethod::kNormal;
    res.p_value = two_sided_normal(res.z);
  }
  return res;
}

Result<double> matched_pairs_rank_biserial(std::span<const double> x, std::span<const double> y) {
  MG_RETURN_IF_ERROR(check_pairs(x, y));
  const SignedRanks s = signed_ranks(x, y);
  const double n = static_cast<double>(x.size());
  return (s.w_plus - s.w_minus) / (n * (n + 1.0) / 2.0);
}

}  // namespace mg::analysis
