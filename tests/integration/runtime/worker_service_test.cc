// The worker service against an in-memory transport, with real forked
// evaluator processes running a fake evaluation: batch order, malformed
// batches, a dying evaluator process, the benchmark stand-in mode, and the
// drain on stop.
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <deque>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "worker/service/process_pool.h"
#include "worker/service/service.h"
#include "worker/service/stand_in.h"

namespace mg::worker {
namespace {

// Fitness = first genome byte; genome {0xDE, 0xAD} makes the process exit.
proto::EvalResult fake_eval(const EvalJob& job) {
  if (job.genome.size() == 2 && job.genome[0] == 0xDE && job.genome[1] == 0xAD) _exit(9);
  proto::EvalResult r;
  r.valid = !job.genome.empty();
  r.fitness = job.genome.empty() ? 0.0 : static_cast<double>(job.genome[0]) + static_cast<double>(job.env_seed);
  r.steps = 10;
  return r;
}

class FakeWorkerTransport : public WorkerTransport {
 public:
  FakeWorkerTransport() : notify_(eventfd(0, EFD_NONBLOCK)), stop_(eventfd(0, EFD_NONBLOCK)) {}
  ~FakeWorkerTransport() override {
    close(notify_);
    close(stop_);
  }
  int notify_fd() const override { return notify_; }
  int stop_fd() const { return stop_; }
  void request_stop() const {
    const std::uint64_t one = 1;
    (void)!write(stop_, &one, sizeof one);
  }
  void queue(IncomingBatch b) {
    incoming_.push_back(std::move(b));
    const std::uint64_t one = 1;
    (void)!write(notify_, &one, sizeof one);
  }
  Status take_batches(std::vector<IncomingBatch>& out) override {
    std::uint64_t n = 0;
    (void)!read(notify_, &n, sizeof n);
    for (auto& b : incoming_) out.push_back(std::move(b));
    incoming_.clear();
    return Status::ok();
  }
  Status publish_status(const proto::WorkerStatus& s) override {
    statuses.push_back(s);
    if (on_status) on_status(*this);
    return Status::ok();
  }
  Status publish_result(const proto::BatchResult& r) override {
    results.push_back(r);
    if (on_result) on_result(*this);
    return Status::ok();
  }
  Status withdraw_status(const proto::WorkerStatus&) override {
    withdrawn = true;
    return Status::ok();
  }

  std::vector<proto::WorkerStatus> statuses;
  std::vector<proto::BatchResult> results;
  bool withdrawn = false;
  std::function<void(FakeWorkerTransport&)> on_result;
  std::function<void(FakeWorkerTransport&)> on_status;

