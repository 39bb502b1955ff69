#include "proto/eval_result.h"

namespace mg::proto {

std::string_view failure_name(Failure f) {
  switch (f) {
    case Failure::kNone: return "none";
    case Failure::kInvalidGenome: return "invalid_genome";
    case Failure::kNonFinite: return "non_finite";
    case Failure::kJointExplosion: return "joint_explosion";
    case Failure::kSpeedLimit: return "speed_limit";
    case Failure::kOdeError: return "ode_error";
    case Failure::kInvalidSettings: return "invalid_settings";
  }
  return "unknown";
}

std::optional<Failure> parse_failure(std::string_view name) {
  for (int i = 0; i <= static_cast<int>(Failure::kInvalidSettings); ++i) {
    const auto f = static_cast<Failure>(i);
    if (failure_name(f) == name) return f;
  }
  return std::nullopt;
}

}  // namespace mg::proto
