// The runtime and the ground driver against an in-memory transport: the
// run's digest is the in-process digest whatever the number of workers,
// the order results come back in, or the workers lost on the way.
#include <gtest/gtest.h>

#include <functional>
#include <map>

#include "coordinator/scheduler/ground_driver.h"
#include "coordinator/scheduler/run_history.h"
#include "coordinator/scheduler/run_spec.h"
#include "coordinator/scheduler/runtime.h"
#include "coordinator/scheduler/runtime_evaluator.h"
#include "tests/unit/coordinator/scheduler/fake_transport.h"

namespace mg::coordinator {
namespace {

using testing::FakeTransport;
using testing::fake_eval;

RunSpec small_run() {
  RunSpec spec;
  spec.seed = 11;
  spec.population = 12;
  spec.tournaments = 30;
  return spec;
}

SchedulerSettings settings() {
  SchedulerSettings s;
  s.session = 5;
  s.limits.max_creatures = 4;
  return s;
}

// The same grounds, evaluated in this process, step by step.
Digest128 in_process_digest(const RunSpec& spec) {
  auto grounds = make_grounds(spec);
  EXPECT_TRUE(grounds.ok());
  RunHistory history(grounds->size());
  for (std::size_t i = 0; i < grounds->size(); ++i) {
    GroundRun& run = (*grounds)[i];
    while (!run.ground.finished()) {
      const RoundPlan plan = run.ground.plan();
      std::vector<proto::EvalResult> results;
      for (const EvalItem& item : plan.batch.items) results.push_back(fake_eval(item.genome, item.env_seed));
      auto out = run.ground.apply(plan, results);
      EXPECT_TRUE(out.ok());
      if (!out.ok()) break;
      history.on_step(i, run, plan, results, *out);
    }
    run.state = proto::GroundState::kFinished;
  }
  return history.run_digest(*grounds);
}

struct Distributed {
  Digest128 digest;
  SchedulerCounters counters;
  std::map<std::string, std::uint64_t> sent_to;
};

// Runs a hook after every applied step, then records the step.
class HookedHistory : public StepObserver {
 public:
  HookedHistory(RunHistory& history, std::function<void(int)> hook) : history_(history), hook_(std::move(hook)) {}
  void on_step(std::size_t index, const GroundRun& run, const RoundPlan& plan,
               std::span<const proto::EvalResult> results, const StepOutcome& outcome) override {
    history_.on_step(index, run, plan, results, outcome);
    if (hook_) hook_(steps_++);
  }

