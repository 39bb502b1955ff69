// A time-lapse picture of a replay (docs/replay.md "Time-lapse"), drawn
// with cairo as SVG or PNG: two panels, the creature seen from above (x
// right, y up) and from the side (the horizontal axis towards the light,
// or along the path without one; z up), each with up to 8 poses
// superimposed at even intervals fading from pale (old) to dark (new), the
// root's path, the light source and its relocations, the ground, a scale
// bar in metres and a caption naming the experiment, ground, individual,
// task, vision, seed and fitness.
//
// SVG: a standalone SVG 1.1 document (one <svg> root) composed of parts
// that cairo rendered one by one (cairo_output.h), each wrapped in a group
// that says what it is: every panel a <g class="mg-panel"> with a <title>
// naming its view, in it one <g class="mg-pose" data-t="SECONDS"> per pose,
// <g class="mg-path"> (the root's path), <g class="mg-light"
// data-index="I"> per light position and <g class="mg-scale"> whose
// <title> is the bar's length ("10 cm", "1 m"); the caption is
// <g class="mg-caption"> with its three lines as <title> and <desc> (cairo
// draws text as glyph outlines, so the words themselves are only there).
// Text is escaped. PNG: the same drawing on a white 1100 x 600 px image.
//
// Deterministic: the same trajectory gives the same bytes. REQUIRES
// nothing of the trajectory: without frames the panels say why there is
// nothing. Errors: kInternal for a cairo failure; kIoError naming the path
// when the file cannot be written.
#pragma once

#include <string>

#include "plot/fitness_figure.h"
#include "proto/status.h"
#include "replay/replay.h"

namespace mg::plot {

// The time-lapse as an SVG document.
Result<std::string> timelapse_svg(const replay::Trajectory& trajectory);

// Writes the time-lapse to `out_path` in `format`.
Status write_timelapse(const replay::Trajectory& trajectory, const std::string& out_path, PlotFormat format);

}  // namespace mg::plot
