#include "worker/eval/guards.h"

#include <cmath>
#include <cstdio>

namespace mg::worker {
namespace {

std::string part_name(const Phenotype& ph, int part) {
  return "part " + std::to_string(part) + " (node " +
         std::to_string(ph.parts[static_cast<std::size_t>(part)].node) + ")";
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

GuardTrip trip(proto::Failure f, std::string detail) { return GuardTrip{f, std::move(detail)}; }

}  // namespace

std::optional<GuardTrip> check_guards(const World& world, const Phenotype& phenotype,
                                      const proto::PhysicsSettings& physics) {
  const int n = world.body_count();
  // The worst offender of each kind is named: a flung limb drags its
  // neighbours over the limit too, and the fastest body is the culprit.
  int fastest = 0, spinniest = 0;
  double max_v2 = 0.0, max_w2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const BodyState s = world.body_state(i);
    if (!s.position.allFinite() || !s.orientation.coeffs().allFinite() ||
        !s.linear_velocity.allFinite() || !s.angular_velocity.allFinite()) {
      return trip(proto::Failure::kNonFinite, part_name(phenotype, i) + ": non-finite state (position " +
                                                  fmt(s.position.x()) + " " + fmt(s.position.y()) + " " +
                                                  fmt(s.position.z()) + ")");
    }
    const double v2 = s.linear_velocity.squaredNorm();
    const double w2 = s.angular_velocity.squaredNorm();
    if (v2 > max_v2) {
      max_v2 = v2;
      fastest = i;
    }
    if (w2 > max_w2) {
      max_w2 = w2;
      spinniest = i;
    }
  }
  if (max_v2 > physics.max_body_speed * physics.max_body_speed) {
    return trip(proto::Failure::kSpeedLimit, part_name(phenotype, fastest) + ": linear speed " +
                                                 fmt(std::sqrt(max_v2)) + " m/s > " + fmt(physics.max_body_speed) +
                                                 " m/s");
  }
  if (max_w2 > physics.max_body_angular_speed * physics.max_body_angular_speed) {
    return trip(proto::Failure::kSpeedLimit, part_name(phenotype, spinniest) + ": angular speed " +
                                                 fmt(std::sqrt(max_w2)) + " rad/s > " +
                                                 fmt(physics.max_body_angular_speed) + " rad/s");
  }
  int widest = 0;
  double max_sep = 0.0;
  for (int i = 1; i < n; ++i) {
    const double sep = world.anchor_separation(i);
    if (!(sep <= max_sep)) {  // NaN counts as widest
      max_sep = sep;
      widest = i;
    }
  }
  if (!(max_sep <= physics.max_anchor_separation_m)) {
    return trip(proto::Failure::kJointExplosion, "joint of " + part_name(phenotype, widest) +
                                                     ": anchor separation " + fmt(max_sep) + " m > " +
                                                     fmt(physics.max_anchor_separation_m) + " m");
  }
  return std::nullopt;
}

}  // namespace mg::worker
