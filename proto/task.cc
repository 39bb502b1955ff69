#include "proto/task.h"

namespace mg::proto {

std::string_view task_name(TaskKind kind) {
  switch (kind) {
    case TaskKind::kWalk: return "walk";
    case TaskKind::kJump: return "jump";
    case TaskKind::kLight: return "light";
  }
  return "unknown";
}

std::optional<TaskKind> parse_task(std::string_view name) {
  if (name == "walk") return TaskKind::kWalk;
  if (name == "jump") return TaskKind::kJump;
  if (name == "light") return TaskKind::kLight;
  return std::nullopt;
}

}  // namespace mg::proto
