#include "worker/physics/world.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include <ode/ode.h>

#include "proto/assert.h"
#include "worker/physics/ode_runtime.h"

namespace mg::worker {
namespace {

using physics_detail::MessageCapture;
using physics_detail::OdeError;
using physics_detail::OdeMessageLog;

constexpr int kMaxContactsPerBox = 4;  // a box touches a plane at most at 4 corners
constexpr double kContactSurfaceLayer = 0.001;  // [m] allowed resting penetration
constexpr double kPi = 3.14159265358979323846;

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

bool finite3(const Eigen::Vector3d& v) { return v.allFinite(); }

Status validate_phenotype(const Phenotype& ph) {
  if (ph.parts.empty()) return Status::invalid_argument("phenotype.parts: must not be empty");
  for (std::size_t i = 0; i < ph.parts.size(); ++i) {
    const PartModel& p = ph.parts[i];
    const std::string at = "phenotype.parts[" + std::to_string(i) + "].";
    if (i == 0 && p.parent != -1) return Status::invalid_argument(at + "parent: the root has parent -1, got " + std::to_string(p.parent));
    if (i > 0 && (p.parent < 0 || static_cast<std::size_t>(p.parent) >= i)) {
      return Status::invalid_argument(at + "parent: must be an earlier part, got " + std::to_string(p.parent));
    }
    if (!finite3(p.half_extents) || p.half_extents.minCoeff() <= 0.0) {
      return Status::invalid_argument(at + "half_extents: must be finite and > 0, got min " + num(p.half_extents.minCoeff()));
    }
    if (!finite3(p.position)) return Status::invalid_argument(at + "position: must be finite");
    if (!p.orientation.coeffs().allFinite() || std::abs(p.orientation.norm() - 1.0) > 1e-6) {
      return Status::invalid_argument(at + "orientation: must be a unit quaternion, norm " + num(p.orientation.norm()));
    }
    if (!std::isfinite(p.mass) || p.mass <= 0.0) return Status::invalid_argument(at + "mass: must be finite and > 0, got " + num(p.mass));
    if (i == 0) continue;
    if (!finite3(p.joint_anchor)) return Status::invalid_argument(at + "joint_anchor: must be finite");
    if (!finite3(p.joint_axis) || std::abs(p.joint_axis.norm() - 1.0) > 1e-6) {
      return Status::invalid_argument(at + "joint_axis: must be a unit vector, norm " + num(p.joint_axis.norm()));
    }
    if (!(p.joint_lo >= -kPi && p.joint_lo <= 0.0)) return Status::invalid_argument(at + "joint_lo: must lie in [-pi, 0], got " + num(p.joint_lo));
    if (!(p.joint_hi >= 0.0 && p.joint_hi <= kPi)) return Status::invalid_argument(at + "joint_hi: must lie in [0, pi], got " + num(p.joint_hi));
    if (!(p.joint_hi > p.joint_lo)) return Status::invalid_argument(at + "joint_hi: must exceed joint_lo, got " + num(p.joint_hi));
    if (!std::isfinite(p.max_torque) || p.max_torque < 0.0) {
      return Status::invalid_argument(at + "max_torque: must be finite and >= 0, got " + num(p.max_torque));
    }
  }
  return Status::ok();
}

Eigen::Vector3d vec(const dReal* v) { return {v[0], v[1], v[2]}; }

}  // namespace

StepperKind choose_stepper(const proto::PhysicsSettings& settings, int bodies) {
  switch (settings.stepper) {
    case proto::Stepper::kStep: return StepperKind::kStep;
    case proto::Stepper::kQuickStep: return StepperKind::kQuickStep;
    case proto::Stepper::kAuto: break;
  }
  return bodies <= settings.auto_quickstep_bodies ? StepperKind::kStep : StepperKind::kQuickStep;
}

const char* stepper_name(StepperKind kind) {
  return kind == StepperKind::kStep ? "step" : "quickstep";
}


struct World::Impl {
  proto::PhysicsSettings settings;
  StepperKind stepper = StepperKind::kStep;
  dWorldID world = nullptr;
  dGeomID plane = nullptr;
  dJointGroupID contact_group = nullptr;
  std::vector<dBodyID> bodies;
  std::vector<dGeomID> geoms;
  std::vector<dJointID> hinges;  // per part; nullptr for the root
  std::vector<double> joint_lo, joint_hi, max_torque;
  std::array<dContact, kMaxContactsPerBox> contacts{};
  std::int64_t steps = 0;
  int last_contacts = 0;
  Status failure;  // ok until ODE reported an error
  OdeMessageLog messages;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  ~Impl() {
    MessageCapture capture(messages);
    try {
      if (contact_group != nullptr) dJointGroupDestroy(contact_group);
      for (dGeomID g : geoms) dGeomDestroy(g);
      if (plane != nullptr) dGeomDestroy(plane);
      if (world != nullptr) dWorldDestroy(world);  // bodies and hinges with it
    } catch (const OdeError&) {
      // Nothing left to report to: the world is being discarded.
    }
  }

