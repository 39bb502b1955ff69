#include "analysis/distributions.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mg::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// I_x(a, b) and its complement 1 - I_x(a, b), each computed where it is
// accurate. x and y = 1 - x are both passed so that callers who know y more
// precisely than 1 - x (Student's t near 0) keep that precision.
struct BetaTails {
  double lower;  // I_x(a, b)
  double upper;  // 1 - I_x(a, b)
};

// lgamma(x) - ((x - 1/2) log x - x + log(2 pi) / 2), the remainder of
// Stirling's formula, by its asymptotic series. REQUIRES: x >= 10, where the
// terms kept leave an error below 1e-17.
double stirling_remainder(double x) {
  const double x2 = x * x;
  return (1.0 / 12.0 - (1.0 / 360.0 - (1.0 / 1260.0 - 1.0 / (1680.0 * x2)) / x2) / x2) / x;
}

// log B(a, b) = lgamma(a) + lgamma(b) - lgamma(a + b). When the larger
// argument is big, lgamma(large) - lgamma(large + small) is a difference of
// two large numbers, so it is taken from Stirling's formula in a form
// without cancellation: -(large - 1/2) log1p(small / large)
// - small log(large + small) + small + remainder(large) - remainder(large + small).
double log_beta(double a, double b) {
  const double small = std::min(a, b);
  const double large = std::max(a, b);
  if (large < 10.0) return std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
  const double ratio = -(large - 0.5) * std::log1p(small / large) - small * std::log(large + small) + small +
                       stirling_remainder(large) - stirling_remainder(large + small);
  return std::lgamma(small) + ratio;
}

// log x for x in (0, 1], from whichever of x and y = 1 - x is exact enough.
double log_of(double x, double y) { return x > 0.5 ? std::log1p(-y) : std::log(x); }

// The continued fraction of I_x(a, b) (the expansion in
//   I_x(a,b) = x^a y^b / (a B(a,b)) * 1 / (1 + d1 / (1 + d2 / (1 + ...)))
// with d_{2m+1} = -(a+m)(a+b+m) x / ((a+2m)(a+2m+1)) and
// d_{2m} = m(b-m) x / ((a+2m-1)(a+2m))), evaluated by the modified Lentz
// method. It converges fast for x < (a+1)/(a+b+2).
double beta_continued_fraction(double a, double b, double x, double y) {
  constexpr double kTiny = 1e-300;
  constexpr double kEps = 1e-16;
  constexpr int kMaxTerms = 20000;
  double f = 1.0;
  double c = 1.0;
  double d = 0.0;
  for (int k = 1; k <= kMaxTerms; ++k) {
    const double m = static_cast<double>(k / 2);
    const double coef = (k % 2 == 1)
        ? -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0))
        : m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
    d = 1.0 + coef * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + coef / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = c * d;
    f *= delta;
    if (std::fabs(delta - 1.0) < kEps) break;
  }
  const double log_front = a * log_of(x, y) + b * log_of(y, x) - log_beta(a, b);
  return std::exp(log_front) / (a * f);
}

BetaTails beta_tails(double a, double b, double x, double y) {
  if (x <= 0.0) return {0.0, 1.0};
  if (y <= 0.0) return {1.0, 0.0};
  if (x < (a + 1.0) / (a + b + 2.0)) {
    const double lower = beta_continued_fraction(a, b, x, y);
    return {lower, 1.0 - lower};
  }
  const double upper = beta_continued_fraction(b, a, y, x);
  return {1.0 - upper, upper};
}

// P(T > t) for t >= 0, both beta arguments computed without cancellation.
double t_upper_tail(double t, double df) {
  const double t2 = t * t;
  const double x = df / (df + t2);
  const double y = 1.0 / (1.0 + df / t2);  // t2 = 0 gives 1 / inf = 0
  return 0.5 * beta_tails(0.5 * df, 0.5, x, y).lower;
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0 && x <= 1.0)) return kNaN;
  if (std::isinf(a) || std::isinf(b)) return kNaN;
  return beta_tails(a, b, x, 1.0 - x).lower;
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double normal_sf(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

double student_t_sf(double t, double df) {
  if (std::isnan(t) || !(df > 0.0) || std::isinf(df)) return kNaN;
  if (t >= 0.0) return t_upper_tail(t, df);
  const double t2 = t * t;
  const double x = df / (df + t2);
  const double y = 1.0 / (1.0 + df / t2);
  return 0.5 + 0.5 * beta_tails(0.5 * df, 0.5, x, y).upper;
}

double student_t_cdf(double t, double df) { return student_t_sf(-t, df); }

double student_t_quantile(double p, double df) {
  if (!(p > 0.0 && p < 1.0) || !(df > 0.0) || std::isinf(df)) return kNaN;
  if (p == 0.5) return 0.0;
  // Solve P(T > t) = q for t >= 0, q the smaller tail; 1 - p is exact for p >= 0.5.
  const double q = p < 0.5 ? p : 1.0 - p;
  double lo = 0.0;
  double hi = 1.0;
  while (t_upper_tail(hi, df) > q) {
    lo = hi;
    hi *= 2.0;
    if (std::isinf(hi)) return p < 0.5 ? -hi : hi;
  }
  for (;;) {
    const double mid = lo + 0.5 * (hi - lo);
    if (mid <= lo || mid >= hi) break;
    (t_upper_tail(mid, df) > q ? lo : hi) = mid;
  }
  return p < 0.5 ? -hi : hi;
}

}  // namespace mg::analysis
