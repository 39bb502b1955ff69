// The outcome of evaluating one creature. A failed evaluation is not an
// error of the process: the creature is disabled, `valid` is false, the
// reason is named, and the creature ranks below every valid one.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "proto/digest.h"

namespace mg::proto {

enum class Failure : std::uint8_t {
  kNone = 0,
  kInvalidGenome = 1,   // decoding or validation failed (budgets included)
  kNonFinite = 2,       // NaN or Inf in a body's state
  kJointExplosion = 3,  // a hinge's two anchors drifted apart
  kSpeedLimit = 4,      // a body moved or spun faster than physically plausible
  kOdeError = 5,        // ODE reported an internal error
  kInvalidSettings = 6, // the task or physics settings are out of range (nothing was simulated)
};

// "none", "invalid_genome", "non_finite", "joint_explosion", "speed_limit", "ode_error",
// "invalid_settings".
std::string_view failure_name(Failure f);
std::optional<Failure> parse_failure(std::string_view name);

struct EvalResult {
  double fitness = 0.0;  // 0 when !valid
  bool valid = false;
  Failure failure = Failure::kNone;
  std::string detail;          // human-readable: which body or joint, which value
  std::int64_t steps = 0;      // physics steps simulated, settling included
  std::int64_t settle_steps = 0;
  int bodies = 0;
  Digest128 state_digest;      // hash of every body's final state (bit-exact)
};

}  // namespace mg::proto
