// The drawing routines of the fitness figure, for any cairo context (an
// image surface or an SVG surface; fitness_figure.h chooses). Coordinates
// are px with the origin at the top left of the part being drawn.
//
// A panel: its title (setting and number of runs), axes with ticks and
// labels ("tournaments", "fitness (<unit>)"), per measure (best of
// population in blue, mean of population in orange) a thin line per run,
// the min..max envelope over runs shaded and the mean over runs as a thick
// line, and a legend in the corner where it covers the least data.
#pragma once

#include <cairo.h>

#include <string>

#include "coordinator/figures/axis_ticks.h"
#include "coordinator/figures/fitness_series.h"

namespace mg::plot {

// The y axis shared by every panel whose task has `unit`: nice ticks over
// the range of all their stored values, reaching 0 when none is negative;
// [0, 1] when there is no value.
coordinator::AxisTicks shared_y_ticks(const coordinator::FitnessFigure& figure, const std::string& unit);

// Height of the figure's header in px.
inline constexpr double kHeaderHeight = 52.0;

// A white background over width x height and the header: the experiment and
// what the lines, bands and thick lines mean, or in their place, in red,
// the figure's note when it has one (a stand-in run).
void draw_figure_header(cairo_t* cr, const coordinator::FitnessFigure& figure, double width, double height);

// One panel into the box (0, 0, width, height).
void draw_fitness_panel(cairo_t* cr, const coordinator::FitnessPanel& panel, const coordinator::AxisTicks& y,
                        double width, double height);

// "signed distance + alpha · 3 runs": what a panel's title says.
std::string panel_heading(const coordinator::FitnessPanel& panel);

}  // namespace mg::plot
