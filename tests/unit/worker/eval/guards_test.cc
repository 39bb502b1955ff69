// check_guards on hand-built worlds: each trip kind, the body named, the
// first trip winning.
#include "worker/eval/guards.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace mg::worker {
namespace {

// A block on the ground with a hinged arm on its +x face.
Phenotype block_with_arm() {
  Phenotype ph;
  PartModel root;
  root.half_extents = {0.2, 0.2, 0.1};
  root.position = {0.0, 0.0, 0.1};
  root.mass = 32.0;
  root.node = 0;
  ph.parts.push_back(root);
  PartModel arm;
  arm.node = 4;
  arm.parent = 0;
  arm.half_extents = {0.15, 0.05, 0.05};
  arm.position = {0.35, 0.0, 0.1};
  arm.mass = 1.5;
  arm.joint_anchor = {0.2, 0.0, 0.1};
  arm.joint_axis = Eigen::Vector3d::UnitY();
  arm.joint_lo = -1.0;
  arm.joint_hi = 1.0;
  arm.max_torque = 5.0;
  ph.parts.push_back(arm);
  return ph;
}

World world_of(const Phenotype& ph) { return std::move(World::create(ph, {})).value(); }

TEST(Guards, IntactCreaturePasses) {
  const Phenotype ph = block_with_arm();
  World w = world_of(ph);
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(w.step().is_ok());
  EXPECT_FALSE(check_guards(w, ph, {}).has_value());
}

TEST(Guards, AnyBodyTooFastIsASpeedLimitNamingIt) {
  const Phenotype ph = block_with_arm();
  World w = world_of(ph);
  w.set_body_velocity(1, {0.0, 0.0, 31.0}, Eigen::Vector3d::Zero());
  std::optional<GuardTrip> t = check_guards(w, ph, {});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->failure, proto::Failure::kSpeedLimit);
  EXPECT_EQ(t->detail, "part 1 (node 4): linear speed 31 m/s > 30 m/s");

  w.set_body_velocity(1, Eigen::Vector3d::Zero(), {0.0, 150.0, 0.0});
  t = check_guards(w, ph, {});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->failure, proto::Failure::kSpeedLimit);
  EXPECT_EQ(t->detail, "part 1 (node 4): angular speed 150 rad/s > 100 rad/s");

  // Just under the limits passes.
  w.set_body_velocity(1, {0.0, 0.0, 29.9}, {0.0, 99.0, 0.0});
  EXPECT_FALSE(check_guards(w, ph, {}).has_value());
}

TEST(Guards, FastestBodyIsNamed) {
  const Phenotype ph = block_with_arm();
  World w = world_of(ph);
  w.set_body_velocity(0, {0.0, 40.0, 0.0}, Eigen::Vector3d::Zero());
  w.set_body_velocity(1, {0.0, 0.0, -90.0}, Eigen::Vector3d::Zero());
  const std::optional<GuardTrip> t = check_guards(w, ph, {});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->detail, "part 1 (node 4): linear speed 90 m/s > 30 m/s");
}

TEST(Guards, NonFiniteStateComesFirst) {
  const Phenotype ph = block_with_arm();
  World w = world_of(ph);
  w.set_body_velocity(0, {1e9, 0.0, 0.0}, Eigen::Vector3d::Zero());
  w.set_body_velocity(1, {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, Eigen::Vector3d::Zero());
  // Part 0 is too fast as well, but a NaN anywhere is reported first.
  std::optional<GuardTrip> t = check_guards(w, ph, {});
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->failure, proto::Failure::kNonFinite);
  EXPECT_NE(t->detail.find("part 1 (node 4)"), std::string::npos) << t->detail;
}

TEST(Guards, TornHingeIsAJointExplosion) {
  const Phenotype ph = block_with_arm();
  proto::PhysicsSettings lax;
  lax.max_body_speed = 1e9;
  lax.max_body_angular_speed = 1e9;
  World w = world_of(ph);
  w.set_body_velocity(1, {0.0, 500.0, 0.0}, Eigen::Vector3d::Zero());
  ASSERT_TRUE(w.step().is_ok());
  ASSERT_GT(w.anchor_separation(1), lax.max_anchor_separation_m);
  std::optional<GuardTrip> t = check_guards(w, ph, lax);
  ASSERT_TRUE(t.has_value());
  EXPECT_EQ(t->failure, proto::Failure::kJointExplosion);
  EXPECT_NE(t->detail.find("joint of part 1 (node 4): anchor separation"), std::string::npos) << t->detail;
}

}  // namespace
}  // namespace mg::worker
