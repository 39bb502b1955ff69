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

}  // namespace mg::coordinator
