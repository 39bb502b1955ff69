// evaluate(): the sequence, the settling rule, the result fields, settings
// and genome errors, and each task's fitness recomputed from the observed
// trajectory.
#include "worker/eval/evaluate.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "proto/genome/binary_codec.h"
#include "tests/unit/worker/eval/test_genomes.h"
#include "worker/eval/observer.h"

namespace mg::worker {
namespace {

using proto::EvalResult;
using proto::Failure;

proto::TaskSpec task_of(proto::TaskKind kind, double seconds = 3.0) {
  proto::TaskSpec t;
  t.kind = kind;
  t.eval_seconds = seconds;
  return t;
}

// Records the root after every control step, the light, and the settled pose.
class Trace final : public EvalObserver {
 public:
  void on_world_created(const Phenotype&, const World& w) override { spawn_root = w.position(0); }
  void on_measurement_start(const MeasurementStart& s, const World&) override { start = s; started = true; }
  void on_control_step(const ControlStepView& v, const World&) override {
    lights.push_back(v.light_position);
    relocated.push_back(v.light_relocated);
    vision.push_back({v.sva, v.svd, v.svaz});
    effectors.emplace_back(v.effectors.begin(), v.effectors.end());
  }
  void after_physics_step(EvalPhase phase, const World& w) override {
    if (phase == EvalPhase::kMeasure) roots.push_back(w.position(0));
  }
  void on_finish(const EvalResult& r, const World*) override { finished = r; }

  Eigen::Vector3d spawn_root = Eigen::Vector3d::Zero();
  MeasurementStart start;
  bool started = false;
  std::vector<Eigen::Vector3d> lights;
  std::vector<bool> relocated;
  std::vector<std::array<double, 3>> vision;
  std::vector<std::vector<double>> effectors;
  std::vector<Eigen::Vector3d> roots;  // after every measured physics step
  EvalResult finished;
};

TEST(Evaluate, WalkerGivesValidResultWithCountedSteps) {
  const proto::TaskSpec task = task_of(proto::TaskKind::kWalk, 2.0);
  proto::PhysicsSettings physics;
  physics.control_period_steps = 2;
  Trace trace;
  const EvalResult r = evaluate_observed(testing::walker(), task, physics, 7, {}, trace);
  ASSERT_TRUE(r.valid) << r.detail;
  EXPECT_EQ(r.failure, Failure::kNone);
  EXPECT_TRUE(r.detail.empty());
  EXPECT_EQ(r.bodies, 5);
  EXPECT_GE(r.settle_steps, 50);   // min_s 0.5 s at dt 0.01
  EXPECT_LE(r.settle_steps, 300);  // max_s 3 s
  EXPECT_EQ(r.steps, r.settle_steps + 100 * 2);  // 100 control steps of 2 physics steps
  EXPECT_EQ(trace.effectors.size(), 100u);
  EXPECT_EQ(trace.start.settle_steps, r.settle_steps);
  EXPECT_EQ(trace.finished.state_digest, r.state_digest);
  // Walk fitness is the horizontal distance from the settled root.
  const Eigen::Vector3d d = trace.roots.back() - trace.start.settled_root_position;
  EXPECT_DOUBLE_EQ(r.fitness, std::hypot(d.x(), d.y()));
}

TEST(Evaluate, SameInputsGiveBitIdenticalResults) {
  for (proto::TaskKind kind : {proto::TaskKind::kWalk, proto::TaskKind::kJump, proto::TaskKind::kLight}) {
    const EvalResult a = evaluate(testing::vision_walker(), task_of(kind), {}, 99);
    const EvalResult b = evaluate(testing::vision_walker(), task_of(kind), {}, 99);
    ASSERT_TRUE(a.valid) << a.detail;
    EXPECT_EQ(a.state_digest, b.state_digest);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.fitness), std::bit_cast<std::uint64_t>(b.fitness));
    EXPECT_EQ(a.steps, b.steps);
  }
}

TEST(Evaluate, ObserverThatOnlyReadsDoesNotChangeTheResult) {
  Trace trace;
  const EvalResult a = evaluate(testing::walker(), task_of(proto::TaskKind::kLight), {}, 5);
  const EvalResult b = evaluate_observed(testing::walker(), task_of(proto::TaskKind::kLight), {}, 5, {}, trace);
  EXPECT_EQ(a.state_digest, b.state_digest);
  EXPECT_EQ(a.fitness, b.fitness);
}

TEST(Evaluate, SettlingEndsAtMaxWhenRestNeverLastsLongEnough) {
  proto::TaskSpec task = task_of(proto::TaskKind::kWalk, 0.5);
  task.settle.min_s = 0.2;
  task.settle.max_s = 1.5;
  task.settle.rest_time_s = 2.0;  // longer than max_s: rest can never be confirmed
  const EvalResult r = evaluate(testing::walker(), task, {}, 1);
  ASSERT_TRUE(r.valid) << r.detail;
  EXPECT_EQ(r.settle_steps, 150);
  EXPECT_EQ(r.steps, 150 + 50);
}