 private:
  int notify_;
  int stop_;
  std::deque<IncomingBatch> incoming_;
};

WorkerSettings settings(bool stand_in = false) {
  WorkerSettings s;
  s.worker_id = "w-test";
  s.name = "w";
  s.host = "h";
  s.version = "test";
  s.stand_in = stand_in;
  return s;
}

// A batch of `n` creatures in tournaments of 3; creature i has genome {i + 1}.
proto::BatchAssignment batch(std::uint64_t id, int n, bool stand_in = false) {
  proto::BatchAssignment b;
  b.worker_id = "w-test";
  b.session = 7;
  b.batch_id = id;
  b.attempt = 1;
  b.stand_in = stand_in;
  for (int i = 0; i < n; ++i) {
    if (i % 3 == 0) b.tournaments.push_back({i / 3, 100u + static_cast<unsigned>(i / 3), {}});
    b.tournaments.back().creatures.push_back({static_cast<std::uint32_t>(10 + i), {static_cast<std::uint8_t>(i + 1)}});
  }
  return b;
}

// Stop once `n` results are published.
std::function<void(FakeWorkerTransport&)> stop_after(std::size_t n) {
  return [n](FakeWorkerTransport& t) {
    if (t.results.size() == n) t.request_stop();
  };
}

TEST(WorkerService, EvaluatesOverItsProcessesAndAnswersInBatchOrder) {
  auto pool = ProcessPool::start(3, fake_eval);
  ASSERT_TRUE(pool.ok()) << pool.status().to_string();
  FakeWorkerTransport t;
  t.queue({batch(1, 7), Status::ok()});
  t.queue({batch(2, 5), Status::ok()});
  t.on_result = stop_after(2);
  WorkerService service(t, pool->get(), settings());
  ASSERT_TRUE(service.run(t.stop_fd()).is_ok());
  ASSERT_EQ(t.results.size(), 2u);
  for (const proto::BatchResult& r : t.results) {
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.worker_id, "w-test");
    EXPECT_EQ(r.session, 7u);
    const proto::BatchAssignment b = batch(r.batch_id, r.batch_id == 1 ? 7 : 5);
    ASSERT_EQ(r.creatures.size(), proto::creature_count(b));
    std::size_t k = 0;
    for (const auto& tour : b.tournaments) {
      for (const auto& c : tour.creatures) {
        EXPECT_EQ(r.creatures[k].item, c.item);
        EXPECT_EQ(r.creatures[k].result.fitness, static_cast<double>(c.genome[0] + tour.env_seed));
        ++k;
      }
    }
  }
  EXPECT_TRUE(t.withdrawn);
  EXPECT_EQ(t.statuses.front().capacity, 4u);  // processes + 1
  EXPECT_EQ(t.statuses.front().processes, 3u);
  EXPECT_EQ(t.statuses.back().state, proto::WorkerState::kDraining);
  EXPECT_EQ(service.counters().creatures_done, 12u);
}

TEST(WorkerService, AnswersAMalformedOrMisdirectedBatchWithAnErrorAndGoesOn) {
  auto pool = ProcessPool::start(1, fake_eval);
  ASSERT_TRUE(pool.ok());
  FakeWorkerTransport t;
  proto::BatchAssignment header = batch(1, 0);
  t.queue({header, Status::corruption("task.kind: unknown task 9")});
  proto::BatchAssignment elsewhere = batch(2, 3);
  elsewhere.worker_id = "someone-else";
  t.queue({elsewhere, Status::ok()});
  t.queue({batch(3, 3, /*stand_in=*/true), Status::ok()});
  t.queue({batch(5, 0), Status::corruption("task.kind: unknown task 7")});
  proto::BatchAssignment newer = batch(6, 0);
  newer.protocol = proto::kRuntimeProtocol + 1;
  t.queue({newer, Status::invalid_argument("protocol: version 99")});
  t.queue({batch(7, 0), Status::over_budget("tournaments: more than 4096 creatures in one batch")});
  t.queue({batch(4, 3), Status::ok()});
  t.on_result = stop_after(7);
  WorkerSettings s = settings();
  std::vector<std::string> lines;
  s.log = [&lines](const std::string& line) { lines.push_back(line); };
  WorkerService service(t, pool->get(), s);
  ASSERT_TRUE(service.run(t.stop_fd()).is_ok());
  ASSERT_EQ(t.results.size(), 7u);
  EXPECT_FALSE(t.results[0].ok);
  EXPECT_NE(t.results[0].error.find("task.kind"), std::string::npos);
  EXPECT_FALSE(t.results[1].ok);
  EXPECT_NE(t.results[1].error.find("someone-else"), std::string::npos);
  EXPECT_FALSE(t.results[2].ok);
  EXPECT_NE(t.results[2].error.find("stand_in"), std::string::npos);
  for (int i = 3; i < 6; ++i) EXPECT_FALSE(t.results[static_cast<std::size_t>(i)].ok) << i;
  EXPECT_TRUE(t.results[6].ok);
  EXPECT_EQ(service.counters().batches_rejected, 6u);

  using proto::Incoming;
  using proto::Refusal;
  const proto::RejectionLedger& r = service.rejections();
  EXPECT_EQ(r.count(Incoming::kBatch, Refusal::kMalformed), 2u);
  EXPECT_EQ(r.count(Incoming::kBatch, Refusal::kWrongWorker), 1u);
  EXPECT_EQ(r.count(Incoming::kBatch, Refusal::kModeMismatch), 1u);
  EXPECT_EQ(r.count(Incoming::kBatch, Refusal::kProtocol), 1u);
  EXPECT_EQ(r.count(Incoming::kBatch, Refusal::kOversized), 1u);
  // Logged once per kind: the second malformed batch is only counted.
  const auto logged = [&lines](const std::string& what) {
    return std::count_if(lines.begin(), lines.end(),
                         [&](const std::string& l) { return l.find("rejected batch (" + what + ")") != std::string::npos; });
  };
  EXPECT_EQ(logged("malformed"), 1);
  EXPECT_EQ(logged("wrong_worker"), 1);
  EXPECT_EQ(logged("protocol"), 1);
  for (const std::string& l : lines) EXPECT_EQ(l.find("unknown task 7"), std::string::npos) << l;
}

TEST(WorkerService, ADyingEvaluatorFailsItsBatchAndTheOthersCarryOn) {
  auto pool = ProcessPool::start(2, fake_eval);
  ASSERT_TRUE(pool.ok());
  FakeWorkerTransport t;
  proto::BatchAssignment deadly = batch(1, 3);
  deadly.tournaments[0].creatures[1].genome = {0xDE, 0xAD};
  t.queue({deadly, Status::ok()});
  t.queue({batch(2, 4), Status::ok()});
  t.on_result = stop_after(2);
  WorkerService service(t, pool->get(), settings());
  ASSERT_TRUE(service.run(t.stop_fd()).is_ok());
  ASSERT_EQ(t.results.size(), 2u);
  const proto::BatchResult& failed = t.results[0].batch_id == 1 ? t.results[0] : t.results[1];
  const proto::BatchResult& good = t.results[0].batch_id == 1 ? t.results[1] : t.results[0];
  EXPECT_FALSE(failed.ok);
  EXPECT_NE(failed.error.find("exited with status 9"), std::string::npos) << failed.error;
  EXPECT_NE(failed.error.find("item 11"), std::string::npos) << failed.error;
  EXPECT_TRUE(good.ok) << good.error;
  EXPECT_EQ((*pool)->alive(), 1);
  EXPECT_EQ(service.counters().batches_failed, 1u);
}

TEST(WorkerService, FailsWhenEveryEvaluatorHasDied) {
  auto pool = ProcessPool::start(1, fake_eval);
  ASSERT_TRUE(pool.ok());
  FakeWorkerTransport t;
  proto::BatchAssignment deadly = batch(1, 1);
  deadly.tournaments[0].creatures[0].genome = {0xDE, 0xAD};
  t.queue({deadly, Status::ok()});
  WorkerService service(t, pool->get(), settings());
  const Status s = service.run(t.stop_fd());
  EXPECT_FALSE(s.is_ok());
  ASSERT_EQ(t.results.size(), 1u);  // the batch was still answered
  EXPECT_FALSE(t.results[0].ok);
  EXPECT_TRUE(t.withdrawn);
}

TEST(WorkerService, ABatchArrivingWithTheStopRequestIsDropped) {
  auto pool = ProcessPool::start(1, fake_eval);
  ASSERT_TRUE(pool.ok());
  FakeWorkerTransport t;
  t.queue({batch(1, 6), Status::ok()});
  t.request_stop();  // before the loop even starts
  WorkerService service(t, pool->get(), settings());
  ASSERT_TRUE(service.run(t.stop_fd()).is_ok());
  EXPECT_TRUE(t.results.empty());  // unstarted: the coordinator re-issues it
  EXPECT_EQ(service.counters().batches_dropped, 1u);
  EXPECT_TRUE(t.withdrawn);
}

TEST(WorkerService, FinishesTheBatchInHandWhenStopped) {
  auto pool = ProcessPool::start(1, fake_eval);
  ASSERT_TRUE(pool.ok());
  FakeWorkerTransport t;
  t.queue({batch(1, 6), Status::ok()});
  // Stop as soon as a status shows the batch in hand; a batch that comes
  // in while draining is dropped.
  t.on_status = [](FakeWorkerTransport& tr) {
    const proto::WorkerStatus& s = tr.statuses.back();
    if (s.state == proto::WorkerState::kServing && !s.in_hand.empty()) {
      tr.request_stop();
      tr.queue({batch(9, 3), Status::ok()});
    }
  };
  WorkerService service(t, pool->get(), settings());
  ASSERT_TRUE(service.run(t.stop_fd()).is_ok());
  ASSERT_EQ(t.results.size(), 1u);
  EXPECT_EQ(t.results[0].batch_id, 1u);
  EXPECT_TRUE(t.results[0].ok);
  EXPECT_EQ(t.results[0].creatures.size(), 6u);
  EXPECT_EQ(service.counters().batches_dropped, 1u);
  EXPECT_TRUE(t.withdrawn);
}

TEST(WorkerService, StandInModeAnswersAtOnceWithoutProcesses) {
  FakeWorkerTransport t;
  t.queue({batch(1, 4, true), Status::ok()});
  t.on_result = stop_after(1);
  WorkerService service(t, nullptr, settings(true));
  ASSERT_TRUE(service.run(t.stop_fd()).is_ok());
  ASSERT_EQ(t.results.size(), 1u);
  ASSERT_TRUE(t.results[0].ok);
  EXPECT_TRUE(t.results[0].stand_in);
  EXPECT_TRUE(t.statuses.front().stand_in);
  const proto::BatchAssignment b = batch(1, 4, true);
  EXPECT_EQ(t.results[0].creatures[0].result.fitness,
            stand_in_result(b.tournaments[0].creatures[0].genome, b.tournaments[0].env_seed).fitness);
  EXPECT_EQ(t.results[0].creatures[0].result.detail, "stand-in");
}

}  // namespace
}  // namespace mg::worker
