// Checking a sample before a statistic is computed on it.
//
// Every statistic of analysis/ takes its samples as std::span<const double>
// and refuses bad ones with an invalid_argument Status whose message names
// the sample by the parameter name the function documents ("x", "y") and,
// for a bad value, its index: "x: empty sample", "y: needs at least 2
// values, got 1", "x[3]: NaN", "y[0]: must be finite, got -inf". A caller
// that knows the sample by another name adds it with Status::with_context.
//
// Thread rules: pure functions.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

#include "proto/status.h"

namespace mg::analysis {

// Which values a statistic accepts.
enum class Values {
  kFinite,   // moments (mean, sd, intervals, bootstrap of means): no NaN, no infinity
  kOrdered,  // order and ranks only (median, min/max, rank tests, A12): no NaN; +-inf rank as usual
};

// OK when x has at least min_size values and every value is allowed by
// `values`; otherwise the first problem found, in the order size, then
// values by index.
Status check_sample(std::span<const double> x, std::string_view name, std::size_t min_size,
                    Values values);

}  // namespace mg::analysis