TEST(Evaluate, SettlingEndsOnceTheRootHasRestedAfterMinTime) {
  proto::Genome block;
  block.nodes.push_back(testing::box_node({0.4, 0.4, 0.2}, testing::sensor_and_effector()));
  proto::TaskSpec task = task_of(proto::TaskKind::kWalk, 0.0);
  task.settle.min_s = 0.5;
  task.settle.max_s = 3.0;
  task.settle.rest_time_s = 0.2;
  const EvalResult r = evaluate(block, task, {}, 1);
  ASSERT_TRUE(r.valid) << r.detail;
  // A block dropped 5 cm lands within ~0.1 s and rests: settling ends at
  // min_s if it has rested for the last 0.2 s by then.
  EXPECT_EQ(r.settle_steps, 50);
  EXPECT_EQ(r.steps, 50);
  EXPECT_EQ(r.fitness, 0.0);

  task.settle.min_s = 0.0;
  const EvalResult early = evaluate(block, task, {}, 1);
  EXPECT_GT(early.settle_steps, 20);  // fall + 0.2 s of rest
  EXPECT_LT(early.settle_steps, 50);
}

TEST(Evaluate, InvalidSettingsAreReportedAndNothingIsSimulated) {
  proto::PhysicsSettings physics;
  physics.dt_s = 0.0;
  EvalResult r = evaluate(testing::walker(), task_of(proto::TaskKind::kWalk), physics, 1);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.failure, Failure::kInvalidSettings);
  EXPECT_NE(r.detail.find("physics.dt_s"), std::string::npos) << r.detail;
  EXPECT_EQ(r.steps, 0);
  EXPECT_EQ(r.fitness, 0.0);

  proto::TaskSpec task = task_of(proto::TaskKind::kWalk);
  task.settle.max_s = 0.1;  // below min_s
  r = evaluate(testing::walker(), task, {}, 1);
  EXPECT_EQ(r.failure, Failure::kInvalidSettings);
  EXPECT_NE(r.detail.find("task.settle.max_s"), std::string::npos) << r.detail;

  task = task_of(proto::TaskKind::kLight);
  task.light.sensing_radius_m = 1.0;
  r = evaluate(testing::walker(), task, {}, 1);
  EXPECT_EQ(r.failure, Failure::kInvalidSettings);
  EXPECT_NE(r.detail.find("sensing_radius_m"), std::string::npos) << r.detail;

  task = task_of(proto::TaskKind::kWalk);
  task.eval_seconds = std::nan("");
  r = evaluate(testing::walker(), task, {}, 1);
  EXPECT_EQ(r.failure, Failure::kInvalidSettings);
}

TEST(Evaluate, EncodedGenomeMatchesDecodedAndGarbageIsInvalidGenome) {
  const std::vector<std::uint8_t> bytes = proto::encode_genome(testing::walker());
  const proto::TaskSpec task = task_of(proto::TaskKind::kWalk, 1.0);
  const EvalResult a = evaluate_encoded(bytes, task, {}, 3);
  const EvalResult b = evaluate(testing::walker(), task, {}, 3);
  ASSERT_TRUE(a.valid) << a.detail;
  EXPECT_EQ(a.state_digest, b.state_digest);

  const std::vector<std::uint8_t> garbage = {'M', 'G', 'G', 1, 0xff, 0xff, 0x03};
  const EvalResult g = evaluate_encoded(garbage, task, {}, 3);
  EXPECT_FALSE(g.valid);
  EXPECT_EQ(g.failure, Failure::kInvalidGenome);
  EXPECT_FALSE(g.detail.empty());
  EXPECT_EQ(g.steps, 0);
  EXPECT_EQ(g.bodies, 0);

  std::vector<std::uint8_t> truncated(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 2));
  EXPECT_EQ(evaluate_encoded(truncated, task, {}, 3).failure, Failure::kInvalidGenome);
}

TEST(Evaluate, JumpFitnessIsTheHighestRootRiseAboveSettledHeight) {
  Trace trace;
  const EvalResult r = evaluate_observed(testing::walker(), task_of(proto::TaskKind::kJump), {}, 2, {}, trace);
  ASSERT_TRUE(r.valid) << r.detail;
  double best = 0.0;
  for (const Eigen::Vector3d& p : trace.roots) best = std::max(best, p.z() - trace.start.settled_root_position.z());
  EXPECT_DOUBLE_EQ(r.fitness, best);
  EXPECT_GE(r.fitness, 0.0);
  EXPECT_FALSE(trace.start.has_light);
}

