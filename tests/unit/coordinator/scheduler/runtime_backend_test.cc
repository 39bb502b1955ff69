// The experiment runner's backend over the runtime: steps in, results in
// plan order out, any number of steps at once, discard, flow control.
#include <gtest/gtest.h>

#include <chrono>
#include <map>

#include "coordinator/evolution/ground.h"
#include "coordinator/scheduler/runtime_backend.h"
#include "coordinator/scheduler/runtime_evaluator.h"
#include "tests/unit/coordinator/scheduler/fake_transport.h"

namespace mg::coordinator {
namespace {

using testing::FakeTransport;
using testing::fake_eval;

SchedulerSettings settings() {
  SchedulerSettings s;
  s.session = 3;
  s.limits.max_creatures = 3;
  return s;
}

GroundSpec ground_spec(std::uint64_t ground, proto::TaskKind task) {
  GroundSpec g;
  g.experiment_seed = 11;
  g.ground = ground;
  g.population = 12;
  g.tournaments = 30;
  g.task.kind = task;
  g.task.eval_seconds = 1.0;
  return g;
}

// The census plans of three grounds (12 creatures each).
std::vector<RoundPlan> first_plans() {
  std::vector<RoundPlan> plans;
  const proto::TaskKind tasks[] = {proto::TaskKind::kWalk, proto::TaskKind::kJump, proto::TaskKind::kWalk};
  for (std::uint64_t i = 0; i < 3; ++i) {
    auto g = Ground::create(ground_spec(i, tasks[i]));
    EXPECT_TRUE(g.ok());
    plans.push_back(g->plan());
  }
  return plans;
}

std::vector<BatchDone> collect_all(RuntimeBackend& backend, std::size_t n) {
  std::vector<BatchDone> all;
  for (int i = 0; i < 1000 && all.size() < n; ++i) {
    auto done = backend.collect(std::chrono::milliseconds(10));
    EXPECT_TRUE(done.ok());
    if (!done.ok()) break;
    for (BatchDone& d : *done) all.push_back(std::move(d));
  }
  return all;
}

TEST(RuntimeBackend, ReturnsEveryStepOnceWithResultsInPlanOrder) {
  FakeTransport transport(4);
  transport.add_worker("w0", 2);
  transport.add_worker("w1", 2);
  Runtime runtime(transport, settings());
  RuntimeBackend backend(runtime);
  std::vector<RoundPlan> plans = first_plans();
  const std::vector<RoundPlan> sent = plans;  // submit() may take the genome bytes
  for (std::size_t k = 0; k < plans.size(); ++k) ASSERT_TRUE(backend.submit(100 + k, plans[k]).is_ok());
  const std::vector<BatchDone> done = collect_all(backend, plans.size());
  ASSERT_EQ(done.size(), plans.size());
  std::map<std::uint64_t, const BatchDone*> by_key;
  for (const BatchDone& d : done) by_key[d.key] = &d;
  ASSERT_EQ(by_key.size(), plans.size());
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const BatchDone& d = *by_key.at(100 + k);
    ASSERT_TRUE(d.results.ok()) << d.results.status().to_string();
    ASSERT_EQ(d.results->size(), sent[k].batch.items.size());
    for (std::size_t i = 0; i < sent[k].batch.items.size(); ++i) {
      const EvalItem& item = sent[k].batch.items[i];
      EXPECT_EQ((*d.results)[i].state_digest, fake_eval(item.genome, item.env_seed).state_digest);
    }
    EXPECT_FALSE(d.workers.empty());
  }
  EXPECT_EQ(backend.in_flight(), 0u);
}

TEST(RuntimeBackend, ADiscardedStepIsNeverReturned) {
  FakeTransport transport(5);
  transport.add_worker("w0", 1);
  Runtime runtime(transport, settings());
  RuntimeBackend backend(runtime);
  std::vector<RoundPlan> plans = first_plans();
  ASSERT_TRUE(backend.submit(1, plans[0]).is_ok());
  ASSERT_TRUE(backend.submit(2, plans[1]).is_ok());
  backend.discard(1);
  const std::vector<BatchDone> done = collect_all(backend, 1);
  ASSERT_EQ(done.size(), 1u);
  EXPECT_EQ(done[0].key, 2u);
  // Nothing of the discarded step is left to come back.
  EXPECT_EQ(backend.in_flight(), 0u);
  auto more = backend.collect(std::chrono::milliseconds(0));
  ASSERT_TRUE(more.ok());
  EXPECT_TRUE(more->empty());
}

TEST(RuntimeBackend, TakesStepsWhileFewBatchesWait) {
  FakeTransport transport(6);
  Runtime runtime(transport, settings());
  RuntimeBackendSettings s;
  s.min_queued_batches = 5;
  RuntimeBackend backend(runtime, s);
  EXPECT_EQ(backend.free_slots(), 5u);  // no worker yet: the minimum
  std::vector<RoundPlan> plans = first_plans();  // census passes of 12 creatures: 4 batches each
  ASSERT_TRUE(backend.submit(1, plans[0]).is_ok());
  EXPECT_EQ(backend.free_slots(), 1u);
  ASSERT_TRUE(backend.submit(2, plans[1]).is_ok());
  EXPECT_EQ(backend.free_slots(), 0u);
  // Workers raise the target to twice their capacity.
  transport.add_worker("w0", 4);
  ASSERT_TRUE(runtime.turn(0.0).is_ok());  // the worker joins and takes 4 batches
  EXPECT_EQ(runtime.scheduler().queued_batches(), 4u);
  EXPECT_EQ(backend.free_slots(), 4u);
}

TEST(RuntimeEvaluator, StepsAGroundToTheInProcessResult) {
  FakeTransport transport(9);
  transport.add_worker("w0", 3);
  transport.add_worker("w1", 1);
  Runtime runtime(transport, settings());
  RuntimeEvaluator evaluator(runtime, "sync", RunLimits{-1, 60.0});
  auto distributed = Ground::create(ground_spec(0, proto::TaskKind::kJump));
  auto local = Ground::create(ground_spec(0, proto::TaskKind::kJump));
  ASSERT_TRUE(distributed.ok() && local.ok());
  while (!local->finished()) {
    const RoundPlan plan = local->plan();
    std::vector<proto::EvalResult> results;
    for (const EvalItem& item : plan.batch.items) results.push_back(fake_eval(item.genome, item.env_seed));
    ASSERT_TRUE(local->apply(plan, results).ok());
  }
  int steps = 0;
  while (!distributed->finished()) {
    auto out = distributed->step(evaluator);
    ASSERT_TRUE(out.ok()) << out.status().to_string();
    ++steps;
  }
  EXPECT_GT(steps, 5);
  EXPECT_EQ(distributed->state(), local->state());
  EXPECT_EQ(population_digest(distributed->state()), population_digest(local->state()));
}

TEST(RuntimeEvaluator, GivesUpWhenNoWorkerComes) {
  FakeTransport transport(10);
  Runtime runtime(transport, settings());
  RuntimeEvaluator evaluator(runtime, "sync", RunLimits{-1, 0.2});
  auto g = Ground::create(ground_spec(0, proto::TaskKind::kWalk));
  ASSERT_TRUE(g.ok());
  const GaState before = g->state();
  auto out = g->step(evaluator);
  EXPECT_FALSE(out.ok());
  EXPECT_EQ(g->state(), before);  // the GA is unchanged
  EXPECT_EQ(runtime.scheduler().open_rounds(), 0u);
}

}  // namespace
}  // namespace mg::coordinator
