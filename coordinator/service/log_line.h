// The log lines of the long-running processes (`coordinator`, `worker`):
// "HH:MM:SS.mmm WHO: LINE" on standard error, local time, flushed at once.
// The time stamp is shown only; nothing is ever stored or decided by it.
//
// Thread rules: any thread; a line is written with one stream insertion
// sequence, so lines of different threads may interleave only whole when
// the C++ streams are synchronised with stdio (the default).
#pragma once

#include <string>
#include <string_view>

#include "coordinator/experiment/runner.h"

namespace mg::coordinator {

void log_line(std::string_view who, std::string_view line);

// A runner event as a log line ("[experiment] ground: started, ..."); empty
// for the events a log leaves out (a committed step).
std::string runner_event_line(const RunnerEvent& ev);

}  // namespace mg::coordinator
