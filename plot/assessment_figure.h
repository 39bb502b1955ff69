// The assessment figure of `morphogrid report --html` (docs/cli.md
// "report"): one column per group of runs, each run's held-out assessment
// mean as a point, the mean over the runs as a bar and its confidence
// interval as a line with caps, on one shared y axis; drawn with cairo in
// the style of the fitness figure (DejaVu Sans, the same blue and ink).
//
// The SVG is one document whose drawing is a `<g id="assessment-plot">`
// with a `<title>`, and one `<g class="assessment-column">` per column
// holding a `<title>` with the column's name and run count, so readers and
// tests can find them; text is glyph outlines as in the fitness figure.
//
// Errors: kInvalidArgument for no columns or a size out of range;
// kInternal for a cairo failure.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "proto/status.h"

namespace mg::plot {

struct AssessmentColumn {
  std::string name;              // e.g. "follow-svd-sva"
  std::string subtitle;          // e.g. "sva,svd"
  std::vector<double> values;    // the runs' assessment means (finite)
  std::optional<double> mean;    // over values
  std::optional<double> lower;   // its interval
  std::optional<double> upper;
  int missing = 0;               // runs without a value (shown under the column)
};

struct AssessmentFigure {
  std::string title;     // the header line
  std::string y_label;   // e.g. "assessment mean (m/s)"
  std::vector<AssessmentColumn> columns;
};

// About 150 px per column (at least 420 px) by 360 px.
int assessment_figure_width(int columns);
inline constexpr int kAssessmentFigureHeight = 360;

Result<std::string> assessment_figure_svg(const AssessmentFigure& figure, int width = 0,
                                          int height = kAssessmentFigureHeight);

}  // namespace mg::plot