  void build(const Phenotype& ph) {
    world = dWorldCreate();
    dWorldSetGravity(world, 0.0, 0.0, -settings.gravity);
    dWorldSetERP(world, settings.erp);
    dWorldSetCFM(world, settings.cfm);
    dWorldSetAutoDisableFlag(world, 0);
    dWorldSetContactSurfaceLayer(world, kContactSurfaceLayer);
    dWorldSetQuickStepNumIterations(world, settings.quickstep_iterations);
    plane = dCreatePlane(nullptr, 0.0, 0.0, 1.0, 0.0);
    contact_group = dJointGroupCreate(0);

    const std::size_t n = ph.parts.size();
    bodies.reserve(n);
    geoms.reserve(n);
    hinges.assign(n, nullptr);
    joint_lo.assign(n, 0.0);
    joint_hi.assign(n, 0.0);
    max_torque.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
      const PartModel& p = ph.parts[i];
      const Eigen::Vector3d size = 2.0 * p.half_extents;
      dBodyID b = dBodyCreate(world);
      bodies.push_back(b);
      dMass m;
      dMassSetBoxTotal(&m, p.mass, size.x(), size.y(), size.z());
      dBodySetMass(b, &m);
      dBodySetPosition(b, p.position.x(), p.position.y(), p.position.z());
      const Eigen::Quaterniond q = p.orientation.normalized();
      const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
      dBodySetQuaternion(b, dq);
      dGeomID g = dCreateBox(nullptr, size.x(), size.y(), size.z());
      dGeomSetBody(g, b);
      geoms.push_back(g);
    }
    for (std::size_t i = 1; i < n; ++i) {
      const PartModel& p = ph.parts[i];
      dJointID j = dJointCreateHinge(world, nullptr);
      dJointAttach(j, bodies[i], bodies[static_cast<std::size_t>(p.parent)]);
      dJointSetHingeAnchor(j, p.joint_anchor.x(), p.joint_anchor.y(), p.joint_anchor.z());
      dJointSetHingeAxis(j, p.joint_axis.x(), p.joint_axis.y(), p.joint_axis.z());
      // Hi first: ODE ignores a lo stop above the current hi stop.
      dJointSetHingeParam(j, dParamHiStop, p.joint_hi);
      dJointSetHingeParam(j, dParamLoStop, p.joint_lo);
      dJointSetHingeParam(j, dParamVel, 0.0);
      dJointSetHingeParam(j, dParamFMax, p.max_torque);
      hinges[i] = j;
      joint_lo[i] = p.joint_lo;
      joint_hi[i] = p.joint_hi;
      max_torque[i] = p.max_torque;
    }
  }

  void collide_with_ground() {
    last_contacts = 0;
    for (std::size_t i = 0; i < geoms.size(); ++i) {
      const int found = dCollide(geoms[i], plane, kMaxContactsPerBox, &contacts[0].geom, sizeof(dContact));
      last_contacts += found;
      for (int c = 0; c < found; ++c) {
        dContact& contact = contacts[static_cast<std::size_t>(c)];
        contact.surface.mode = dContactApprox1;
        contact.surface.mu = settings.friction;
        dJointID cj = dJointCreateContact(world, contact_group, &contact);
        dJointAttach(cj, bodies[i], nullptr);
      }
    }
  }

