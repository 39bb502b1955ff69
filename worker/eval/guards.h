// The explosion and exploit guards of docs/model.md, "Exploits and guards",
// checked after every physics step of an evaluation (settling included).
//
// In order, the first kind that trips wins, naming its worst offender:
// - kNonFinite: any body's position, quaternion, linear or angular velocity
//   has a NaN or Inf component;
// - kSpeedLimit: any body (not only the root: a flung limb drags the root;
//   the fastest body is named) moves faster than physics.max_body_speed [m/s] or spins faster than
//   physics.max_body_angular_speed [rad/s];
// - kJointExplosion: a hinge's two anchors (as seen from the part and from
//   its parent) are more than physics.max_anchor_separation_m apart (the
//   widest is named). ODE
//   rarely produces NaN when it blows up; this is what catches it.
// The detail names the body or joint (part index and genotype node) and the
// value, e.g. "part 3 (node 1): linear speed 4211.5 m/s > 30 m/s".
#pragma once

#include <optional>
#include <string>

#include "proto/eval_result.h"
#include "proto/task.h"
#include "worker/phenotype/phenotype.h"
#include "worker/physics/world.h"

namespace mg::worker {

struct GuardTrip {
  proto::Failure failure = proto::Failure::kNone;
  std::string detail;
};

// REQUIRES: `world` was built from `phenotype`.
std::optional<GuardTrip> check_guards(const World& world, const Phenotype& phenotype,
                                      const proto::PhysicsSettings& physics);

}  // namespace mg::worker
