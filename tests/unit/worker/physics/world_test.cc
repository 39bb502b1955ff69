// The physics World against analytic results (free fall, rest, compound
// pendulum), its joint model, determinism and ODE error handling.
#include "worker/physics/world.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace mg::worker {
namespace {

constexpr double kPi = 3.14159265358979323846;

PartModel box(const Eigen::Vector3d& size, const Eigen::Vector3d& centre, double mass) {
  PartModel p;
  p.half_extents = size / 2.0;
  p.position = centre;
  p.mass = mass;
  return p;
}

// A heavy upright post standing on the ground with a light box hanging from
// a hinge (axis y) at the top of its +x face. Angle 0 is the spawn pose: the
// hanging box turned by `tilt` about the hinge.
Phenotype post_and_pendulum(double length, double tilt) {
  Phenotype ph;
  ph.parts.push_back(box({0.3, 0.3, 1.2}, {0.0, 0.0, 0.6}, 1000.0));
  const Eigen::Vector3d pivot(0.2, 0.0, 1.1);
  const Eigen::AngleAxisd turn(tilt, Eigen::Vector3d::UnitY());
  PartModel arm = box({0.05, 0.05, length}, pivot + turn * Eigen::Vector3d(0.0, 0.0, -length / 2.0), 1.0);
  arm.orientation = Eigen::Quaterniond(turn);
  arm.parent = 0;
  arm.joint_anchor = pivot;
  arm.joint_axis = Eigen::Vector3d::UnitY();
  arm.joint_lo = -3.0;
  arm.joint_hi = 3.0;
  arm.max_torque = 0.0;
  ph.parts.push_back(arm);
  return ph;
}

World make_world(const Phenotype& ph, const proto::PhysicsSettings& s = {}) {
  Result<World> w = World::create(ph, s);
  EXPECT_TRUE(w.ok()) << (w.ok() ? "" : w.status().to_string());
  return std::move(w).value();
}

void step_n(World& w, int n) {
  for (int i = 0; i < n; ++i) ASSERT_TRUE(w.step().is_ok());
}

TEST(PhysicsWorld, FreeFallMatchesSemiImplicitEulerAndAnalyticWithinItsError) {
  Phenotype ph;
  ph.parts.push_back(box({0.2, 0.2, 0.2}, {0.0, 0.0, 50.0}, 8.0));
  proto::PhysicsSettings s;
  World w = make_world(ph, s);
  const double g = s.gravity, dt = s.dt_s, z0 = 50.0;
  for (int n = 1; n <= 200; ++n) {
    ASSERT_TRUE(w.step().is_ok());
    const double t = n * dt;
    const double z = w.position(0).z();
    // ODE integrates v first, then x with the new v: z_n = z0 - g dt^2 n(n+1)/2,
    // i.e. the analytic value minus g t dt / 2.
    EXPECT_NEAR(z, z0 - g * dt * dt * n * (n + 1) / 2.0, 1e-9);
    EXPECT_LE(std::abs(z - (z0 - g * t * t / 2.0)), g * t * dt / 2.0 + 1e-9);
    EXPECT_NEAR(w.linear_velocity(0).z(), -g * t, 1e-9);
    EXPECT_NEAR(w.position(0).x(), 0.0, 1e-12);
  }
}

TEST(PhysicsWorld, BoxRestingOnThePlaneStaysPut) {
  Phenotype ph;
  ph.parts.push_back(box({0.4, 0.3, 0.2}, {1.0, -2.0, 0.1}, 24.0));
  World w = make_world(ph);
  step_n(w, 500);  // 5 s
  const BodyState st = w.body_state(0);
  EXPECT_NEAR(st.position.x(), 1.0, 1e-4);
  EXPECT_NEAR(st.position.y(), -2.0, 1e-4);
  EXPECT_NEAR(st.position.z(), 0.1, 2e-3);  // within the contact surface layer
  EXPECT_LT(st.linear_velocity.norm(), 1e-3);
  EXPECT_LT(st.angular_velocity.norm(), 1e-3);
  EXPECT_GT(std::abs(st.orientation.w()), 1.0 - 1e-6);
}

TEST(PhysicsWorld, DroppedBoxComesToRestOnThePlane) {
  Phenotype ph;
  ph.parts.push_back(box({0.3, 0.3, 0.3}, {0.0, 0.0, 1.0}, 27.0));
  World w = make_world(ph);
  step_n(w, 300);
  EXPECT_NEAR(w.position(0).z(), 0.15, 2e-3);
  EXPECT_LT(w.linear_velocity(0).norm(), 1e-2);
}

// Times at which the arm's angular velocity about y changes sign, linearly
// interpolated between steps.
std::vector<double> swing_reversals(World& w, int steps) {
  std::vector<double> t;
  double prev = w.angular_velocity(1).y();
  for (int n = 1; n <= steps; ++n) {
    EXPECT_TRUE(w.step().is_ok());
    const double cur = w.angular_velocity(1).y();
    if ((prev < 0.0) != (cur < 0.0) && prev != cur) {
      t.push_back((n - 1 + prev / (prev - cur)) * w.dt());
    }
    prev = cur;
  }
  return t;
}

TEST(PhysicsWorld, HingedPendulumPeriodMatchesCompoundPendulum) {
  const double length = 0.4, width = 0.05, g = 9.81;
  World w = make_world(post_and_pendulum(length, 0.1));
  // Compound pendulum pivoting at one end: I = m (a^2 + L^2) / 12 + m (L/2)^2.
  const double inertia_per_mass = (width * width + length * length) / 12.0 + length * length / 4.0;
  const double expected = 2.0 * kPi * std::sqrt(inertia_per_mass / (g * length / 2.0));
  const std::vector<double> rev = swing_reversals(w, 600);
  ASSERT_GE(rev.size(), 8u);
  const double period = 2.0 * (rev.back() - rev.front()) / static_cast<double>(rev.size() - 1);
  EXPECT_NEAR(period, expected, 0.01 * expected) << "expected " << expected;
  // Small oscillation about the hanging pose: the arm swings through -tilt.
  EXPECT_NEAR(w.anchor_separation(1), 0.0, 1e-3);
}

TEST(PhysicsWorld, MotorDrivesJointToItsStopAndSensorReadsOne) {
  Phenotype ph = post_and_pendulum(0.4, 0.0);
  ph.parts[1].joint_lo = -0.5;
  ph.parts[1].joint_hi = 0.8;
  ph.parts[1].max_torque = 50.0;
  World w = make_world(ph);
  EXPECT_DOUBLE_EQ(w.joint_sensor(0), 0.0);
  EXPECT_NEAR(w.joint_sensor(1), 2.0 * 0.5 / 1.3 - 1.0, 1e-9);  // angle 0 inside [-0.5, 0.8]
  const std::vector<double> forward = {0.0, 1.0};
  w.drive_motors(forward);
  step_n(w, 200);
  EXPECT_NEAR(w.hinge_angle(1), 0.8, 0.03);
  EXPECT_NEAR(w.joint_sensor(1), 1.0, 0.05);
  const std::vector<double> backward = {0.0, -5.0};  // clamped to -1
  w.drive_motors(backward);
  step_n(w, 200);
  EXPECT_NEAR(w.hinge_angle(1), -0.5, 0.03);
  EXPECT_NEAR(w.joint_sensor(1), -1.0, 0.05);
  EXPECT_LT(w.anchor_separation(1), 1e-3);
}

TEST(PhysicsWorld, HeldMotorKeepsJointStillAgainstGravity) {
  Phenotype ph = post_and_pendulum(0.4, 1.2);  // arm held out at 1.2 rad from hanging
  ph.parts[1].max_torque = 20.0;
  World w = make_world(ph);
  w.hold_motors();
  step_n(w, 300);
  EXPECT_NEAR(w.hinge_angle(1), 0.0, 0.01);
}

TEST(PhysicsWorld, NoSelfCollisionBetweenOverlappingParts) {
  // A child spawned deep inside its parent stays there: the two never collide.
  Phenotype ph;
  ph.parts.push_back(box({0.5, 0.5, 0.5}, {0.0, 0.0, 0.25}, 10.0));
  PartModel inner = box({0.2, 0.2, 0.2}, {0.0, 0.0, 0.25}, 1.0);
  inner.parent = 0;
  inner.joint_anchor = {0.0, 0.0, 0.25};
  inner.joint_axis = Eigen::Vector3d::UnitZ();
  inner.joint_lo = -1.0;
  inner.joint_hi = 1.0;
  inner.max_torque = 5.0;
  ph.parts.push_back(inner);
  World w = make_world(ph);
  w.hold_motors();
  step_n(w, 200);
  EXPECT_NEAR((w.position(1) - w.position(0)).norm(), 0.0, 1e-3);
  EXPECT_LT(w.linear_velocity(0).norm(), 1e-2);
}

TEST(PhysicsWorld, SameCommandsGiveBitIdenticalDigestWithEitherStepper) {
  for (proto::Stepper stepper : {proto::Stepper::kStep, proto::Stepper::kQuickStep}) {
    proto::PhysicsSettings s;
    s.stepper = stepper;
    std::vector<Digest128> digests;
    for (int run = 0; run < 2; ++run) {
      Phenotype ph = post_and_pendulum(0.4, 0.7);
      ph.parts[1].max_torque = 3.0;
      World w = make_world(ph, s);
      for (int n = 0; n < 300; ++n) {
        const std::vector<double> e = {0.0, std::sin(0.05 * n)};
        w.drive_motors(e);
        ASSERT_TRUE(w.step().is_ok());
      }
      digests.push_back(w.state_digest());
    }
    EXPECT_EQ(digests[0], digests[1]) << static_cast<int>(stepper);
  }
}

TEST(PhysicsWorld, DigestChangesWithStateAndStepCount) {
  Phenotype ph;
  ph.parts.push_back(box({0.2, 0.2, 0.2}, {0.0, 0.0, 0.1}, 8.0));
  World a = make_world(ph);
  World b = make_world(ph);
  EXPECT_EQ(a.state_digest(), b.state_digest());
  step_n(a, 1);
  EXPECT_NE(a.state_digest(), b.state_digest());
  b.set_body_velocity(0, {1e-12, 0.0, 0.0}, Eigen::Vector3d::Zero());
  step_n(b, 1);
  EXPECT_NE(a.state_digest(), b.state_digest());
}

TEST(PhysicsWorld, AutoStepperSwitchesAboveThreshold) {
  proto::PhysicsSettings s;
  s.auto_quickstep_bodies = 12;
  EXPECT_EQ(choose_stepper(s, 12), StepperKind::kStep);
  EXPECT_EQ(choose_stepper(s, 13), StepperKind::kQuickStep);
  s.stepper = proto::Stepper::kQuickStep;
  EXPECT_EQ(choose_stepper(s, 1), StepperKind::kQuickStep);
  s.stepper = proto::Stepper::kStep;
  EXPECT_EQ(choose_stepper(s, 100), StepperKind::kStep);
}

TEST(PhysicsWorld, FlungBodyTearsTheHingeApart) {
  World w = make_world(post_and_pendulum(0.4, 0.0));
  w.set_body_velocity(1, {5000.0, 0.0, 3000.0}, {0.0, 900.0, 0.0});
  ASSERT_TRUE(w.step().is_ok());
  EXPECT_GT(w.linear_velocity(1).norm() + w.anchor_separation(1), 30.0);
}

TEST(PhysicsWorld, RejectsInconsistentPhenotypeNamingTheField) {
  Phenotype empty;
  Result<World> r = World::create(empty, {});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), Status::Code::kInvalidArgument);

  Phenotype ph = post_and_pendulum(0.4, 0.0);
  ph.parts[1].mass = 0.0;
  r = World::create(ph, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("parts[1].mass"), std::string::npos) << r.status().message();

  ph = post_and_pendulum(0.4, 0.0);
  ph.parts[1].parent = 1;
  r = World::create(ph, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("parts[1].parent"), std::string::npos);

  ph = post_and_pendulum(0.4, 0.0);
  ph.parts[1].joint_hi = 4.0;
  r = World::create(ph, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("joint_hi"), std::string::npos);
}

