#include "analysis/sample.h"

#include <cmath>
#include <string>

namespace mg::analysis {

Status check_sample(std::span<const double> x, std::string_view name, std::size_t min_size,
                    Values values) {
  const std::string label(name);  // short: fits the small-string buffer
  if (x.empty() && min_size > 0) return Status::invalid_argument(label + ": empty sample");
  if (x.size() < min_size) {
    return Status::invalid_argument(label + ": needs at least " + std::to_string(min_size) +
                                    " values, got " + std::to_string(x.size()));
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i])) continue;
    const std::string where = label + "[" + std::to_string(i) + "]";
    if (std::isnan(x[i])) return Status::invalid_argument(where + ": NaN");
    if (values == Values::kFinite) {
      return Status::invalid_argument(where + ": must be finite, got " + (x[i] > 0 ? "inf" : "-inf"));
    }
  }
  return Status::ok();
}

}  // namespace mg::analysis
