// TaskFitness against hand-computed trajectories, and validate_task.
#include "worker/eval/task_fitness.h"

#include <cmath>

#include <gtest/gtest.h>

namespace mg::worker {
namespace {

proto::TaskSpec task_of(proto::TaskKind kind) {
  proto::TaskSpec t;
  t.kind = kind;
  return t;
}

TEST(TaskFitness, WalkIsHorizontalDistanceFromSettledPosition) {
  const Eigen::Vector3d settled(1.0, 2.0, 0.3);
  TaskFitness f(task_of(proto::TaskKind::kWalk), 0.01, 1, settled);
  EXPECT_FALSE(f.has_light());
  EXPECT_DOUBLE_EQ(f.fitness(Eigen::Vector3d(4.0, 6.0, 9.0), 10), 5.0);  // 3-4-5, height ignored
  EXPECT_DOUBLE_EQ(f.fitness(settled, 10), 0.0);
}

TEST(TaskFitness, JumpIsMaximumRiseAboveSettledHeightNeverNegative) {
  TaskFitness f(task_of(proto::TaskKind::kJump), 0.01, 1, Eigen::Vector3d(0.0, 0.0, 0.5));
  f.after_physics_step({0.0, 0.0, 0.4});
  EXPECT_DOUBLE_EQ(f.fitness({0.0, 0.0, 0.4}, 1), 0.0);
  f.after_physics_step({3.0, 0.0, 1.25});
  f.after_physics_step({0.0, 0.0, 0.9});
  EXPECT_DOUBLE_EQ(f.fitness({0.0, 0.0, 0.5}, 3), 0.75);
}

TEST(TaskFitness, LightApproachAtConstantSpeedGivesThatSpeed) {
  proto::TaskSpec t = task_of(proto::TaskKind::kLight);
  t.light.start_distance_m = 10.0;
  t.light.height_m = 0.0;
  const double dt = 0.02, speed = 0.75;
  const Eigen::Vector3d start(0.0, 0.0, 0.0);
  TaskFitness f(t, dt, 42, start);
  ASSERT_TRUE(f.has_light());
  const Eigen::Vector3d light = f.light_position();
  EXPECT_NEAR(light.head<2>().norm(), 10.0, 1e-12);
  const Eigen::Vector3d dir = light.normalized();
  Eigen::Vector3d root = start;
  for (int i = 1; i <= 200; ++i) {
    EXPECT_FALSE(f.begin_control_step(i, root));
    root += dir * speed * dt;
    f.end_control_step(root);
  }
  EXPECT_NEAR(f.fitness(root, 200), speed, 1e-12);
}

TEST(TaskFitness, LightBearingIsAPureFunctionOfTheEnvSeed) {
  const proto::TaskSpec t = task_of(proto::TaskKind::kLight);
  const TaskFitness a(t, 0.01, 5, Eigen::Vector3d::Zero());
  const TaskFitness b(t, 0.01, 5, Eigen::Vector3d::Zero());
  const TaskFitness c(t, 0.01, 6, Eigen::Vector3d::Zero());
  EXPECT_EQ(a.light_position(), b.light_position());
  EXPECT_NE(a.light_position(), c.light_position());
}

TEST(TaskFitness, RelocationHappensEveryPeriodAndItsStepContributesZero) {
  proto::TaskSpec t = task_of(proto::TaskKind::kLight);
  t.light.start_distance_m = 4.0;
  t.light.relocation_period_s = 0.5;
  const double dt = 0.1;  // 5 control steps per period
  TaskFitness f(t, dt, 3, Eigen::Vector3d::Zero());
  Eigen::Vector3d root = Eigen::Vector3d::Zero();
  double expected_sum = 0.0;
  for (int i = 1; i <= 12; ++i) {
    const Eigen::Vector3d before_light = f.light_position();
    const bool moved = f.begin_control_step(i, root);
    EXPECT_EQ(moved, i == 6 || i == 11) << i;
    if (moved) {
      EXPECT_NE(f.light_position(), before_light);
      EXPECT_NEAR((f.light_position() - root).head<2>().norm(), 4.0, 1e-12);
    }
    const double d0 = (f.light_position() - root).norm();
    root += (f.light_position() - root).normalized() * 0.1;  // 0.1 m toward the light
    f.end_control_step(root);
    if (!moved) expected_sum += d0 - (f.light_position() - root).norm();
  }
  EXPECT_NEAR(expected_sum, 10 * 0.1, 1e-12);
  EXPECT_NEAR(f.fitness(root, 12), expected_sum / (12 * dt), 1e-12);
}

TEST(TaskFitness, NoControlStepsGiveZeroLightFitness) {
  TaskFitness f(task_of(proto::TaskKind::kLight), 0.01, 1, Eigen::Vector3d::Zero());
  EXPECT_EQ(f.fitness(Eigen::Vector3d::Zero(), 0), 0.0);
}

TEST(ValidateTask, NamesTheFieldAndValue) {
  EXPECT_TRUE(validate_task({}).is_ok());
  proto::TaskSpec t;
  t.eval_seconds = -1.0;
  Status s = validate_task(t);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("task.eval_seconds"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("-1"), std::string::npos) << s.message();
  t = {};
  t.settle.rest_speed = std::nan("");
  EXPECT_NE(validate_task(t).message().find("task.settle.rest_speed"), std::string::npos);
  t = {};
  t.kind = static_cast<proto::TaskKind>(9);
  EXPECT_NE(validate_task(t).message().find("task.kind"), std::string::npos);
  // Light fields are checked only for the light task.
  t = {};
  t.light.sensing_radius_m = 0.5;
  EXPECT_TRUE(validate_task(t).is_ok());
  t.kind = proto::TaskKind::kLight;
  EXPECT_NE(validate_task(t).message().find("task.light.sensing_radius_m"), std::string::npos);
}

}  // namespace
}  // namespace mg::worker
