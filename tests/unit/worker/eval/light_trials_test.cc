// Light trials (LightSpec::trials, evaluate.h): K placements at bearings
// offset + 2 pi k / K, each trial from the same settled start, the fitness
// their mean; a failing trial fails the evaluation; every trial's steps count.
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "tests/unit/worker/eval/test_genomes.h"
#include "worker/eval/evaluate.h"
#include "worker/eval/observer.h"

namespace mg::worker {
namespace {

using proto::EvalResult;
using proto::Failure;

constexpr std::uint64_t kSeed = 11;

proto::TaskSpec light_task(int trials) {
  proto::TaskSpec t;
  t.kind = proto::TaskKind::kLight;
  t.eval_seconds = 1.5;
  t.light.start_distance_m = 4.0;
  t.light.trials = trials;
  return t;
}

// Per trial: the settled root, the light at measurement start and the
// trial's own result.
struct TrialRecord {
  Eigen::Vector3d settled = Eigen::Vector3d::Zero();
  Eigen::Matrix3d settled_rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d light = Eigen::Vector3d::Zero();
  EvalResult result;
};

class TrialTrace : public EvalObserver {
 public:
  void on_trial_start(int trial, int trials) override {
    EXPECT_EQ(trial, static_cast<int>(records.size()));
    total = trials;
    records.emplace_back();
  }
  void on_measurement_start(const MeasurementStart& s, const World&) override {
    records.back().settled = s.settled_root_position;
    records.back().settled_rotation = s.settled_root_rotation;
    records.back().light = s.light_position;
  }
  void on_trial_end(int, const EvalResult& r) override { records.back().result = r; }
  void on_finish(const EvalResult& r, const World*) override { finished = r; }

  int total = 0;
  std::vector<TrialRecord> records;
  std::optional<EvalResult> finished;
};

double bearing_of(const TrialRecord& t) {
  const Eigen::Vector3d rel = t.light - t.settled;
  return std::atan2(rel.y(), rel.x());
}

// The difference b - a as an angle in [0, 2 pi).
double turn(double a, double b) {
  const double two_pi = 2.0 * std::numbers::pi;
  return std::fmod(std::fmod(b - a, two_pi) + two_pi, two_pi);
}

TEST(LightTrials, TrialZeroOfManyIsTheSingleTrialEvaluationBitForBit) {
  const EvalResult one = evaluate(testing::vision_walker(), light_task(1), {}, kSeed);
  ASSERT_TRUE(one.valid) << one.detail;
  const EvalResult first = evaluate_light_trial(testing::vision_walker(), light_task(3), {}, kSeed, 0);
  ASSERT_TRUE(first.valid) << first.detail;
  EXPECT_EQ(first.fitness, one.fitness);
  EXPECT_EQ(first.steps, one.steps);
  EXPECT_EQ(first.state_digest, one.state_digest);
  // With one trial, evaluate_light_trial(0) is evaluate().
  const EvalResult only = evaluate_light_trial(testing::vision_walker(), light_task(1), {}, kSeed, 0);
  EXPECT_EQ(only.fitness, one.fitness);
  EXPECT_EQ(only.state_digest, one.state_digest);
}

TEST(LightTrials, ThreeTrialsScoreTheMeanOverEvenlySpacedBearings) {
  TrialTrace trace;
  const EvalResult three = evaluate_observed(testing::vision_walker(), light_task(3), {}, kSeed, {}, trace);
  ASSERT_TRUE(three.valid) << three.detail;
  ASSERT_EQ(trace.total, 3);
  ASSERT_EQ(trace.records.size(), 3u);

  // Every trial starts from the same settled pose (settling re-run from
  // scratch is deterministic), the light at the start distance, the
  // bearings 2 pi / 3 apart starting at the single-trial bearing.
  TrialTrace single;
  const EvalResult one = evaluate_observed(testing::vision_walker(), light_task(1), {}, kSeed, {}, single);
  ASSERT_EQ(single.records.size(), 1u);
  EXPECT_EQ(trace.records[0].light, single.records[0].light);
  for (int k = 0; k < 3; ++k) {
    const TrialRecord& t = trace.records[static_cast<std::size_t>(k)];
    EXPECT_EQ(t.settled, trace.records[0].settled) << k;
    EXPECT_EQ(t.settled_rotation, trace.records[0].settled_rotation) << k;
    const Eigen::Vector3d rel = t.light - t.settled;
    EXPECT_NEAR(std::hypot(rel.x(), rel.y()), 4.0, 1e-12) << k;
    EXPECT_NEAR(turn(bearing_of(trace.records[0]), bearing_of(t)), 2.0 * std::numbers::pi * k / 3.0, 1e-9) << k;
  }

  // Each trial evaluated on its own gives the score the observer saw, and
  // the evaluation's fitness is their mean (summed in trial order).
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const EvalResult alone = evaluate_light_trial(testing::vision_walker(), light_task(3), {}, kSeed, k);
    ASSERT_TRUE(alone.valid) << alone.detail;
    EXPECT_EQ(alone.fitness, trace.records[static_cast<std::size_t>(k)].result.fitness) << k;
    EXPECT_EQ(alone.state_digest, trace.records[static_cast<std::size_t>(k)].result.state_digest) << k;
    sum += alone.fitness;
  }
  EXPECT_EQ(three.fitness, sum / 3.0);
  EXPECT_NE(three.fitness, one.fitness);
  ASSERT_TRUE(trace.finished.has_value());
  EXPECT_EQ(trace.finished->fitness, three.fitness);

