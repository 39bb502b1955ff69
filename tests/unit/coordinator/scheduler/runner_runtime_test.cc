// The experiment runner on the runtime (RuntimeBackend over an in-memory
// transport with fake workers): the database digest equals the digest of
// the same topology run in this process, whatever the number of workers,
// the order results come back in, a worker killed with work in hand, or
// workers that join mid-run.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <string>

#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/scheduler/runtime.h"
#include "coordinator/scheduler/runtime_backend.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "tests/unit/coordinator/scheduler/fake_transport.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"

namespace mg::coordinator {
namespace {

using testing::FakeTransport;

// tests/data/two_tier.toml with a jumping ground beside the walking
// replicas: two walking replicas promote into a pool, a Tier-2 light ground
// starts from it.
std::string topology_text() {
  return mg::testing::fill_test_data(
      "two_tier.toml", {{"name", "runtime"},
                        {"seed", "77"},
                        {"walk", "replicas = 2\npopulation = 9\ntournaments = 12\neval_seconds = 1"},
                        {"more_grounds", "\n[[grounds]]\nname = \"jump\"\ntier = 1\ntask = \"jump\"\npopulation = 9\n"
                                         "tournaments = 9\neval_seconds = 1\n"},
                        {"vision", "\"svd\", \"sva\""},
                        {"follow", "population = 9\ntournaments = 9\neval_seconds = 1"},
                        {"light", "start_distance = 5.0, sensing_radius = 10.0"}});
}

class FakeEvaluator : public Evaluator {
 public:
  Result<std::vector<proto::EvalResult>> evaluate(const EvalBatch& batch) override {
    std::vector<proto::EvalResult> out;
    for (const EvalItem& item : batch.items) out.push_back(testing::fake_eval(item.genome, item.env_seed));
    return out;
  }
};

Topology topology() {
  auto t = parse_topology(topology_text(), "runtime.toml");
  EXPECT_TRUE(t.ok()) << t.status().message();
  return std::move(t).value();
}

std::unique_ptr<Store> open_store(const std::string& path) {
  auto s = Store::open(path, Store::Mode::kReadWrite, Store::Sync::kNormal);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? std::move(s).value() : nullptr;
}

std::string digest_of(Store& store, std::int64_t id) {
  auto d = store.experiment_digest(id);
  EXPECT_TRUE(d.ok()) << d.status().message();
  return d.ok() ? d->hex() : "";
}

std::string in_process_digest() {
  mg::testing::TestDir dir;
  auto store = open_store(dir.file("ref.db"));
  FakeEvaluator eval;
  InProcessBackend backend(eval, "local");
  Runner runner(*store, backend);
  auto id = runner.submit(topology());
  EXPECT_TRUE(id.ok());
  EXPECT_TRUE(runner.run().is_ok());
  return digest_of(*store, *id);
}

struct Outcome {
  std::string digest;
  SchedulerCounters counters;
  std::map<std::string, std::uint64_t> sent_to;
};

// `hook(transport, steps)` runs after every committed step.
Outcome distributed(int workers, std::uint64_t order_seed,
                    const std::function<void(FakeTransport&, int)>& hook = {}) {
  mg::testing::TestDir dir;
  auto store = open_store(dir.file("d.db"));
  FakeTransport transport(order_seed);
  for (int w = 0; w < workers; ++w) transport.add_worker("w" + std::to_string(w), 2);
  SchedulerSettings settings;
  settings.session = 9;
  settings.limits.max_creatures = 4;
  Runtime runtime(transport, settings);
  RuntimeBackend backend(runtime);
  int steps = 0;
  RunnerOptions options;
  // Commits in step with the runner, so `hook` sees the runtime at the
  // step it is called for (the fake transport answers at once).
  options.commit_queue = 0;
  options.on_event = [&](const RunnerEvent& e) {
    if (e.kind == RunnerEvent::Kind::kStepCommitted && hook) hook(transport, ++steps);
  };
  Runner runner(*store, backend, options);
  auto id = runner.submit(topology());
  EXPECT_TRUE(id.ok());
  const Status s = runner.run();
  EXPECT_TRUE(s.is_ok()) << s.to_string();
  auto e = store->experiment(*id);
  EXPECT_TRUE(e.ok());
  EXPECT_EQ(e->status, ExperimentStage::kFinished) << e->error;
  std::map<std::string, std::uint64_t> sent_to;
  for (const char* w : {"w0", "w1", "w2", "late1", "late2"}) sent_to[w] = transport.sent_to(w);
  return {digest_of(*store, *id), runtime.scheduler().counters(), sent_to};
}

TEST(RunnerOnRuntime, DatabaseDigestIsTheInProcessDigestForAnyWorkerCount) {
  const std::string reference = in_process_digest();
  ASSERT_FALSE(reference.empty());
  for (int workers = 1; workers <= 3; ++workers) {
    const Outcome o = distributed(workers, 40 + static_cast<std::uint64_t>(workers));
    EXPECT_EQ(o.digest, reference) << workers << " workers";
    EXPECT_EQ(o.counters.rounds_failed, 0u);
    for (int w = 0; w < workers; ++w) EXPECT_GT(o.sent_to.at("w" + std::to_string(w)), 0u);
  }
}

TEST(RunnerOnRuntime, AWorkerKilledWithWorkInHandChangesNothing) {
  bool killed = false;
  const Outcome o = distributed(2, 7, [&](FakeTransport& t, int step) {
    if (!killed && step >= 3 && t.held("w0") > 0) {
      t.kill_worker("w0");
      killed = true;
    }
  });
  EXPECT_TRUE(killed);
  EXPECT_EQ(o.digest, in_process_digest());
  EXPECT_GE(o.counters.batches_reissued, 1u);
  EXPECT_EQ(o.counters.workers_lost, 1u);
}

TEST(RunnerOnRuntime, WorkersAddedMidRunGetWork) {
  const Outcome o = distributed(1, 8, [&](FakeTransport& t, int step) {
    if (step == 2) t.add_worker("late1", 2);
    if (step == 5) t.add_worker("late2", 2);
  });
  EXPECT_EQ(o.digest, in_process_digest());
  EXPECT_EQ(o.counters.workers_seen, 3u);
  EXPECT_GT(o.sent_to.at("late1"), 0u);
  EXPECT_GT(o.sent_to.at("late2"), 0u);
}

}  // namespace
}  // namespace mg::coordinator
