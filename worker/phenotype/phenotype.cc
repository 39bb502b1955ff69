#include "worker/phenotype/phenotype.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "proto/genome/unroll.h"
#include "proto/genome/validate.h"

namespace mg::worker {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Columns (t1, t2, n) of a face frame in the parent's axes (genome.h).
Matrix3d face_frame(proto::Face face) {
  const Vector3d x = Vector3d::UnitX(), y = Vector3d::UnitY(), z = Vector3d::UnitZ();
  Matrix3d f;
  switch (face) {
    case proto::Face::kPosX: f << y, z, x; break;
    case proto::Face::kNegX: f << z, y, -x; break;
    case proto::Face::kPosY: f << z, x, y; break;
    case proto::Face::kNegY: f << x, z, -y; break;
    case proto::Face::kPosZ: f << x, y, z; break;
    case proto::Face::kNegZ: f << y, x, -z; break;
  }
  return f;
}

// Mirror across the parent's x-z plane.
Matrix3d mirror_xz() { return Vector3d(1.0, -1.0, 1.0).asDiagonal(); }

// Half extents from a node's sizes and the cumulative scale, floored and capped.
Vector3d grown_half_extents(const proto::Node& node, double scale) {
  Vector3d h;
  for (int i = 0; i < 3; ++i) {
    const double edge = node.size[static_cast<std::size_t>(i)] * scale;
    h[i] = 0.5 * std::clamp(edge, proto::kMinBoxSize, proto::kMaxBoxSize);
  }
  return h;
}

// A link's placement of the child in the parent's local frame.
struct LocalPlacement {
  Vector3d anchor;    // hinge anchor on the parent's face
  Vector3d centre;    // child box centre
  Matrix3d rotation;  // child axes
  Vector3d axis;      // hinge axis (unit)
};

LocalPlacement place_child(const proto::Link& link, const proto::Joint& joint,
                           const Vector3d& parent_half, const Vector3d& child_half,
                           bool mirrored) {
  const Matrix3d f = face_frame(link.face);
  // Parent half extents along t1, t2, n (the face frame's columns are signed
  // parent axes, so |F|^T h picks the matching components).
  const Vector3d h_face = f.cwiseAbs().transpose() * parent_half;
  const Vector3d n = f.col(2);

  LocalPlacement p;
  p.anchor = f * Vector3d(link.u * h_face.x(), link.v * h_face.y(), h_face.z());
  const Matrix3d r = (Eigen::AngleAxisd(link.yaw, Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(link.pitch, Vector3d::UnitY()) *
                      Eigen::AngleAxisd(link.roll, Vector3d::UnitX()))
                         .toRotationMatrix();
  p.rotation = f * r;
  // The child's support along n: how far its box reaches from its centre
  // toward (and away from) the face. Pushing the centre out by that much puts
  // the child's nearest point exactly on the face plane.
  const Vector3d n_in_child = p.rotation.transpose() * n;
  const double support = n_in_child.cwiseAbs().dot(child_half);
  p.centre = p.anchor + n * support;
  p.axis = f.col(static_cast<int>(joint.axis));

  if (mirrored) {
    const Matrix3d m = mirror_xz();
    p.anchor = m * p.anchor;
    p.centre = m * p.centre;
    p.rotation = m * p.rotation * m;
    p.axis = -(m * p.axis);  // an axis of rotation is a pseudovector
  }
  return p;
}


}  // namespace

Result<Phenotype> build_phenotype(const proto::Genome& genome,
                                  const proto::PhysicsSettings& physics,
                                  const proto::GenomeBudget& budget) {
  MG_RETURN_IF_ERROR(proto::validate_physics_settings(physics));
  MG_RETURN_IF_ERROR(proto::validate_genome(genome, budget));
  auto unrolled = proto::unroll(genome, budget.max_parts);
  if (!unrolled.ok()) return unrolled.status();
  const std::vector<proto::UnrolledPart>& parts = unrolled.value();

  Phenotype ph;
  ph.parts.resize(parts.size());
  std::vector<Matrix3d> world_rotation(parts.size(), Matrix3d::Identity());

  for (std::size_t i = 0; i < parts.size(); ++i) {
    const proto::UnrolledPart& up = parts[i];
    const proto::Node& node = genome.nodes[static_cast<std::size_t>(up.node)];
    PartModel& pm = ph.parts[i];
    pm.node = up.node;
    pm.parent = up.parent;
    pm.parent_link = up.parent_link;
    pm.mirrored = up.mirrored;
    pm.half_extents = grown_half_extents(node, up.scale);
    const Vector3d edges = 2.0 * pm.half_extents;
    pm.mass = physics.density * edges.prod();

    if (up.parent < 0) continue;  // the root: world frame, no joint

    const std::size_t pi = static_cast<std::size_t>(up.parent);
    const PartModel& parent = ph.parts[pi];
    const proto::Link& link = genome.nodes[static_cast<std::size_t>(parent.node)]
                                  .links[static_cast<std::size_t>(up.parent_link)];
    const LocalPlacement local =
        place_child(link, node.joint, parent.half_extents, pm.half_extents, up.mirrored);
    const Matrix3d& rp = world_rotation[pi];
    world_rotation[i] = rp * local.rotation;
    pm.position = parent.position + rp * local.centre;
    pm.joint_anchor = parent.position + rp * local.anchor;
    pm.joint_axis = (rp * local.axis).normalized();
    pm.joint_lo = std::min(node.joint.limit_lo, -proto::kMinJointHalfRange);
    pm.joint_hi = std::max(node.joint.limit_hi, proto::kMinJointHalfRange);
    pm.max_torque = node.joint.strength * physics.torque_scale * physics.gravity * pm.mass *
                    edges.maxCoeff();
  }

  // Lift the body so its lowest box corner sits spawn_clearance_m above z = 0.
  double lowest = 0.0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const PartModel& pm = ph.parts[i];
    const double reach = world_rotation[i].row(2).cwiseAbs().dot(pm.half_extents);
    const double bottom = pm.position.z() - reach;
    if (i == 0 || bottom < lowest) lowest = bottom;
  }
  const double lift = physics.spawn_clearance_m - lowest;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    PartModel& pm = ph.parts[i];
    pm.position.z() += lift;
    if (pm.parent >= 0) pm.joint_anchor.z() += lift;
    pm.orientation = Eigen::Quaterniond(world_rotation[i]).normalized();
  }

  ph.brain = compile_brain(genome, parts);
  return ph;
}

}  // namespace mg::worker
