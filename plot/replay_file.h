// A replay written to a file (`morphogrid replay --out FILE`, the
// time-lapse `run` draws): the format is the one the extension names,
// exactly (lower case): .svg or .png the time-lapse (timelapse.h), .json
// the trajectory (replay::trajectory_json), .html the standalone 3-D
// replay page (replay/replay_html.h).
//
// Errors: any other extension is kInvalidArgument naming it (checked
// before replaying; nothing is written); the replay's errors
// (replay/replay.h); kIoError naming the path when it cannot be written.
#pragma once

#include <cstdint>
#include <string>

#include "coordinator/store/store.h"
#include "proto/status.h"
#include "replay/replay.h"

namespace mg::plot {

// Whether `out_path` names one of the formats.
Status check_replay_path(const std::string& out_path);

// Writes `trajectory` to `out_path`.
Status write_trajectory(const replay::Trajectory& trajectory, const std::string& out_path);

// Replays individual `individual_id` of `store` and writes it to `out_path`.
Status write_replay(const coordinator::Store& store, std::int64_t individual_id, const std::string& out_path,
                    const replay::ReplayOptions& options);

}  // namespace mg::plot
