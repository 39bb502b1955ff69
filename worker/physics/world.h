// The simulation state of one creature: its own ODE world (docs/model.md,
// "Physics"), built from a Phenotype (the fixed model) and the physics
// settings. This and worker/physics/*.cc are the only code that sees ODE.
//
// World setup:
// - gravity -settings.gravity along z, ERP/CFM from the settings, auto-disable
//   off, a ground plane z = 0;
// - one box body per part at its spawn pose, mass from the phenotype
//   (uniform box inertia);
// - one hinge per non-root part: body 1 the part, body 2 its parent, anchor
//   and axis from the phenotype, stops at [joint_lo, joint_hi] (angle 0 is
//   the spawn pose), a velocity motor (dParamVel, dParamFMax);
// - contacts only between each box and the plane (each box is collided with
//   the plane directly: no collision space, no pair tests, no
//   self-collision), Coulomb friction settings.friction (ODE's friction
//   pyramid, dContactApprox1), no bounce, a 1 mm contact surface layer;
// - a fixed step settings.dt_s with dWorldStep or dWorldQuickStep
//   (choose_stepper).
//
// Errors: bad settings or an inconsistent phenotype are Status
// kInvalidArgument from create(). When ODE itself reports an error (its
// argument checks and internal assertions, which would otherwise end the
// process), the call returns Status kInternal with ODE's message, the world
// is marked failed, and every later step() returns the same status. ODE's
// informational messages are recorded (ode_messages()), never printed.
//
// Determinism: a World's trajectory is a pure function of (phenotype,
// settings, the sequence of motor commands). create() resets ODE's
// process-global random seed (read by QuickStep), so step one World at a
// time per process when bit-identity matters.
//
// Thread rules: a World is used by one thread. Part indices are phenotype
// part indices: 0 is the root, which has no joint.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "proto/digest.h"
#include "proto/status.h"
#include "proto/task.h"
#include "worker/phenotype/phenotype.h"

namespace mg::worker {

// The fixed seed given to dRandSetSeed before every world.
inline constexpr unsigned long kOdeRandomSeed = 0x6d67u;  // "mg"

struct BodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();              // box centre, world [m]
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity(); // body to world
  Eigen::Vector3d linear_velocity = Eigen::Vector3d::Zero();       // [m/s]
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      // world [rad/s]
};

enum class StepperKind : std::uint8_t { kStep, kQuickStep };

// kStep/kQuickStep as asked; kAuto gives kStep up to
// settings.auto_quickstep_bodies bodies and kQuickStep above.
StepperKind choose_stepper(const proto::PhysicsSettings& settings, int bodies);
const char* stepper_name(StepperKind kind);  // "step", "quickstep"

class World {
 public:
  // REQUIRES nothing of the inputs: a phenotype with no parts, a parent
  // index that does not precede its child, a non-finite or non-positive
  // size or mass, a non-unit axis or a joint range outside [-pi, pi] with
  // lo <= 0 <= hi gives kInvalidArgument naming "parts[i].field".
  static Result<World> create(const Phenotype& phenotype, const proto::PhysicsSettings& settings);

  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  ~World();

  int body_count() const;
  StepperKind stepper() const;
  std::int64_t steps() const;  // step() calls that succeeded
  int last_contact_count() const;  // ground contacts of the last step
  double dt() const;
  bool failed() const;

  // Motor commands, kept until changed. REQUIRES: 1 <= part < body_count().
  // Target velocity [rad/s] and the torque bound [N m] of the part's hinge.
  void set_motor(int part, double target_velocity, double max_torque);
  // Every joint: target velocity effectors[part] * max_motor_speed (each
  // clamped to [-1, 1]), torque bound the part's max_torque. Entry 0 (the
  // root) is ignored. REQUIRES: effectors.size() == body_count().
  void drive_motors(std::span<const double> effectors);
  // Every joint holds still: target velocity 0, torque bound max_torque.
  void hold_motors();

  // One fixed time step: ground contacts, the stepper, contact cleanup.
  Status step();

  // State readers. REQUIRES: 0 <= part < body_count().
  BodyState body_state(int part) const;
  Eigen::Vector3d position(int part) const;
  Eigen::Matrix3d rotation(int part) const;  // columns: the body's axes in world
  Eigen::Vector3d linear_velocity(int part) const;
  Eigen::Vector3d angular_velocity(int part) const;
  // Hinge readers. REQUIRES: 1 <= part < body_count().
  double hinge_angle(int part) const;  // [rad], 0 at the spawn pose
  // The joint-angle sensor reading: the hinge angle mapped linearly from
  // [joint_lo, joint_hi] to [-1, 1], clamped. 0 for part 0 (no joint).
  double joint_sensor(int part) const;
  // Distance [m] between the hinge anchor as seen from the part and as seen
  // from its parent: 0 for an intact joint.
  double anchor_separation(int part) const;

  // XXH3-128 over the body count, every body's position, quaternion,
  // linear and angular velocity (bit patterns, part order) and steps().
  Digest128 state_digest() const;

  // What ODE reported through its message channel while this world ran.
  std::span<const std::string> ode_messages() const;
  std::int64_t ode_message_count() const;

  // Fault injection for tests: overwrite a body's velocities.
  void set_body_velocity(int part, const Eigen::Vector3d& linear, const Eigen::Vector3d& angular);
  // Fault injection for tests: makes a deliberately invalid ODE call (a
  // negative mass for the root body), which ODE's argument checks reject.
  // Returns the resulting kInternal status and leaves the world failed.
  Status provoke_ode_error();

 private:
  struct Impl;
  explicit World(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mg::worker