 private:
  RunHistory& history_;
  std::function<void(int)> hook_;
  int steps_ = 0;
};

// `hook(transport, step)` runs after every applied step.
Distributed distributed_digest(const RunSpec& spec, int workers, std::uint64_t order_seed,
                               const std::function<void(FakeTransport&, int)>& hook = {}) {
  FakeTransport transport(order_seed);
  for (int w = 0; w < workers; ++w) transport.add_worker("w" + std::to_string(w), 2);
  Runtime runtime(transport, settings());
  auto grounds = make_grounds(spec);
  EXPECT_TRUE(grounds.ok());
  RunHistory history(grounds->size());
  HookedHistory observer(history, [&](int step) {
    if (hook) hook(transport, step);
  });
  const Status s = run_grounds(runtime, *grounds, &observer, RunLimits{-1, 60.0});
  EXPECT_TRUE(s.is_ok()) << s.to_string();
  for (const GroundRun& run : *grounds) EXPECT_EQ(run.state, proto::GroundState::kFinished) << run.message;
  EXPECT_GT(transport.ground_statuses(), 0u);
  std::map<std::string, std::uint64_t> sent_to;
  for (const char* id : {"w0", "w1", "w2", "late1", "late2"}) sent_to[id] = transport.sent_to(id);
  return {history.run_digest(*grounds), runtime.scheduler().counters(), sent_to};
}

TEST(GroundDriver, DigestIsTheInProcessDigestForAnyWorkerCount) {
  const RunSpec spec = small_run();
  const Digest128 reference = in_process_digest(spec);
  for (int workers = 1; workers <= 3; ++workers) {
    const Distributed d = distributed_digest(spec, workers, 100 + static_cast<std::uint64_t>(workers));
    EXPECT_EQ(d.digest, reference) << workers << " workers";
    EXPECT_EQ(d.counters.rounds_failed, 0u);
  }
  RunSpec other = spec;
  other.seed = 12;
  EXPECT_NE(in_process_digest(other), reference);
}

TEST(GroundDriver, DigestSurvivesAWorkerKilledMidRun) {
  const RunSpec spec = small_run();
  bool killed = false;
  const Distributed d = distributed_digest(spec, 2, 7, [&](FakeTransport& t, int step) {
    if (!killed && step >= 3 && t.held("w0") > 0) {
      t.kill_worker("w0");  // with work in hand
      killed = true;
    }
  });
  EXPECT_TRUE(killed);
  EXPECT_EQ(d.digest, in_process_digest(spec));
  EXPECT_GE(d.counters.batches_reissued, 1u);
  EXPECT_EQ(d.counters.workers_lost, 1u);
}

TEST(GroundDriver, WorkersAddedMidRunGetWork) {
  const RunSpec spec = small_run();
  const Distributed d = distributed_digest(spec, 1, 8, [&](FakeTransport& t, int step) {
    if (step == 2) t.add_worker("late1", 2);
    if (step == 4) t.add_worker("late2", 2);
  });
  EXPECT_EQ(d.digest, in_process_digest(spec));
  EXPECT_EQ(d.counters.workers_seen, 3u);
  EXPECT_GT(d.sent_to.at("late1"), 0u);
  EXPECT_GT(d.sent_to.at("late2"), 0u);
}

TEST(GroundDriver, WaitsForAWorkerAndResumesWhereItStopped) {
  const RunSpec spec = small_run();
  FakeTransport transport(3);
  Runtime runtime(transport, settings());
  auto grounds = make_grounds(spec);
  ASSERT_TRUE(grounds.ok());
  RunHistory history(grounds->size());
  // No worker: nothing is sent and the run times out cleanly.
  const Status idle = run_grounds(runtime, *grounds, &history, RunLimits{-1, 0.2});
  EXPECT_FALSE(idle.is_ok());
  EXPECT_EQ(transport.sent(), 0u);
  EXPECT_EQ(runtime.scheduler().open_rounds(), 0u);  // the driver dropped its rounds
  transport.add_worker("w0", 2);
  const Status s = run_grounds(runtime, *grounds, &history, RunLimits{-1, 60.0});
  ASSERT_TRUE(s.is_ok()) << s.to_string();
  EXPECT_EQ(history.run_digest(*grounds), in_process_digest(spec));
}

TEST(RuntimeEvaluator, StepsAGroundToTheInProcessResult) {
  RunSpec spec = small_run();
  spec.tasks = {proto::TaskKind::kJump};
  FakeTransport transport(9);
  transport.add_worker("w0", 3);
  transport.add_worker("w1", 1);
  Runtime runtime(transport, settings());
  RuntimeEvaluator evaluator(runtime, "sync", RunLimits{-1, 60.0});
  auto grounds = make_grounds(spec);
  ASSERT_TRUE(grounds.ok());
  GroundRun& run = (*grounds)[0];
  RunHistory history(1);
  while (!run.ground.finished()) {
    const RoundPlan plan = run.ground.plan();
    auto results = evaluator.evaluate(plan.batch);
    ASSERT_TRUE(results.ok()) << results.status().to_string();
    auto out = run.ground.apply(plan, *results);
    ASSERT_TRUE(out.ok());
    history.on_step(0, run, plan, *results, *out);
  }
  run.state = proto::GroundState::kFinished;
  EXPECT_EQ(history.run_digest(*grounds), in_process_digest(spec));
}

}  // namespace
}  // namespace mg::coordinator
