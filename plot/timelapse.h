// A time-lapse picture of a replay (docs/replay.md "SVG time-lapse"): two
// panels, the creature seen from above (x right, y up) and from the side
// (the horizontal axis towards the light, or along the path without one;
// z up), each with up to 8 poses superimposed at even intervals fading
// from pale (old) to dark (new), the root's path (class "mg-path"), the
// light source and its relocations (class "mg-light"), the ground, a
// scale bar in metres and a caption naming the experiment, ground,
// individual, task, vision, seed and fitness.
//
// Deterministic: the same trajectory gives the same bytes. Well-formed
// standalone SVG 1.1 (one <svg> root, text escaped). REQUIRES nothing of
// the trajectory: without frames the panels say why there is nothing.
#pragma once

#include <string>

#include "cli/replay.h"

namespace mg::cli {

std::string timelapse_svg(const Trajectory& trajectory);

}  // namespace mg::cli
