// StepWriter: order, group commit, failure and backpressure.
#include "coordinator/experiment/step_writer.h"

#include <atomic>
#include <chrono>
#include <future>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coordinator/evolution/ground.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::coordinator {
namespace {

using namespace std::chrono_literals;

constexpr double kDeadline = 60.0;  // seconds; only a fault reaches it

constexpr const char* kTopology = R"(
[experiment]
name = "writer"
seed = 5

[[grounds]]
name = "walk"
tier = 1
task = "walk"
population = 9
tournaments = 60
eval_seconds = 1
)";

// A database with one started ground, and the records of its next steps
// (applied in memory, not yet committed).
struct Rig {
  mg::testing::TestDir dir;
  std::string path = dir.file("w.db");
  std::unique_ptr<Store> store;
  std::int64_t experiment = 0;
  std::int64_t ground_id = 0;
  std::optional<Ground> ground;
  std::int64_t applied = 0;

  Rig() {
    auto s = Store::open(path, Store::Mode::kReadWrite, Store::Sync::kNormal);
    EXPECT_TRUE(s.ok()) << s.status().message();
    store = std::move(s).value();
    auto topo = parse_topology(kTopology, "writer.toml");
    EXPECT_TRUE(topo.ok()) << topo.status().message();
    experiment = *store->create_experiment(*topo);
    ground_id = store->grounds(experiment)->front().id;
    auto g = Ground::create(instance_spec(*topo, expand_instances(*topo).front()));
    EXPECT_TRUE(g.ok());
    ground.emplace(std::move(g).value());
    EXPECT_TRUE(store->start_ground({ground_id, &ground->state(), std::nullopt, ground->encoded_population()}).is_ok());
  }

  StepRecord next() {
    testing::FakeEvaluator eval;
    RoundPlan plan = ground->plan();
    auto results = eval.evaluate(plan.batch);
    EXPECT_TRUE(results.ok());
    auto out = ground->apply(plan, *results);
    EXPECT_TRUE(out.ok());
    auto r = step_record(ground_id, ++applied, *ground, std::move(plan), std::move(results).value(),
                         std::move(out).value());
    EXPECT_TRUE(r.ok()) << r.status().message();
    return std::move(r).value();
  }

  std::int64_t rounds() { return *store->count_rows("rounds"); }
};

TEST(StepWriter, CommitsInOrderAndGroupsTheStepsThatWait) {
  // Reference: every step in a transaction of its own.
  std::string reference;
  {
    Rig rig;
    StepWriter sync(*rig.store, 0);
    for (int i = 0; i < 8; ++i) ASSERT_TRUE(sync.push(rig.next()).is_ok());
    EXPECT_EQ(sync.committed(), 8u);
    reference = rig.store->experiment_digest(rig.experiment)->hex();
  }
  Rig rig;
  int transactions = 0;
  mg::testing::Gate all_pushed;
  // The first transaction is held until every step is pushed: the other
  // seven wait behind it and go in one group.
  rig.store->set_commit_hook([&](std::string_view) {
    if (transactions++ == 0) {
      EXPECT_TRUE(all_pushed.wait(kDeadline));
    }
  });
  {
    StepWriter writer(*rig.store, 32, 16);
    for (int i = 0; i < 8; ++i) ASSERT_TRUE(writer.push(rig.next()).is_ok());
    EXPECT_EQ(writer.pushed(), 8u);
    all_pushed.open();
    ASSERT_TRUE(writer.drain().is_ok());
    EXPECT_EQ(writer.committed(), 8u);
  }
  rig.store->set_commit_hook({});
  EXPECT_EQ(rig.rounds(), 8);
  EXPECT_LE(transactions, 2);
  EXPECT_EQ(rig.store->experiment_digest(rig.experiment)->hex(), reference);
  // The state row written by a group is that of its ground's last step.
  auto stored = rig.store->ground_state(rig.ground_id);
  ASSERT_TRUE(stored.ok() && stored->has_value());
  EXPECT_EQ((*stored)->step, 8);
  EXPECT_TRUE((*stored)->state == rig.ground->state());
}

TEST(StepWriter, TheDestructorCommitsWhatIsQueued) {
  Rig rig;
  {
    StepWriter writer(*rig.store);
    for (int i = 0; i < 5; ++i) ASSERT_TRUE(writer.push(rig.next()).is_ok());
  }
  EXPECT_EQ(rig.rounds(), 5);
}

TEST(StepWriter, AFailedCommitDropsItsStepAndTheFollowingOnesAndIsReportedOnce) {
  Rig rig;
  StepWriter writer(*rig.store);
  ASSERT_TRUE(writer.push(rig.next()).is_ok());
  ASSERT_TRUE(writer.drain().is_ok());
  StepRecord bad = rig.next();
  bad.step = 7;  // does not follow step 1
  ASSERT_TRUE(writer.push(std::move(bad)).is_ok());
  const Status late = writer.push(rig.next());  // may be queued behind it, or refused with its error
  const Status s = late.is_ok() ? writer.drain() : late;
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(s.message().find("step 7 does not follow"), std::string::npos) << s.message();
  EXPECT_EQ(writer.dropped_from(), 1u);
  EXPECT_EQ(rig.rounds(), 1);  // only the step before the failure
  EXPECT_TRUE(writer.drain().is_ok());  // reported once
  EXPECT_EQ(writer.committed(), writer.pushed());
}

TEST(StepWriter, WithoutAThreadPushCommitsBeforeItReturns) {
  Rig rig;
  StepWriter writer(*rig.store, 0);
  ASSERT_TRUE(writer.push(rig.next()).is_ok());
  EXPECT_EQ(rig.rounds(), 1);
  StepRecord bad = rig.next();
  bad.step = 9;
  const Status s = writer.push(std::move(bad));
  EXPECT_FALSE(s.is_ok());
  EXPECT_EQ(writer.dropped_from(), 1u);
  EXPECT_EQ(rig.rounds(), 1);
}

TEST(StepWriter, PushBlocksWhileTheQueueIsFull) {
  Rig rig;
  mg::testing::Gate entered;
  mg::testing::Gate release;
  rig.store->set_commit_hook([&](std::string_view) {
    entered.open();
    EXPECT_TRUE(release.wait(kDeadline));
  });
  StepWriter writer(*rig.store, 2, 16);
  ASSERT_TRUE(writer.push(rig.next()).is_ok());
  ASSERT_TRUE(entered.wait(kDeadline));  // the writer holds step 1 alone, inside its transaction
  ASSERT_TRUE(writer.push(rig.next()).is_ok());
  ASSERT_TRUE(writer.push(rig.next()).is_ok());  // the queue (2) is full now
  StepRecord fourth = rig.next();
  std::atomic<pid_t> pusher{0};
  auto blocked = std::async(std::launch::async, [&] {
    pusher = mg::testing::current_thread_id();
    return writer.push(std::move(fourth));
  });
  // The fourth push goes to sleep (on the full queue) instead of returning.
  ASSERT_TRUE(mg::testing::wait_for(
      [&] {
        return blocked.wait_for(0ms) == std::future_status::ready ||
               (pusher != 0 && mg::testing::thread_is_blocked(pusher));
      },
      kDeadline));
  EXPECT_NE(blocked.wait_for(0ms), std::future_status::ready) << "push() returned while the queue was full";
  release.open();
  ASSERT_TRUE(blocked.get().is_ok());
  ASSERT_TRUE(writer.drain().is_ok());
  rig.store->set_commit_hook({});
  EXPECT_EQ(rig.rounds(), 4);
}

}  // namespace
}  // namespace mg::coordinator
