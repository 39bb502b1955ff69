// build_phenotype(): placement on faces, floors, reflection, spawn pose,
// mass and torque, and the validator's verdict on bad genomes.
#include "worker/phenotype/phenotype.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "proto/genome/random_genome.h"
#include "proto/genome/validate.h"
#include "proto/rng.h"

namespace mg::worker {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using proto::Face;

constexpr double kTol = 1e-12;

proto::Node box_node(double x, double y, double z) {
  proto::Node n;
  n.size = {x, y, z};
  proto::Neuron sensor, effector;
  sensor.kind = proto::NeuronKind::kJointSensor;
  effector.kind = proto::NeuronKind::kEffector;
  n.brain.neurons = {sensor, effector};
  return n;
}

proto::Link& link_to(proto::Genome& g, int from, int to, Face face) {
  proto::Link l;
  l.child = static_cast<std::uint16_t>(to);
  l.face = face;
  auto& links = g.nodes[static_cast<std::size_t>(from)].links;
  links.push_back(l);
  return links.back();
}

Phenotype build(const proto::Genome& g, const proto::PhysicsSettings& physics = {}) {
  EXPECT_TRUE(proto::validate_genome(g).is_ok()) << proto::validate_genome(g).to_string();
  auto r = build_phenotype(g, physics);
  EXPECT_TRUE(r.ok()) << r.status().to_string();
  return std::move(r).value();
}

Matrix3d rotation(const PartModel& p) { return p.orientation.toRotationMatrix(); }

// The eight corners of a part's box in world coordinates.
std::array<Vector3d, 8> corners(const PartModel& p) {
  std::array<Vector3d, 8> out;
  const Matrix3d r = rotation(p);
  for (int i = 0; i < 8; ++i) {
    const Vector3d s((i & 1) ? 1.0 : -1.0, (i & 2) ? 1.0 : -1.0, (i & 4) ? 1.0 : -1.0);
    out[static_cast<std::size_t>(i)] = p.position + r * s.cwiseProduct(p.half_extents);
  }
  return out;
}

Matrix3d mirror() { return Vector3d(1.0, -1.0, 1.0).asDiagonal(); }

struct FaceCase {
  Face face;
  Vector3d normal;  // world normal (the root is aligned with the world)
  Vector3d t1;
};

TEST(Phenotype, ChildOnEachFaceIsOutsideAndTouchingItsParent) {
  // Root 0.4 x 0.3 x 0.2, child 0.1 x 0.2 x 0.16 (its z edge lies along the
  // face normal, so it reaches 0.08 out of the face).
  const std::array<FaceCase, 6> cases = {{
      {Face::kPosX, Vector3d::UnitX(), Vector3d::UnitY()},
      {Face::kNegX, -Vector3d::UnitX(), Vector3d::UnitZ()},
      {Face::kPosY, Vector3d::UnitY(), Vector3d::UnitZ()},
      {Face::kNegY, -Vector3d::UnitY(), Vector3d::UnitX()},
      {Face::kPosZ, Vector3d::UnitZ(), Vector3d::UnitX()},
      {Face::kNegZ, -Vector3d::UnitZ(), Vector3d::UnitY()},
  }};
  const Vector3d root_half(0.2, 0.15, 0.1);
  for (const FaceCase& fc : cases) {
    SCOPED_TRACE(static_cast<int>(fc.face));
    proto::Genome g;
    g.nodes = {box_node(0.4, 0.3, 0.2), box_node(0.1, 0.2, 0.16)};
    link_to(g, 0, 1, fc.face);
    const Phenotype ph = build(g);
    ASSERT_EQ(ph.parts.size(), 2u);
    const PartModel& root = ph.parts[0];
    const PartModel& child = ph.parts[1];
    const double face_offset = fc.normal.cwiseAbs().dot(root_half);  // root half extent along n

    // Centre: root centre + n * (face offset + 0.08); the child's z axis is n, its x axis t1.
    EXPECT_LT((child.position - (root.position + fc.normal * (face_offset + 0.08))).norm(), kTol);
    EXPECT_LT((rotation(child).col(2) - fc.normal).norm(), kTol);
    EXPECT_LT((rotation(child).col(0) - fc.t1).norm(), kTol);
    // Anchor at the face centre; hinge axis X of the face frame = t1.
    EXPECT_LT((child.joint_anchor - (root.position + fc.normal * face_offset)).norm(), kTol);
    EXPECT_LT((child.joint_axis - fc.t1).norm(), kTol);

    // Outside and touching: every corner is at or beyond the face plane, and
    // the nearest ones are on it.
    const double plane = fc.normal.dot(root.position) + face_offset;
    double nearest = std::numeric_limits<double>::infinity();
    for (const Vector3d& c : corners(child)) nearest = std::min(nearest, fc.normal.dot(c));
    EXPECT_NEAR(nearest, plane, kTol);
  }
}

TEST(Phenotype, RotatedOffCentreChildStillStartsOutside) {
  // Attach at (u, v) = (0.5, -0.8) with all three angles set; the child's
  // lowest reach toward the face must still be the face plane.
  proto::Genome g;
  g.nodes = {box_node(0.4, 0.3, 0.2), box_node(0.1, 0.25, 0.16)};
  proto::Link& l = link_to(g, 0, 1, Face::kPosY);
  l.u = 0.5;
  l.v = -0.8;
  l.roll = 0.4;
  l.pitch = -0.9;
  l.yaw = 2.0;
  const Phenotype ph = build(g);
  const PartModel& root = ph.parts[0];
  const PartModel& child = ph.parts[1];
  // +Y face: t1 = Z, t2 = X; anchor = (v * 0.2, 0.15, u * 0.1) from the root centre.
  EXPECT_LT((child.joint_anchor - (root.position + Vector3d(-0.16, 0.15, 0.05))).norm(), kTol);
  double nearest = std::numeric_limits<double>::infinity();
  for (const Vector3d& c : corners(child)) nearest = std::min(nearest, c.y());
  EXPECT_NEAR(nearest, root.position.y() + 0.15, kTol);
  // Orientation = F * Rz(yaw) * Ry(pitch) * Rx(roll), F = [Z X Y].
  Matrix3d f;
  f << Vector3d::UnitZ(), Vector3d::UnitX(), Vector3d::UnitY();
  const Matrix3d expected = f * (Eigen::AngleAxisd(2.0, Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(-0.9, Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(0.4, Vector3d::UnitX()))
                                    .toRotationMatrix();
  EXPECT_LT((rotation(child) - expected).norm(), 1e-12);
}

TEST(Phenotype, PitchedChildIsPushedOutByItsExtentAlongTheNormal) {
  // +Z face, pitch 90 deg about t2 = Y: the child's x edge (0.1) now lies
  // along the normal, so its centre sits 0.05 above the face, not 0.08.
  proto::Genome g;
  g.nodes = {box_node(0.4, 0.3, 0.2), box_node(0.1, 0.2, 0.16)};
  link_to(g, 0, 1, Face::kPosZ).pitch = std::numbers::pi / 2;
  const Phenotype ph = build(g);
  EXPECT_NEAR(ph.parts[1].position.z() - ph.parts[0].position.z(), 0.1 + 0.05, kTol);
}

TEST(Phenotype, HingeAxisIsTheChosenFaceFrameAxis) {
  // -Y face: t1 = X, t2 = Z, n = -Y.
  const std::array<std::pair<proto::Axis, Vector3d>, 3> cases = {{
      {proto::Axis::kX, Vector3d::UnitX()},
      {proto::Axis::kY, Vector3d::UnitZ()},
      {proto::Axis::kZ, -Vector3d::UnitY()},
  }};
  for (const auto& [axis, expected] : cases) {
    proto::Genome g;
    g.nodes = {box_node(0.3, 0.3, 0.3), box_node(0.2, 0.2, 0.2)};
    g.nodes[1].joint.axis = axis;
    link_to(g, 0, 1, Face::kNegY);
    const Phenotype ph = build(g);
    EXPECT_LT((ph.parts[1].joint_axis - expected).norm(), kTol) << static_cast<int>(axis);
  }
}

TEST(Phenotype, ShrinkingChainIsFlooredAtMinBoxSize) {
  // Self-loop limit 4, scale 0.25, edges 0.3 -> 0.075 -> 0.01875 -> 0.0047:
  // the last two floor at kMinBoxSize = 0.05.
  proto::Genome g;
  g.nodes = {box_node(0.3, 0.3, 0.3)};
  g.nodes[0].recursion_limit = 4;
  link_to(g, 0, 0, Face::kPosX).scale = 0.25;
  const Phenotype ph = build(g);
  ASSERT_EQ(ph.parts.size(), 4u);
  const std::array<double, 4> expected = {0.3, 0.075, proto::kMinBoxSize, proto::kMinBoxSize};
  for (std::size_t i = 0; i < 4; ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(2.0 * ph.parts[i].half_extents[k], expected[i], kTol) << i;
    }
  }
}

TEST(Phenotype, GrowingChainIsCappedAtMaxBoxSize) {
  // 0.8 -> 1.6 (capped to 1.0) along x; 0.1 -> 0.2 along y.
  proto::Genome g;
  g.nodes = {box_node(0.8, 0.1, 0.3)};
  g.nodes[0].recursion_limit = 2;
  link_to(g, 0, 0, Face::kPosZ).scale = 2.0;
  const Phenotype ph = build(g);
  ASSERT_EQ(ph.parts.size(), 2u);
  EXPECT_NEAR(ph.parts[1].half_extents.x(), 0.5 * proto::kMaxBoxSize, kTol);
  EXPECT_NEAR(ph.parts[1].half_extents.y(), 0.1, kTol);
  EXPECT_NEAR(ph.parts[1].half_extents.z(), 0.3, kTol);
}

TEST(Phenotype, JointRangeIsWidenedToTheFloor) {
  proto::Genome g;
  g.nodes = {box_node(0.3, 0.3, 0.3), box_node(0.2, 0.2, 0.2), box_node(0.2, 0.2, 0.2),
             box_node(0.2, 0.2, 0.2)};
  g.nodes[1].joint.limit_lo = 0.0;
  g.nodes[1].joint.limit_hi = 0.0;
  g.nodes[2].joint.limit_lo = -0.05;
  g.nodes[2].joint.limit_hi = 0.5;
  g.nodes[3].joint.limit_lo = -1.2;
  g.nodes[3].joint.limit_hi = 2.0;
  link_to(g, 0, 1, Face::kPosX);
  link_to(g, 0, 2, Face::kNegX);
  link_to(g, 0, 3, Face::kPosZ);
  const Phenotype ph = build(g);
  ASSERT_EQ(ph.parts.size(), 4u);
  EXPECT_EQ(ph.parts[1].joint_lo, -proto::kMinJointHalfRange);
  EXPECT_EQ(ph.parts[1].joint_hi, proto::kMinJointHalfRange);
  EXPECT_EQ(ph.parts[2].joint_lo, -proto::kMinJointHalfRange);
  EXPECT_EQ(ph.parts[2].joint_hi, 0.5);
  EXPECT_EQ(ph.parts[3].joint_lo, -1.2);
  EXPECT_EQ(ph.parts[3].joint_hi, 2.0);
}

TEST(Phenotype, ReflectedTwinIsMirrorSymmetric) {
  // Root -> limb (node 1) twice, the second link identical but reflecting;
  // each limb carries a foot (node 2) on an angled link.
  proto::Genome g;
  g.nodes = {box_node(0.5, 0.3, 0.2), box_node(0.3, 0.1, 0.12), box_node(0.15, 0.1, 0.08)};
  g.nodes[1].joint.axis = proto::Axis::kY;
  g.nodes[2].joint.axis = proto::Axis::kZ;
  proto::Link limb;
  limb.child = 1;
  limb.face = Face::kPosY;
  limb.u = 0.3;
  limb.v = -0.4;
  limb.roll = 0.3;
  limb.pitch = 0.2;
  limb.yaw = 0.5;
  limb.scale = 0.9;
  g.nodes[0].links.push_back(limb);
  limb.reflect = true;
  g.nodes[0].links.push_back(limb);
  proto::Link& foot = link_to(g, 1, 2, Face::kNegZ);
  foot.u = -0.5;
  foot.v = 0.7;
  foot.yaw = -0.8;
  foot.pitch = 0.6;
  const Phenotype ph = build(g);
  // Pre-order: root, limb, foot, limb', foot'.
  ASSERT_EQ(ph.parts.size(), 5u);
  const Matrix3d m = mirror();
  const Vector3d origin = ph.parts[0].position;  // the mirror plane passes through the root centre
  for (int k : {1, 2}) {
    SCOPED_TRACE(k);
    const PartModel& a = ph.parts[static_cast<std::size_t>(k)];
    const PartModel& b = ph.parts[static_cast<std::size_t>(k + 2)];
    EXPECT_FALSE(a.mirrored);
    EXPECT_TRUE(b.mirrored);
    EXPECT_LT((b.half_extents - a.half_extents).norm(), kTol);
    EXPECT_EQ(b.mass, a.mass);
    EXPECT_LT((b.position - origin - m * (a.position - origin)).norm(), kTol);
    EXPECT_LT((b.joint_anchor - origin - m * (a.joint_anchor - origin)).norm(), kTol);
    EXPECT_LT((rotation(b) - m * rotation(a) * m).norm(), kTol);
    EXPECT_LT((b.joint_axis - (-(m * a.joint_axis))).norm(), kTol);  // pseudovector
    EXPECT_EQ(b.joint_lo, a.joint_lo);
    EXPECT_EQ(b.joint_hi, a.joint_hi);
    // The same hinge angle moves the twin to the mirror image of the original pose.
    const double angle = 0.7;
    const Matrix3d moved_a = Eigen::AngleAxisd(angle, a.joint_axis).toRotationMatrix() * rotation(a);
    const Matrix3d moved_b = Eigen::AngleAxisd(angle, b.joint_axis).toRotationMatrix() * rotation(b);
    EXPECT_LT((moved_b - m * moved_a * m).norm(), 1e-12);
    EXPECT_NEAR(rotation(b).determinant(), 1.0, 1e-12);
  }
  // The original limb is on the +y side, the twin on the -y side.
  EXPECT_GT(ph.parts[1].position.y(), 0.0);
  EXPECT_LT(ph.parts[3].position.y(), 0.0);
}

TEST(Phenotype, DoubleReflectionUnderAReflectedLimbCancels) {
  // root -reflect-> A -reflect-> B: B's link is back to unmirrored parity, so
  // in A's frame B sits where an unreflected child would.
  proto::Genome g;
  g.nodes = {box_node(0.3, 0.3, 0.3), box_node(0.2, 0.2, 0.2), box_node(0.1, 0.1, 0.1)};
  proto::Link& la = link_to(g, 0, 1, Face::kPosY);
  la.reflect = true;
  proto::Link& lb = link_to(g, 1, 2, Face::kPosY);
  lb.reflect = true;
  lb.u = 0.5;
  const Phenotype ph = build(g);
  ASSERT_EQ(ph.parts.size(), 3u);
  EXPECT_TRUE(ph.parts[1].mirrored);
  EXPECT_FALSE(ph.parts[2].mirrored);
  // A is mirrored onto the -y face: centre 0.15 + 0.1 below the root.
  EXPECT_NEAR(ph.parts[1].position.y() - ph.parts[0].position.y(), -0.25, kTol);
  // In A's frame, B sits on A's +Y face at u = 0.5 (t1 = Z): (0, 0.1 + 0.05, 0.05).
  const Vector3d local = rotation(ph.parts[1]).transpose() * (ph.parts[2].position - ph.parts[1].position);
  EXPECT_LT((local - Vector3d(0.0, 0.15, 0.05)).norm(), kTol);
}

TEST(Phenotype, BodyIsLiftedToTheSpawnClearance) {
  // Root 0.4 x 0.3 x 0.2 with a 0.16-tall leg below it: lowest point is the
  // leg's bottom at 0.1 + 0.16 = 0.26 below the root centre.
  proto::PhysicsSettings physics;
  physics.spawn_clearance_m = 0.07;
  proto::Genome g;
  g.nodes = {box_node(0.4, 0.3, 0.2), box_node(0.1, 0.2, 0.16)};
  Phenotype ph = build(g, physics);
  EXPECT_LT((ph.parts[0].position - Vector3d(0, 0, 0.1 + 0.07)).norm(), kTol);
  EXPECT_TRUE(ph.parts[0].orientation.isApprox(Eigen::Quaterniond::Identity()));

  link_to(g, 0, 1, Face::kNegZ);
  ph = build(g, physics);
  EXPECT_LT((ph.parts[0].position - Vector3d(0, 0, 0.26 + 0.07)).norm(), kTol);
  EXPECT_NEAR(ph.parts[1].position.z(), 0.08 + 0.07, kTol);
  EXPECT_NEAR(ph.parts[1].joint_anchor.z(), 0.16 + 0.07, kTol);
  double lowest = std::numeric_limits<double>::infinity();
  for (const PartModel& p : ph.parts) {
    for (const Vector3d& c : corners(p)) lowest = std::min(lowest, c.z());
  }
  EXPECT_NEAR(lowest, 0.07, kTol);
}

TEST(Phenotype, MassAndTorqueFollowTheFormulas) {
  proto::PhysicsSettings physics;
  physics.density = 500.0;
  physics.torque_scale = 1.5;
  physics.gravity = 9.81;
  proto::Genome g;
  g.nodes = {box_node(0.4, 0.3, 0.2), box_node(0.1, 0.25, 0.16)};
  g.nodes[1].joint.strength = 0.8;
  link_to(g, 0, 1, Face::kPosX).scale = 0.5;
  const Phenotype ph = build(g, physics);
  // Root: 500 * 0.4 * 0.3 * 0.2 = 12 kg, no joint.
  EXPECT_NEAR(ph.parts[0].mass, 12.0, 1e-9);
  EXPECT_EQ(ph.parts[0].max_torque, 0.0);
  // Child edges 0.05 x 0.125 x 0.08: mass 500 * 0.0005 = 0.25 kg;
  // torque 0.8 * 1.5 * 9.81 * 0.25 * 0.125 (longest edge) = 0.3678750 N m.
  EXPECT_NEAR(ph.parts[1].mass, 0.25, 1e-12);
  EXPECT_NEAR(ph.parts[1].max_torque, 0.367875, 1e-12);
}

TEST(Phenotype, BrainIsCompiledOverTheParts) {
  proto::Genome g;
  g.nodes = {box_node(0.3, 0.3, 0.3)};
  g.nodes[0].recursion_limit = 3;
  link_to(g, 0, 0, Face::kPosX);
  const Phenotype ph = build(g);
  EXPECT_EQ(ph.parts.size(), 3u);
  EXPECT_EQ(ph.brain.neurons.size(), 6u);
  EXPECT_EQ(ph.brain.part_effector.size(), 3u);
}

TEST(Phenotype, InvalidGenomeReturnsTheValidatorsStatus) {
  proto::Genome empty;
  auto r = build_phenotype(empty, {});
  ASSERT_FALSE(r.ok());
  const Status expected = proto::validate_genome(empty);
  EXPECT_EQ(r.status().code(), expected.code());
  EXPECT_EQ(r.status().message(), expected.message());

  proto::Genome bad_size;
  bad_size.nodes = {box_node(0.3, std::numeric_limits<double>::quiet_NaN(), 0.3)};
  r = build_phenotype(bad_size, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(r.status().message(), proto::validate_genome(bad_size).message());

  // 1 + 3 + 9 + 27 = 40 parts > 32: over budget.
  proto::Genome big;
  big.nodes = {box_node(0.1, 0.1, 0.1)};
  big.nodes[0].recursion_limit = 4;
  for (int i = 0; i < 3; ++i) link_to(big, 0, 0, Face::kPosX);
  r = build_phenotype(big, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kOverBudget);
  // A larger budget admits it.
  proto::GenomeBudget budget;
  budget.max_parts = 40;
  EXPECT_TRUE(build_phenotype(big, {}, budget).ok());
}

TEST(Phenotype, InvalidPhysicsSettingsAreReported) {
  proto::Genome g;
  g.nodes = {box_node(0.3, 0.3, 0.3)};
  proto::PhysicsSettings physics;
  physics.density = -1.0;
  auto r = build_phenotype(g, physics);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kInvalidArgument);
  EXPECT_NE(r.status().message().find("physics.density"), std::string::npos);
  physics = {};
  physics.spawn_clearance_m = std::numeric_limits<double>::infinity();
  r = build_phenotype(g, physics);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("physics.spawn_clearance_m"), std::string::npos);
}

TEST(Phenotype, RandomGenomesGrowSoundBodies) {
  // Random valid genomes: every part finite and within the box floors, every
  // child outside its parent's face plane, the body at the clearance, the
  // brain's outputs in range; building twice gives the same phenotype.
  Rng rng(2024);
  const proto::PhysicsSettings physics;
  int children = 0, mirrored = 0;
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE(trial);
    const proto::Genome g = proto::random_genome(rng);
    auto built = build_phenotype(g, physics);
    ASSERT_TRUE(built.ok()) << built.status().to_string();
    const Phenotype& ph = built.value();
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < ph.parts.size(); ++i) {
      const PartModel& p = ph.parts[i];
      ASSERT_TRUE(p.position.allFinite());
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(2.0 * p.half_extents[k], proto::kMinBoxSize - kTol);
        ASSERT_LE(2.0 * p.half_extents[k], proto::kMaxBoxSize + kTol);
      }
      ASSERT_GT(p.mass, 0.0);
      for (const Vector3d& c : corners(p)) lowest = std::min(lowest, c.z());
      if (p.parent < 0) continue;
      ++children;
      mirrored += p.mirrored ? 1 : 0;
      const PartModel& parent = ph.parts[static_cast<std::size_t>(p.parent)];
      const proto::Link& link = g.nodes[static_cast<std::size_t>(parent.node)]
                                    .links[static_cast<std::size_t>(p.parent_link)];
      // Outward normal of the face in the parent's frame (mirrored parts use M n).
      Vector3d n = Vector3d::Zero();
      const int face = static_cast<int>(link.face);
      n[face / 2] = (face % 2 == 0) ? 1.0 : -1.0;
      if (p.mirrored) n = mirror() * n;
      const Vector3d n_world = rotation(parent) * n;
      const double plane = n_world.dot(parent.position) + n.cwiseAbs().dot(parent.half_extents);
      double nearest = std::numeric_limits<double>::infinity();
      for (const Vector3d& c : corners(p)) nearest = std::min(nearest, n_world.dot(c));
      ASSERT_NEAR(nearest, plane, 1e-9);
      ASSERT_NEAR(n_world.dot(p.joint_anchor), plane, 1e-9);
      ASSERT_NEAR(p.joint_axis.norm(), 1.0, 1e-12);
      ASSERT_LE(p.joint_lo, -proto::kMinJointHalfRange);
      ASSERT_GE(p.joint_hi, proto::kMinJointHalfRange);
      ASSERT_GT(p.max_torque, 0.0 - kTol);
    }
    ASSERT_NEAR(lowest, physics.spawn_clearance_m, 1e-9);

    Brain brain(ph.brain);
    std::vector<double> angles(ph.parts.size(), 0.0);
    SensorFrame frame;
    frame.joint_angles = angles;
    for (int step = 0; step < 50; ++step) {
      for (double& a : angles) a = rng.uniform(-1.0, 1.0);
      brain.step(frame, physics.dt_s);
      for (double out : brain.outputs()) {
        ASSERT_GE(out, -1.0);
        ASSERT_LE(out, 1.0);
      }
    }

    auto again = build_phenotype(g, physics);
    ASSERT_TRUE(again.ok());
    for (std::size_t i = 0; i < ph.parts.size(); ++i) {
      ASSERT_EQ(again->parts[i].position, ph.parts[i].position);
      ASSERT_EQ(again->parts[i].orientation.coeffs(), ph.parts[i].orientation.coeffs());
      ASSERT_EQ(again->parts[i].joint_axis, ph.parts[i].joint_axis);
    }
  }
  // The sample exercised children and reflections, not only lone roots.
  EXPECT_GT(children, 300);
  EXPECT_GT(mirrored, 20);
}

}  // namespace
}  // namespace mg::worker