  // Every trial's steps count; each trial settles the same way.
  EXPECT_EQ(three.steps, 3 * one.steps);
  EXPECT_EQ(three.settle_steps, 3 * one.settle_steps);
  EXPECT_NE(three.state_digest, one.state_digest);

  // Reproducible.
  const EvalResult again = evaluate(testing::vision_walker(), light_task(3), {}, kSeed);
  EXPECT_EQ(again.fitness, three.fitness);
  EXPECT_EQ(again.state_digest, three.state_digest);
  EXPECT_EQ(again.steps, three.steps);
}

// Throws trial 1's root far too fast after a few measured steps.
class KickTrialOne final : public TrialTrace {
 public:
  void before_physics_step(EvalPhase phase, World& w) override {
    if (records.size() == 2 && phase == EvalPhase::kMeasure && ++measured_ == 5) {
      w.set_body_velocity(0, {0.0, 4000.0, 0.0}, {0.0, 0.0, 0.0});
    }
  }

 private:
  int measured_ = 0;
};

TEST(LightTrials, AFailingTrialFailsTheEvaluationAndEndsIt) {
  KickTrialOne kick;
  const EvalResult r = evaluate_observed(testing::vision_walker(), light_task(3), {}, kSeed, {}, kick);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.fitness, 0.0);
  EXPECT_EQ(r.failure, Failure::kSpeedLimit);
  EXPECT_EQ(r.detail.rfind("light trial 1 of 3: ", 0), 0u) << r.detail;
  ASSERT_EQ(kick.records.size(), 2u);  // trial 2 never ran
  EXPECT_TRUE(kick.records[0].result.valid);
  EXPECT_FALSE(kick.records[1].result.valid);
  EXPECT_EQ(r.steps, kick.records[0].result.steps + kick.records[1].result.steps);
}

TEST(LightTrials, TrialCountsOutOfRangeAreInvalidSettings) {
  for (int trials : {0, 65, -1}) {
    const EvalResult r = evaluate(testing::vision_walker(), light_task(trials), {}, kSeed);
    EXPECT_FALSE(r.valid);
    EXPECT_EQ(r.failure, Failure::kInvalidSettings);
    EXPECT_EQ(r.detail, "task.light.trials: must lie in [1, 64], got " + std::to_string(trials));
    EXPECT_EQ(r.steps, 0);
  }
  const EvalResult past = evaluate_light_trial(testing::vision_walker(), light_task(3), {}, kSeed, 3);
  EXPECT_EQ(past.failure, Failure::kInvalidSettings);
  EXPECT_EQ(past.detail, "trial: must lie in [0, 2], got 3");
}

TEST(LightTrials, OtherTasksIgnoreTheTrialCount) {
  proto::TaskSpec walk = light_task(4);
  walk.kind = proto::TaskKind::kWalk;
  proto::TaskSpec plain = walk;
  plain.light.trials = 1;
  const EvalResult a = evaluate(testing::walker(), walk, {}, kSeed);
  const EvalResult b = evaluate(testing::walker(), plain, {}, kSeed);
  ASSERT_TRUE(a.valid) << a.detail;
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.state_digest, b.state_digest);
}

}  // namespace
}  // namespace mg::worker
