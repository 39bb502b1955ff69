#include "coordinator/figures/axis_ticks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mg::coordinator {
namespace {

// The smallest of 1, 2, 5 x 10^k that is >= raw.
double nice_step(double raw) {
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / power;
  double nice = 10.0;
  if (fraction <= 1.0 + 1e-9) {
    nice = 1.0;
  } else if (fraction <= 2.0 + 1e-9) {
    nice = 2.0;
  } else if (fraction <= 5.0 + 1e-9) {
    nice = 5.0;
  }
  return nice * power;
}

int decimals_for(double step) {
  if (step >= 1.0) return 0;
  return std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 12);
}

}  // namespace

AxisTicks nice_ticks(double lo, double hi, int target, bool include_zero) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    lo = 0.0;
    hi = 1.0;
  }
  if (lo > hi) std::swap(lo, hi);
  if (include_zero) {
    lo = std::min(lo, 0.0);
    hi = std::max(hi, 0.0);
  }
  if (hi - lo <= 0.0) {
    const double half = lo == 0.0 ? 0.5 : std::abs(lo) * 0.5;
    lo -= half;
    hi += half;
  }
  target = std::max(target, 1);
  AxisTicks t;
  t.step = nice_step((hi - lo) / static_cast<double>(target));
  const double first = std::floor(lo / t.step + 1e-9);
  const double last = std::ceil(hi / t.step - 1e-9);
  t.lo = first * t.step;
  t.hi = last * t.step;
  for (double k = first; k <= last + 0.5; k += 1.0) {
    const double v = k * t.step;
    t.values.push_back(std::abs(v) < t.step * 1e-9 ? 0.0 : v);
  }
  return t;
}

std::string tick_label(double value, double step) {
  char buf[64];
  const int decimals = decimals_for(step);
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s = buf;
  // "-0", "-0.00": print without the sign.
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

}  // namespace mg::coordinator
