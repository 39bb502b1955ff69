#include "analysis/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/rank_tests.h"
#include "analysis/sample.h"
#include "analysis/statistics.h"
#include "proto/rng.h"

namespace mg::analysis {
namespace {

Status check_options(const BootstrapOptions& options) {
  if (options.resamples == 0) return Status::invalid_argument("resamples: must be at least 1, got 0");
  if (!(options.level > 0.0 && options.level < 1.0)) {
    return Status::invalid_argument("level: must be in (0, 1), got " + std::to_string(options.level));
  }
  return Status::ok();
}

// A resample of `from` (with replacement) into `to`, of the same size.
void resample(std::span<const double> from, std::vector<double>& to, Rng& rng) {
  to.resize(from.size());
  for (double& v : to) v = from[rng.below(from.size())];
}

double plain_mean(std::span<const double> x) { return *mean(x); }

// The q-quantile of sorted values by linear interpolation at (B - 1) q.
double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  const double position = static_cast<double>(sorted.size() - 1) * q;
  const double below = std::floor(position);
  const auto i = static_cast<std::size_t>(below);
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (position - below) * (sorted[i + 1] - sorted[i]);
}

BootstrapInterval percentile_interval(double estimate, std::vector<double> values, const BootstrapOptions& options) {
  std::sort(values.begin(), values.end());
  const double tail = (1.0 - options.level) / 2.0;
  return {estimate, quantile_of_sorted(values, tail), quantile_of_sorted(values, 1.0 - tail), options.level,
          options.resamples};
}

// A12 of two samples already checked, by counting against sorted y.
double a12_of(std::span<const double> x, std::vector<double>& y_sorted) {
  std::sort(y_sorted.begin(), y_sorted.end());
  double wins = 0.0;
  for (double v : x) {
    const auto range = std::equal_range(y_sorted.begin(), y_sorted.end(), v);
    const auto less = static_cast<double>(range.first - y_sorted.begin());
    const auto equal = static_cast<double>(range.second - range.first);
    wins += less + equal / 2.0;
  }
  return wins / (static_cast<double>(x.size()) * static_cast<double>(y_sorted.size()));
}

// The statistic of two independently resampled samples, B times.
template <typename Statistic>
std::vector<double> resample_two(std::span<const double> x, std::span<const double> y, Rng rng,
                                 std::size_t count, Statistic statistic) {
  std::vector<double> values;
  values.reserve(count);
  std::vector<double> rx;
  std::vector<double> ry;
  for (std::size_t b = 0; b < count; ++b) {
    resample(x, rx, rng);
    resample(y, ry, rng);
    values.push_back(statistic(rx, ry));
  }
  return values;
}

Rng stream(const BootstrapOptions& options, std::string_view kind) {
  return Rng(Rng::derive(options.seed, kind));
}

}  // namespace

Result<BootstrapInterval> bootstrap_mean_difference(std::span<const double> x, std::span<const double> y,
                                                    const BootstrapOptions& options) {
  MG_RETURN_IF_ERROR(check_options(options));
  MG_RETURN_IF_ERROR(check_sample(x, "x", 2, Values::kFinite));
  MG_RETURN_IF_ERROR(check_sample(y, "y", 2, Values::kFinite));
  auto difference = [](std::span<const double> a, std::span<const double> b) {
    return plain_mean(a) - plain_mean(b);
  };
  std::vector<double> values =
      resample_two(x, y, stream(options, "analysis.bootstrap.mean_difference"), options.resamples, difference);
  return percentile_interval(difference(x, y), std::move(values), options);
}

Result<BootstrapInterval> bootstrap_a12(std::span<const double> x, std::span<const double> y,
                                        const BootstrapOptions& options) {
  MG_RETURN_IF_ERROR(check_options(options));
  MG_RETURN_IF_ERROR(check_sample(x, "x", 2, Values::kOrdered));
  MG_RETURN_IF_ERROR(check_sample(y, "y", 2, Values::kOrdered));
  auto a12 = [](std::span<const double> a, std::vector<double>& b) { return a12_of(a, b); };
  std::vector<double> values =
      resample_two(x, y, stream(options, "analysis.bootstrap.a12"), options.resamples, a12);
  return percentile_interval(*vargha_delaney_a12(x, y), std::move(values), options);
}

Result<BootstrapInterval> bootstrap_paired_mean_difference(std::span<const double> x, std::span<const double> y,
                                                           const BootstrapOptions& options) {
  MG_RETURN_IF_ERROR(check_options(options));
  MG_RETURN_IF_ERROR(check_sample(x, "x", 2, Values::kFinite));
  MG_RETURN_IF_ERROR(check_sample(y, "y", 2, Values::kFinite));
  if (x.size() != y.size()) {
    return Status::invalid_argument("x, y: paired samples need equal sizes, got " + std::to_string(x.size()) +
                                    " and " + std::to_string(y.size()));
  }
  std::vector<double> differences(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) differences[i] = x[i] - y[i];
  MG_RETURN_IF_ERROR(check_sample(differences, "x - y", 2, Values::kFinite));
  Rng rng = stream(options, "analysis.bootstrap.paired_mean_difference");
  std::vector<double> values;
  values.reserve(options.resamples);
  std::vector<double> rd;
  for (std::size_t b = 0; b < options.resamples; ++b) {
    resample(differences, rd, rng);
    values.push_back(plain_mean(rd));
  }
  return percentile_interval(plain_mean(differences), std::move(values), options);
}

}  // namespace mg::analysis
