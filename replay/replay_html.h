// The standalone 3-D replay page (docs/replay.md "HTML viewer"): one HTML
// file that inlines three.js (mg::web::asset("three.min.js")), the viewer
// web/replay_viewer.js and the trajectory JSON, so it works offline from
// a file:// URL. On load it mounts MgReplay on the page's #replay element
// with autoplay. Uncaught errors and console.error calls are also written
// into the page's #mg-errors element (for tests and for users without a
// console).
//
// Deterministic: the same trajectory gives the same bytes.
#pragma once

#include <string>

#include "replay/replay.h"

namespace mg::replay {

std::string replay_html(const Trajectory& trajectory);

}  // namespace mg::replay