TEST(PhysicsWorld, RejectsBadSettingsNamingTheField) {
  proto::PhysicsSettings s;
  s.dt_s = 0.0;
  Status st = proto::validate_physics_settings(s);
  EXPECT_EQ(st.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(st.message().find("physics.dt_s"), std::string::npos) << st.message();
  s = {};
  s.erp = std::nan("");
  EXPECT_NE(proto::validate_physics_settings(s).message().find("physics.erp"), std::string::npos);
  s = {};
  s.control_period_steps = 0;
  EXPECT_FALSE(proto::validate_physics_settings(s).is_ok());
  EXPECT_TRUE(proto::validate_physics_settings({}).is_ok());
}

TEST(PhysicsWorld, OdeErrorBecomesStatusAndProcessSurvives) {
  World w = make_world(post_and_pendulum(0.4, 0.0));
  const Status st = w.provoke_ode_error();
  EXPECT_EQ(st.code(), Status::Code::kInternal);
  EXPECT_NE(st.message().find("ODE"), std::string::npos) << st.message();
  EXPECT_TRUE(w.failed());
  // ODE's own explanation came through the message channel and was kept.
  ASSERT_GE(w.ode_message_count(), 1);
  EXPECT_NE(w.ode_messages()[0].find("mass must be > 0"), std::string::npos) << w.ode_messages()[0];
  const Status again = w.step();
  EXPECT_EQ(again.code(), Status::Code::kInternal);
  EXPECT_EQ(again.message(), st.message());
  // The process and ODE keep working for the next creature.
  World next = make_world(post_and_pendulum(0.4, 0.3));
  step_n(next, 10);
  EXPECT_FALSE(next.failed());
}

}  // namespace
}  // namespace mg::worker