TEST(Evaluate, LightIsPlacedAtStartDistanceOnABearingFromTheEnvSeed) {
  proto::TaskSpec task = task_of(proto::TaskKind::kLight, 0.5);
  task.light.start_distance_m = 7.0;
  task.light.height_m = 0.4;
  std::vector<Eigen::Vector3d> lights;
  for (std::uint64_t seed : {1u, 2u, 1u}) {
    Trace trace;
    ASSERT_TRUE(evaluate_observed(testing::walker(), task, {}, seed, {}, trace).valid);
    ASSERT_TRUE(trace.start.has_light);
    const Eigen::Vector3d rel = trace.start.light_position - trace.start.settled_root_position;
    EXPECT_NEAR(std::hypot(rel.x(), rel.y()), 7.0, 1e-12);
    EXPECT_DOUBLE_EQ(trace.start.light_position.z(), 0.4);
    lights.push_back(rel);
  }
  EXPECT_EQ(lights[0], lights[2]);
  EXPECT_GT((lights[0] - lights[1]).norm(), 1e-3);
}

// Omega recomputed from the observed trajectory.
double omega_from(const Trace& t, int period, double control_dt) {
  double sum = 0.0;
  double prev = (t.lights.front() - t.start.settled_root_position).norm();
  for (std::size_t i = 0; i < t.lights.size(); ++i) {
    const Eigen::Vector3d& root = t.roots[(i + 1) * static_cast<std::size_t>(period) - 1];
    const double d = (t.lights[i] - root).norm();
    if (!t.relocated[i]) sum += prev - d;
    prev = d;
  }
  return sum / (static_cast<double>(t.lights.size()) * control_dt);
}

TEST(Evaluate, LightFitnessIsMeanApproachSpeedInMetresPerSecond) {
  proto::TaskSpec task = task_of(proto::TaskKind::kLight, 4.0);
  proto::PhysicsSettings physics;
  physics.control_period_steps = 3;
  Trace trace;
  const EvalResult r = evaluate_observed(testing::vision_walker(), task, physics, 11, {}, trace);
  ASSERT_TRUE(r.valid) << r.detail;
  ASSERT_EQ(trace.lights.size(), 133u);  // round(4 / 0.03)
  EXPECT_NEAR(r.fitness, omega_from(trace, 3, 0.03), 1e-12);
  // Without relocation the sum telescopes: net approach over the time.
  const double net = (trace.lights[0] - trace.start.settled_root_position).norm() -
                     (trace.lights[0] - trace.roots.back()).norm();
  EXPECT_NEAR(r.fitness, net / (133 * 0.03), 1e-9);
}

TEST(Evaluate, LightRelocationMovesItAndThatStepContributesZero) {
  proto::TaskSpec task = task_of(proto::TaskKind::kLight, 3.0);
  task.light.relocation_period_s = 1.0;
  task.light.start_distance_m = 5.0;
  Trace trace;
  const EvalResult r = evaluate_observed(testing::vision_walker(), task, {}, 4, {}, trace);
  ASSERT_TRUE(r.valid) << r.detail;
  ASSERT_EQ(trace.relocated.size(), 300u);
  for (std::size_t i = 0; i < trace.relocated.size(); ++i) {
    const bool due = i == 100 || i == 200;  // control steps 101 and 201
    EXPECT_EQ(trace.relocated[i], due) << i;
    if (i > 0) {
      EXPECT_EQ(trace.lights[i] != trace.lights[i - 1], due) << i;
    }
  }
  // The new light is at the start distance from the root at that moment.
  const Eigen::Vector3d rel = trace.lights[100] - trace.roots[99];
  EXPECT_NEAR(std::hypot(rel.x(), rel.y()), 5.0, 1e-12);
  EXPECT_NEAR(r.fitness, omega_from(trace, 1, 0.01), 1e-12);
}

TEST(Evaluate, StepperSettingIsHonouredAndBothGiveValidResults) {
  for (proto::Stepper s : {proto::Stepper::kStep, proto::Stepper::kQuickStep}) {
    proto::PhysicsSettings physics;
    physics.stepper = s;
    const EvalResult a = evaluate(testing::walker(), task_of(proto::TaskKind::kWalk, 1.0), physics, 1);
    const EvalResult b = evaluate(testing::walker(), task_of(proto::TaskKind::kWalk, 1.0), physics, 1);
    ASSERT_TRUE(a.valid) << a.detail;
    EXPECT_EQ(a.state_digest, b.state_digest);
  }
  proto::PhysicsSettings step, quick;
  step.stepper = proto::Stepper::kStep;
  quick.stepper = proto::Stepper::kQuickStep;
  EXPECT_NE(evaluate(testing::walker(), task_of(proto::TaskKind::kWalk, 1.0), step, 1).state_digest,
            evaluate(testing::walker(), task_of(proto::TaskKind::kWalk, 1.0), quick, 1).state_digest);
}

}  // namespace
}  // namespace mg::worker
