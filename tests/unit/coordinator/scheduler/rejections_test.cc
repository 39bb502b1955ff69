// Refused messages at the scheduler: each kind counted on its own
// (proto/rejections.h), nothing applied, and only the first of each kind
// logged, so a flood of one bad sample costs one line.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/scheduler/scheduler.h"
#include "tests/unit/coordinator/scheduler/fake_transport.h"

namespace mg::coordinator {
namespace {

using proto::Incoming;
using proto::Refusal;
using testing::fake_answer;
using testing::fake_status;

constexpr std::uint64_t kSession = 42;
const SteadyTime t0{};

RoundWork one_tournament() {
  RoundWork w;
  for (std::uint8_t i = 0; i < 3; ++i) w.batch.items.push_back({std::vector<std::uint8_t>{i, 7}, 1000u});
  w.tournaments.push_back({0, 3});
  return w;
}

struct Logged {
  std::vector<std::string> lines;
  std::function<void(const std::string&)> sink() {
    return [this](const std::string& l) { lines.push_back(l); };
  }
  long count(const std::string& what) const {
    return std::count_if(lines.begin(), lines.end(),
                         [&](const std::string& l) { return l.find(what) != std::string::npos; });
  }
};

TEST(SchedulerRejections, EachKindIsCountedNothingIsAppliedAndTheFirstOfEachKindIsLogged) {
  Logged log;
  SchedulerSettings set;
  set.session = kSession;
  set.limits.max_creatures = 3;
  set.log = log.sink();
  Scheduler s(set);
  const JobId job = s.add_job("a");
  std::optional<RoundOutcome> outcome;
  ASSERT_TRUE(s.submit(job, one_tournament(), [&](RoundOutcome o) { outcome = std::move(o); }).is_ok());
  s.worker_status(fake_status("w1", 1), t0);
  s.worker_status(fake_status("w2", 1), t0);
  auto sent = s.dispatch(t0);
  ASSERT_EQ(sent.size(), 1u);
  const proto::BatchAssignment batch = *sent[0].batch;
  const proto::BatchResult good = fake_answer(batch);

  auto with = [&](auto change) {
    proto::BatchResult r = good;
    change(r);
    return r;
  };
  for (int i = 0; i < 3; ++i) s.result(with([](auto& r) { r.session = kSession + 1; }), t0);
  s.result(with([](auto& r) { r.batch_id = 999; }), t0);
  s.result(with([](auto& r) { r.batch_id = 0; }), t0);
  s.result(with([](auto& r) { r.attempt = 9; }), t0);
  s.result(with([&](auto& r) { r.worker_id = batch.worker_id == "w1" ? "w2" : "w1"; }), t0);
  s.result(with([](auto& r) { r.stand_in = true; }), t0);  // revokes attempt 1: mode_mismatch
  // Attempt 1 was revoked: its good answer is now late.
  s.result(good, t0);
  proto::WorkerStatus old = fake_status("w-old", 1);
  old.protocol = proto::kRuntimeProtocol + 1;
  s.worker_status(old, t0);
  s.worker_status(old, t0);

  EXPECT_FALSE(outcome.has_value()) << "a refused result completed the round";
  EXPECT_EQ(s.counters().creatures_completed, 0u);
  auto again = s.dispatch(t0);
  ASSERT_EQ(again.size(), 1u);
  const proto::BatchResult second = fake_answer(*again[0].batch);
  proto::BatchResult short_one = second;
  short_one.creatures.pop_back();
  s.result(short_one, t0);  // malformed: revokes attempt 2
  auto third = s.dispatch(t0);
  ASSERT_EQ(third.size(), 1u);
  const proto::BatchResult accepted = fake_answer(*third[0].batch);
  s.result(accepted, t0);
  ASSERT_TRUE(outcome.has_value() && outcome->results.ok());
  s.result(accepted, t0);  // again: duplicate

  const proto::RejectionLedger& r = s.rejections();
  EXPECT_EQ(r.count(Incoming::kBatchResult, Refusal::kForeignSession), 3u);
  EXPECT_EQ(r.count(Incoming::kBatchResult, Refusal::kUnknownBatch), 2u);
  EXPECT_EQ(r.count(Incoming::kBatchResult, Refusal::kUnknownAttempt), 1u);
  EXPECT_EQ(r.count(Incoming::kBatchResult, Refusal::kWrongWorker), 1u);
  EXPECT_EQ(r.count(Incoming::kBatchResult, Refusal::kModeMismatch), 1u);
  EXPECT_EQ(r.count(Incoming::kBatchResult, Refusal::kLate), 1u);
  EXPECT_EQ(r.count(Incoming::kBatchResult, Refusal::kMalformed), 1u);
  EXPECT_EQ(r.count(Incoming::kBatchResult, Refusal::kDuplicate), 1u);
  EXPECT_EQ(r.count(Incoming::kWorkerStatus, Refusal::kProtocol), 2u);
  EXPECT_EQ(r.total(), 13u);
  // The sums the coordinator status has always carried agree.
  EXPECT_EQ(s.counters().results_foreign, 7u);
  EXPECT_EQ(s.counters().results_malformed, 2u);

  EXPECT_EQ(log.count("rejected batch_result (foreign_session): batch 1 attempt 1 from "), 1);
  EXPECT_EQ(log.count("session: another coordinator's session"), 1);
  EXPECT_EQ(log.count("rejected batch_result (unknown_batch)"), 1);
  EXPECT_EQ(log.count("rejected batch_result (malformed)"), 1);
  EXPECT_EQ(log.count("creatures: 2 creature results for 3 creatures"), 2);  // the refusal and the revoke
  EXPECT_EQ(log.count("rejected worker_status (protocol): worker w-old: protocol: "), 1);
  EXPECT_EQ(log.count("rejected "), 9);  // one per kind
}

TEST(SchedulerRejections, ATransportRefusalIsCountedWithTheRest) {
  Logged log;
  SchedulerSettings set;
  set.session = kSession;
  set.log = log.sink();
  Scheduler s(set);
  s.refused(Incoming::kBatchResult, Refusal::kOversized, "creatures: 5000 results, more than 4096");
  s.refused(Incoming::kBatchResult, Refusal::kOversized, "creatures: 6000 results, more than 4096");
  s.refused(Incoming::kWorkerStatus, Refusal::kMalformed, "state: unknown worker state 9");
  const std::vector<proto::RejectionCount> counts = s.rejections().counts();
  const std::vector<proto::RejectionCount> expected = {{"worker_status", "malformed", 1},
                                                       {"batch_result", "oversized", 2}};
  EXPECT_EQ(counts, expected);
  EXPECT_EQ(log.count("5000 results"), 1);
  EXPECT_EQ(log.count("6000 results"), 0);
}

}  // namespace
}  // namespace mg::coordinator
