// Axis scales for figures: "nice" tick values (1, 2 or 5 times a power of
// ten) covering a data range, and their labels. Pure.
#pragma once

#include <string>
#include <vector>

namespace mg::coordinator {

struct AxisTicks {
  double lo = 0.0;    // the axis range: the outermost ticks, covering the data
  double hi = 1.0;
  double step = 1.0;  // between ticks, > 0
  std::vector<double> values;  // lo, lo + step, ..., hi
};

// Ticks for data in [lo, hi] with at most about `target` + 1 ticks (target
// >= 1). A range of zero width (or non-finite input) is widened to a unit
// around the value (or [0, 1]). With include_zero the range reaches 0.
AxisTicks nice_ticks(double lo, double hi, int target, bool include_zero = false);

// A tick's label with as many decimals as the step needs ("0.25", "100",
// "-1.5"; never "-0").
std::string tick_label(double value, double step);

}  // namespace mg::coordinator