  Status fail(const std::string& message) {
    failure = Status::internal(message);
    return failure;
  }
};

World::World(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;
World::~World() = default;

Result<World> World::create(const Phenotype& phenotype, const proto::PhysicsSettings& settings) {
  MG_RETURN_IF_ERROR(proto::validate_physics_settings(settings));
  MG_RETURN_IF_ERROR(validate_phenotype(phenotype));
  if (!physics_detail::ensure_ode_ready()) {
    return Status::internal("ODE: could not allocate its per-thread data");
  }
  auto impl = std::make_unique<Impl>();
  impl->settings = settings;
  impl->stepper = choose_stepper(settings, static_cast<int>(phenotype.parts.size()));
  MessageCapture capture(impl->messages);
  try {
    dRandSetSeed(kOdeRandomSeed);
    impl->build(phenotype);
  } catch (const OdeError& e) {
    return Status::internal(std::string("building the ODE world: ") + e.what());
  }
  return World(std::move(impl));
}

int World::body_count() const { return static_cast<int>(impl_->bodies.size()); }
StepperKind World::stepper() const { return impl_->stepper; }
std::int64_t World::steps() const { return impl_->steps; }
int World::last_contact_count() const { return impl_->last_contacts; }
double World::dt() const { return impl_->settings.dt_s; }
bool World::failed() const { return !impl_->failure.is_ok(); }

void World::set_motor(int part, double target_velocity, double max_torque) {
  MG_ASSERT(part >= 1 && part < body_count(), "set_motor: part has no joint");
  dJointID j = impl_->hinges[static_cast<std::size_t>(part)];
  dJointSetHingeParam(j, dParamVel, target_velocity);
  dJointSetHingeParam(j, dParamFMax, max_torque);
}

void World::drive_motors(std::span<const double> effectors) {
  MG_ASSERT(effectors.size() == impl_->bodies.size(), "drive_motors: one effector per part");
  const double speed = impl_->settings.max_motor_speed;
  for (std::size_t i = 1; i < effectors.size(); ++i) {
    const double e = std::clamp(effectors[i], -1.0, 1.0);
    dJointSetHingeParam(impl_->hinges[i], dParamVel, e * speed);
    dJointSetHingeParam(impl_->hinges[i], dParamFMax, impl_->max_torque[i]);
  }
}

void World::hold_motors() {
  for (std::size_t i = 1; i < impl_->hinges.size(); ++i) {
    dJointSetHingeParam(impl_->hinges[i], dParamVel, 0.0);
    dJointSetHingeParam(impl_->hinges[i], dParamFMax, impl_->max_torque[i]);
  }
}

Status World::step() {
  Impl& w = *impl_;
  if (!w.failure.is_ok()) return w.failure;
  MessageCapture capture(w.messages);
  try {
    w.collide_with_ground();
    const int ok = w.stepper == StepperKind::kStep ? dWorldStep(w.world, w.settings.dt_s)
                                                   : dWorldQuickStep(w.world, w.settings.dt_s);
    dJointGroupEmpty(w.contact_group);
    if (ok == 0) return w.fail("ODE: the stepper could not allocate its working memory");
  } catch (const OdeError& e) {
    return w.fail(e.what());
  }
  ++w.steps;
  return Status::ok();
}

BodyState World::body_state(int part) const {
  MG_ASSERT(part >= 0 && part < body_count(), "body_state: no such part");
  dBodyID b = impl_->bodies[static_cast<std::size_t>(part)];
  const dReal* q = dBodyGetQuaternion(b);
  BodyState s;
  s.position = vec(dBodyGetPosition(b));
  s.orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  s.linear_velocity = vec(dBodyGetLinearVel(b));
  s.angular_velocity = vec(dBodyGetAngularVel(b));
  return s;
}

Eigen::Vector3d World::position(int part) const {
  MG_ASSERT(part >= 0 && part < body_count(), "position: no such part");
  return vec(dBodyGetPosition(impl_->bodies[static_cast<std::size_t>(part)]));
}

Eigen::Matrix3d World::rotation(int part) const {
  MG_ASSERT(part >= 0 && part < body_count(), "rotation: no such part");
  const dReal* r = dBodyGetRotation(impl_->bodies[static_cast<std::size_t>(part)]);
  Eigen::Matrix3d m;
  m << r[0], r[1], r[2], r[4], r[5], r[6], r[8], r[9], r[10];  // ODE: 3x4 row-major
  return m;
}

Eigen::Vector3d World::linear_velocity(int part) const {
  MG_ASSERT(part >= 0 && part < body_count(), "linear_velocity: no such part");
  return vec(dBodyGetLinearVel(impl_->bodies[static_cast<std::size_t>(part)]));
}

Eigen::Vector3d World::angular_velocity(int part) const {
  MG_ASSERT(part >= 0 && part < body_count(), "angular_velocity: no such part");
  return vec(dBodyGetAngularVel(impl_->bodies[static_cast<std::size_t>(part)]));
}

double World::hinge_angle(int part) const {
  MG_ASSERT(part >= 1 && part < body_count(), "hinge_angle: part has no joint");
  return dJointGetHingeAngle(impl_->hinges[static_cast<std::size_t>(part)]);
}

double World::joint_sensor(int part) const {
  if (part == 0) return 0.0;
  const auto i = static_cast<std::size_t>(part);
  const double lo = impl_->joint_lo[i];
  const double hi = impl_->joint_hi[i];
  const double a = hinge_angle(part);
  return std::clamp(2.0 * (a - lo) / (hi - lo) - 1.0, -1.0, 1.0);
}

double World::anchor_separation(int part) const {
  MG_ASSERT(part >= 1 && part < body_count(), "anchor_separation: part has no joint");
  dJointID j = impl_->hinges[static_cast<std::size_t>(part)];
  dVector3 a1, a2;
  dJointGetHingeAnchor(j, a1);
  dJointGetHingeAnchor2(j, a2);
  const double dx = a1[0] - a2[0], dy = a1[1] - a2[1], dz = a1[2] - a2[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

Digest128 World::state_digest() const {
  Digest d;
  d.u64(impl_->bodies.size());
  for (dBodyID b : impl_->bodies) {
    for (const dReal* v : {dBodyGetPosition(b), dBodyGetLinearVel(b), dBodyGetAngularVel(b)}) {
      d.f64(v[0]).f64(v[1]).f64(v[2]);
    }
    const dReal* q = dBodyGetQuaternion(b);
    d.f64(q[0]).f64(q[1]).f64(q[2]).f64(q[3]);
  }
  d.i64(impl_->steps);
  return d.finish();
}

std::span<const std::string> World::ode_messages() const { return impl_->messages.first; }
std::int64_t World::ode_message_count() const { return impl_->messages.count; }

void World::set_body_velocity(int part, const Eigen::Vector3d& linear, const Eigen::Vector3d& angular) {
  MG_ASSERT(part >= 0 && part < body_count(), "set_body_velocity: no such part");
  dBodyID b = impl_->bodies[static_cast<std::size_t>(part)];
  dBodySetLinearVel(b, linear.x(), linear.y(), linear.z());
  dBodySetAngularVel(b, angular.x(), angular.y(), angular.z());
}

Status World::provoke_ode_error() {
  Impl& w = *impl_;
  MessageCapture capture(w.messages);
  try {
    dMass m;
    dMassSetBoxTotal(&m, 1.0, 1.0, 1.0, 1.0);
    m.mass = -1.0;
    dBodySetMass(w.bodies[0], &m);
  } catch (const OdeError& e) {
    return w.fail(e.what());
  }
  return w.fail("provoke_ode_error: ODE accepted a negative mass (its argument checks are compiled out)");
}

}  // namespace mg::worker
