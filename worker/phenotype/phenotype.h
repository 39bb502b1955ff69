// The phenotype: the fixed model of one creature, grown from its genome
// (docs/model.md, "Phenotype"). A pure function of the genome and the physics
// settings; holds no simulation state (that lives in the physics World).
//
// Geometry (see genome.h for the face-frame convention):
// - the root part's frame is the world frame at spawn, then the whole body
//   is lifted so its lowest box corner is spawn_clearance_m above z = 0;
// - a child's box edge lengths are its node's sizes times the cumulative
//   link scale, each clamped to [kMinBoxSize, kMaxBoxSize];
// - the child attaches at the point (u, v) of the parent's face; its centre
//   is pushed out along the face normal by the child's extent in that
//   direction, so no child starts inside its parent;
// - a reflecting link mirrors the subtree across the parent's x-z plane
//   (positions y -> -y, rotations conjugated, hinge axes as pseudovectors),
//   so the same neural signals move a mirrored limb symmetrically;
// - joint ranges narrower than +-kMinJointHalfRange are widened to it.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/status.h"
#include "proto/task.h"
#include "worker/brain/brain.h"

namespace mg::worker {

struct PartModel {
  int node = 0;          // genotype node
  int parent = -1;       // parent part index, -1 for the root
  int parent_link = -1;  // link index in the parent's node
  bool mirrored = false;
  Eigen::Vector3d half_extents = Eigen::Vector3d::Constant(0.15);  // [m]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();              // box centre at spawn, world [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity(); // at spawn, world
  double mass = 0.0;                                               // [kg]
  // The hinge to the parent; meaningful only when parent >= 0.
  Eigen::Vector3d joint_anchor = Eigen::Vector3d::Zero();  // world, at spawn [m]
  Eigen::Vector3d joint_axis = Eigen::Vector3d::UnitX();   // unit, world, at spawn
  double joint_lo = 0.0;   // [rad], after the range floor
  double joint_hi = 0.0;   // [rad]
  double max_torque = 0.0; // [N m]
};

struct Phenotype {
  std::vector<PartModel> parts;  // parts[0] is the root; parents precede children
  BrainModel brain;
};

// Validates the genome against `budget` (returning that Status on failure),
// unrolls it and builds the phenotype.
Result<Phenotype> build_phenotype(const proto::Genome& genome,
                                  const proto::PhysicsSettings& physics,
                                  const proto::GenomeBudget& budget = {});

}  // namespace mg::worker
