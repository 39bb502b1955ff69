#include "analysis/statistics.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "analysis/distributions.h"
#include "analysis/sample.h"

namespace mg::analysis {
namespace {

// The mean of values already checked finite. The sum is refined by the mean
// residual (a second pass), and falls back to summing x_i / n when the plain
// sum overflows, so any finite sample has a finite mean.
double mean_of(std::span<const double> x) {
  const double n = static_cast<double>(x.size());
  double m = std::accumulate(x.begin(), x.end(), 0.0) / n;
  if (std::isinf(m)) {
    m = 0.0;
    for (double v : x) m += v / n;
    return m;
  }
  double residual = 0.0;
  for (double v : x) residual += v - m;
  return m + residual / n;
}

// sqrt(sum (x_i - m)^2 / (n - 1)), scaled by the largest deviation so the
// squares cannot overflow.
double sd_of(std::span<const double> x, double m) {
  double scale = 0.0;
  for (double v : x) scale = std::max(scale, std::fabs(v - m));
  if (scale == 0.0) return 0.0;
  double sum = 0.0;
  for (double v : x) {
    const double d = (v - m) / scale;
    sum += d * d;
  }
  return scale * std::sqrt(sum / static_cast<double>(x.size() - 1));
}

Status check_level(double level) {
  if (!(level > 0.0 && level < 1.0)) {
    return Status::invalid_argument("level: must be in (0, 1), got " + std::to_string(level));
  }
  return Status::ok();
}

}  // namespace

Result<double> mean(std::span<const double> x) {
  MG_RETURN_IF_ERROR(check_sample(x, "x", 1, Values::kFinite));
  return mean_of(x);
}

Result<double> sample_sd(std::span<const double> x) {
  MG_RETURN_IF_ERROR(check_sample(x, "x", 2, Values::kFinite));
  return sd_of(x, mean_of(x));
}

Result<double> median(std::span<const double> x) {
  MG_RETURN_IF_ERROR(check_sample(x, "x", 1, Values::kOrdered));
  std::vector<double> sorted(x.begin(), x.end());
  const std::size_t half = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(half), sorted.end());
  const double upper = sorted[half];
  if (sorted.size() % 2 == 1) return upper;
  const double lower = *std::max_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(half));
  if (std::isinf(lower) && std::isinf(upper) && lower != upper) {
    return Status::invalid_argument("x: the two middle values are -inf and inf; the median is undefined");
  }
  // lower + (upper - lower) / 2 cannot overflow for finite values of either sign.
  return lower == upper ? lower : lower / 2.0 + upper / 2.0;
}

Result<Range> min_max(std::span<const double> x) {
  MG_RETURN_IF_ERROR(check_sample(x, "x", 1, Values::kOrdered));
  const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
  return Range{*lo, *hi};
}

Result<Interval> mean_confidence_interval(std::span<const double> x, double level) {
  MG_RETURN_IF_ERROR(check_level(level));
  MG_RETURN_IF_ERROR(check_sample(x, "x", 2, Values::kFinite));
  const double m = mean_of(x);
  const double n = static_cast<double>(x.size());
  const double t = student_t_quantile(0.5 + 0.5 * level, n - 1.0);
  const double half_width = t * sd_of(x, m) / std::sqrt(n);
  return Interval{m - half_width, m + half_width, level};
}

Result<Summary> describe(std::span<const double> x, double level) {
  MG_RETURN_IF_ERROR(check_level(level));
  MG_RETURN_IF_ERROR(check_sample(x, "x", 1, Values::kFinite));
  Summary s;
  s.n = x.size();
  s.mean = mean_of(x);
  s.median = *median(x);
  const Range range = *min_max(x);
  s.min = range.min;
  s.max = range.max;
  if (x.size() >= 2) {
    s.sd = sd_of(x, s.mean);
    s.mean_ci = *mean_confidence_interval(x, level);
  }
  return s;
}

Result<std::vector<double>> holm_adjust(std::span<const double> p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p[i] >= 0.0 && p[i] <= 1.0)) {
      return Status::invalid_argument("p[" + std::to_string(i) + "]: must be in [0, 1], got " +
                                      std::to_string(p[i]));
    }
  }
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<double> adjusted(p.size());
  const double m = static_cast<double>(p.size());
  double running = 0.0;
  for (std::size_t rank = 0; rank < order.size(); ++rank) {
    const double scaled = std::min(1.0, (m - static_cast<double>(rank)) * p[order[rank]]);
    running = std::max(running, scaled);
    adjusted[order[rank]] = running;
  }
  return adjusted;
}

}  // namespace mg::analysis
