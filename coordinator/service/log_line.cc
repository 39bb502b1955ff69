#include "coordinator/service/log_line.h"

#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>

namespace mg::coordinator {

void log_line(std::string_view who, std::string_view line) {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  localtime_r(&t, &tm);
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%02d:%02d:%02d.%03d", tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  std::cerr << stamp << " " << who << ": " << line << std::endl;
}

std::string runner_event_line(const RunnerEvent& ev) {
  using Kind = RunnerEvent::Kind;
  const std::string who = "[" + ev.experiment_name + "] " + ev.ground;
  switch (ev.kind) {
    case Kind::kGroundStarted: return who + ": started, " + ev.message;
    case Kind::kGroundFinished: return who + ": finished, " + ev.message;
    case Kind::kGroundFailed: return who + ": FAILED: " + ev.message;
    case Kind::kExperimentFinished: return "[" + ev.experiment_name + "] experiment " + ev.message;
    case Kind::kStepCommitted: break;
  }
  return {};
}

}  // namespace mg::coordinator
