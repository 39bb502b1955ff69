// The scheduler core: credits, fairness, leases, lost workers, and every
// kind of result it must ignore.
#include <gtest/gtest.h>

#include <algorithm>
#include <optional>

#include "coordinator/scheduler/scheduler.h"
#include "tests/unit/coordinator/scheduler/fake_transport.h"

namespace mg::coordinator {
namespace {

using testing::fake_answer;
using testing::fake_eval;
using testing::fake_status;

constexpr std::uint64_t kSession = 42;

SchedulerSettings settings(std::size_t max_creatures = 3) {
  SchedulerSettings s;
  s.session = kSession;
  s.limits.max_creatures = max_creatures;
  s.lease_base_s = 5.0;
  s.lease_per_step_s = 0.0;
  return s;
}

// `tournaments` tournaments of 3 items with distinct genomes.
RoundWork round_of(int tournaments, std::uint64_t ground = 0) {
  RoundWork w;
  w.ground = ground;
  for (int t = 0; t < tournaments; ++t) {
    for (int i = 0; i < 3; ++i) {
      w.batch.items.push_back({std::vector<std::uint8_t>{static_cast<std::uint8_t>(t), static_cast<std::uint8_t>(i),
                                                         static_cast<std::uint8_t>(ground)},
                               1000u + static_cast<unsigned>(t)});
    }
    w.tournaments.push_back({t, 3});
  }
  return w;
}

struct Capture {
  std::optional<Result<std::vector<proto::EvalResult>>> outcome;
  std::vector<std::string> workers;
  RoundDone done() {
    return [this](RoundOutcome r) {
      outcome.emplace(std::move(r.results));
      workers = std::move(r.workers);
    };
  }
};

const SteadyTime t0{};
SteadyTime at(double s) { return t0 + std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(s)); }

std::vector<proto::BatchAssignment> copies(const std::vector<Dispatch>& ds) {
  std::vector<proto::BatchAssignment> out;
  for (const Dispatch& d : ds) out.push_back(*d.batch);
  return out;
}

TEST(Scheduler, GivesAWorkerNoMoreThanItsCapacity) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(5), c.done()).is_ok());
  EXPECT_TRUE(s.dispatch(t0).empty());  // no worker yet
  s.worker_status(fake_status("w1", 2), t0);
  auto first = copies(s.dispatch(t0));
  ASSERT_EQ(first.size(), 2u);
  EXPECT_TRUE(s.dispatch(t0).empty());
  s.result(fake_answer(first[0]), t0);
  EXPECT_EQ(s.dispatch(t0).size(), 1u);
  EXPECT_EQ(first[0].worker_id, "w1");
  EXPECT_EQ(first[0].attempt, 1u);
  EXPECT_EQ(first[0].session, kSession);
}

TEST(Scheduler, RoundResultsComeBackInItemOrderWhateverTheBatchOrder) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  RoundWork w = round_of(4);
  const std::vector<EvalItem> items = w.batch.items;
  ASSERT_TRUE(s.submit(job, std::move(w), c.done()).is_ok());
  s.worker_status(fake_status("w1", 8), t0);
  auto sent = copies(s.dispatch(t0));
  ASSERT_EQ(sent.size(), 4u);
  std::reverse(sent.begin(), sent.end());
  for (const auto& b : sent) {
    EXPECT_FALSE(c.outcome.has_value());
    s.result(fake_answer(b), t0);
  }
  ASSERT_TRUE(c.outcome.has_value());
  ASSERT_TRUE(c.outcome->ok());
  const auto& results = c.outcome->value();
  ASSERT_EQ(results.size(), items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    EXPECT_EQ(results[i].state_digest, fake_eval(items[i].genome, items[i].env_seed).state_digest) << i;
  }
  EXPECT_EQ(s.counters().rounds_completed, 1u);
  EXPECT_EQ(s.open_rounds(), 0u);
}

TEST(Scheduler, BatchesOfALostWorkerGoToAnotherWorker) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(2), c.done()).is_ok());
  s.worker_status(fake_status("w1", 2), t0);
  auto sent = copies(s.dispatch(t0));
  ASSERT_EQ(sent.size(), 2u);
  s.worker_status(fake_status("w2", 2), t0);
  EXPECT_TRUE(s.dispatch(t0).empty());  // nothing queued
  s.worker_lost("w1", at(1));
  auto again = copies(s.dispatch(at(1)));
  ASSERT_EQ(again.size(), 2u);
  for (const auto& b : again) {
    EXPECT_EQ(b.worker_id, "w2");
    EXPECT_EQ(b.attempt, 2u);
  }
  // The dead worker's answer (had it sent one) no longer counts.
  s.result(fake_answer(sent[0]), at(1));
  EXPECT_EQ(s.counters().results_late, 1u);
  for (const auto& b : again) s.result(fake_answer(b), at(2));
  ASSERT_TRUE(c.outcome.has_value() && c.outcome->ok());
  EXPECT_EQ(s.counters().batches_reissued, 2u);
  EXPECT_EQ(s.counters().workers_lost, 1u);
  EXPECT_EQ(c.workers, std::vector<std::string>{"w2"});
}

TEST(Scheduler, AnExpiredLeaseReissuesAndTheStaleResultIsIgnored) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(1), c.done()).is_ok());
  s.worker_status(fake_status("slow", 1), t0);
  s.worker_status(fake_status("fast", 1), t0);
  auto first = copies(s.dispatch(t0));
  ASSERT_EQ(first.size(), 1u);
  const std::string slow = first[0].worker_id;
  ASSERT_TRUE(s.next_deadline().has_value());
  EXPECT_EQ(*s.next_deadline(), at(5.0));
  s.expire(at(4.9));
  EXPECT_TRUE(s.dispatch(at(4.9)).empty());
  s.expire(at(5.0));
  EXPECT_EQ(s.counters().leases_expired, 1u);
  auto second = copies(s.dispatch(at(5.0)));
  ASSERT_EQ(second.size(), 1u);
  EXPECT_NE(second[0].worker_id, slow);  // prefers a worker that has not had it
  EXPECT_EQ(second[0].attempt, 2u);
  s.result(fake_answer(second[0]), at(6));
  ASSERT_TRUE(c.outcome.has_value() && c.outcome->ok());
  s.result(fake_answer(first[0]), at(7));   // the slow worker wakes up
  s.result(fake_answer(second[0]), at(7));  // and a repeat of the accepted one
  EXPECT_EQ(s.counters().results_late, 1u);
  EXPECT_EQ(s.counters().results_duplicate, 1u);
  EXPECT_EQ(s.counters().batches_completed, 1u);
}

TEST(Scheduler, IgnoresForeignResults) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(1), c.done()).is_ok());
  s.worker_status(fake_status("w1", 1), t0);
  s.worker_status(fake_status("w2", 1), t0);
  auto sent = copies(s.dispatch(t0));
  ASSERT_EQ(sent.size(), 1u);
  proto::BatchResult other_session = fake_answer(sent[0]);
  other_session.session = kSession + 1;
  proto::BatchResult never_issued = fake_answer(sent[0]);
  never_issued.batch_id = 999;
  proto::BatchResult wrong_worker = fake_answer(sent[0]);
  wrong_worker.worker_id = sent[0].worker_id == "w1" ? "w2" : "w1";
  proto::BatchResult future_attempt = fake_answer(sent[0]);
  future_attempt.attempt = 5;
  for (const auto& r : {other_session, never_issued, wrong_worker, future_attempt}) s.result(r, t0);
  EXPECT_EQ(s.counters().results_foreign, 4u);
  EXPECT_FALSE(c.outcome.has_value());
  s.result(fake_answer(sent[0]), t0);
  EXPECT_TRUE(c.outcome.has_value());
}

TEST(Scheduler, AMalformedResultIsReissued) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(1), c.done()).is_ok());
  s.worker_status(fake_status("w1", 1), t0);
  auto sent = copies(s.dispatch(t0));
  ASSERT_EQ(sent.size(), 1u);
  proto::BatchResult missing = fake_answer(sent[0]);
  missing.creatures.pop_back();
  s.result(missing, t0);
  EXPECT_EQ(s.counters().results_malformed, 1u);
  auto again = copies(s.dispatch(t0));
  ASSERT_EQ(again.size(), 1u);
  proto::BatchResult reordered = fake_answer(again[0]);
  std::swap(reordered.creatures[0], reordered.creatures[1]);
  s.result(reordered, t0);
  EXPECT_EQ(s.counters().results_malformed, 2u);
  auto third = copies(s.dispatch(t0));
  ASSERT_EQ(third.size(), 1u);
  s.result(fake_answer(third[0]), t0);
  ASSERT_TRUE(c.outcome.has_value() && c.outcome->ok());
}

TEST(Scheduler, RepeatedErrorResultsFailTheRoundWithTheWorkersMessage) {
  SchedulerSettings set = settings();
  set.max_failed_attempts = 2;
  Scheduler s(set);
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(2), c.done()).is_ok());
  s.worker_status(fake_status("w1", 1), t0);
  for (int attempt = 0; attempt < 2; ++attempt) {
    auto sent = copies(s.dispatch(t0));
    ASSERT_EQ(sent.size(), 1u);
    s.result(proto::error_result(sent[0], "w1", "tournaments[0].creatures: empty tournament"), t0);
  }
  ASSERT_TRUE(c.outcome.has_value());
  ASSERT_FALSE(c.outcome->ok());
  EXPECT_NE(c.outcome->status().message().find("empty tournament"), std::string::npos);
  EXPECT_EQ(s.counters().rounds_failed, 1u);
  EXPECT_EQ(s.queued_batches(), 0u);  // the round's other batch is gone too
  EXPECT_TRUE(s.dispatch(t0).empty());
}

// An error result is an error even when its message is empty: it was once
// taken for a result and its (absent) creatures were read (found by
// fuzz_wire; tests/fuzz/wire_corpus/crash-error-result-without-message).
TEST(Scheduler, AnErrorResultWithoutAMessageIsAnErrorAndTheBatchIsReissued) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(1), c.done()).is_ok());
  s.worker_status(fake_status("w1", 1), t0);
  auto sent = copies(s.dispatch(t0));
  ASSERT_EQ(sent.size(), 1u);
  s.result(proto::error_result(sent[0], "w1", ""), t0);
  EXPECT_FALSE(c.outcome.has_value());
  EXPECT_EQ(s.counters().results_error, 1u);
  EXPECT_EQ(s.counters().batches_completed, 0u);
  auto again = copies(s.dispatch(t0));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].batch_id, sent[0].batch_id);
  EXPECT_EQ(again[0].attempt, 2u);
  s.result(fake_answer(again[0]), t0);
  ASSERT_TRUE(c.outcome.has_value() && c.outcome->ok());
}

TEST(Scheduler, SharesWorkersFairlyBetweenJobs) {
  Scheduler s(settings());
  const JobId a = s.add_job("a");
  const JobId b = s.add_job("b");
  Capture ca;
  Capture cb;
  ASSERT_TRUE(s.submit(a, round_of(20, 0), ca.done()).is_ok());
  ASSERT_TRUE(s.submit(b, round_of(20, 1), cb.done()).is_ok());
  s.worker_status(fake_status("w1", 6), t0);
  auto sent = copies(s.dispatch(t0));
  ASSERT_EQ(sent.size(), 6u);
  int from_a = 0;
  for (const auto& x : sent) from_a += x.ground == 0 ? 1 : 0;
  EXPECT_EQ(from_a, 3);
  // As batches come back, the job with fewer creatures in flight is served.
  for (int i = 0; i < 20; ++i) {
    s.result(fake_answer(sent.front()), t0);
    sent.erase(sent.begin());
    auto more = copies(s.dispatch(t0));
    sent.insert(sent.end(), more.begin(), more.end());
    int in_a = 0;
    for (const auto& x : sent) in_a += x.ground == 0 ? 1 : 0;
    EXPECT_GE(in_a, 2);
    EXPECT_LE(in_a, 4);
  }
}

TEST(Scheduler, IgnoresWorkersOfAnotherProtocolOrMode) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(1), c.done()).is_ok());
  proto::WorkerStatus old = fake_status("old", 4);
  old.protocol = proto::kRuntimeProtocol + 1;
  proto::WorkerStatus bench = fake_status("bench", 4);
  bench.stand_in = true;
  s.worker_status(old, t0);
  s.worker_status(bench, t0);
  EXPECT_TRUE(s.dispatch(t0).empty());
  EXPECT_EQ(s.counters().workers_ignored, 2u);
  EXPECT_EQ(s.usable_workers(), 0u);
}

TEST(Scheduler, StandInRunsUseOnlyStandInWorkers) {
  SchedulerSettings set = settings();
  set.stand_in = true;
  Scheduler s(set);
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(1), c.done()).is_ok());
  s.worker_status(fake_status("real", 4), t0);
  EXPECT_TRUE(s.dispatch(t0).empty());
  proto::WorkerStatus bench = fake_status("bench", 4);
  bench.stand_in = true;
  s.worker_status(bench, t0);
  auto sent = copies(s.dispatch(t0));
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_TRUE(sent[0].stand_in);
  s.result(fake_answer(sent[0]), t0);
  EXPECT_TRUE(c.outcome.has_value() && c.outcome->ok());
}

TEST(Scheduler, ADrainingWorkerGetsNoNewWorkButItsResultsCount) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(2), c.done()).is_ok());
  s.worker_status(fake_status("w1", 1), t0);
  auto sent = copies(s.dispatch(t0));
  ASSERT_EQ(sent.size(), 1u);
  proto::WorkerStatus draining = fake_status("w1", 1);
  draining.state = proto::WorkerState::kDraining;
  draining.in_hand = {sent[0].batch_id};
  s.worker_status(draining, t0);
  s.result(fake_answer(sent[0]), t0);
  EXPECT_EQ(s.counters().batches_completed, 1u);
  EXPECT_TRUE(s.dispatch(t0).empty());
}

TEST(Scheduler, BatchesReportedInHandTakeCredit) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(3), c.done()).is_ok());
  proto::WorkerStatus w = fake_status("w1", 2);
  w.in_hand = {12345};  // a stale batch from before, still being evaluated
  s.worker_status(w, t0);
  auto sent = copies(s.dispatch(t0));
  ASSERT_EQ(sent.size(), 1u);
  // A returned batch frees its credit at once, before the worker's next status.
  w.in_hand = {12345, sent[0].batch_id};
  s.worker_status(w, t0);
  s.result(fake_answer(sent[0]), t0);
  EXPECT_EQ(s.dispatch(t0).size(), 1u);
  w.in_hand = {};
  s.worker_status(w, t0);
  EXPECT_EQ(s.dispatch(t0).size(), 1u);
}

TEST(Scheduler, ACallbackMaySubmitTheNextRound) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  int rounds_done = 0;
  RoundDone next = [&](RoundOutcome r) {
    ASSERT_TRUE(r.results.ok());
    if (++rounds_done < 3) {
      ASSERT_TRUE(s.submit(job, round_of(1), next).is_ok());
    }
  };
  ASSERT_TRUE(s.submit(job, round_of(1), next).is_ok());
  s.worker_status(fake_status("w1", 1), t0);
  for (int i = 0; i < 10 && rounds_done < 3; ++i) {
    for (const auto& b : copies(s.dispatch(t0))) s.result(fake_answer(b), t0);
  }
  EXPECT_EQ(rounds_done, 3);
}

TEST(Scheduler, RejectsAMalformedRound) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  RoundWork w = round_of(2);
  w.tournaments.pop_back();
  EXPECT_FALSE(s.submit(job, std::move(w), c.done()).is_ok());
  RoundWork huge = round_of(1);
  huge.batch.items[0].genome.assign(proto::kMaxWireGenomeBytes + 1, 0);
  EXPECT_FALSE(s.submit(job, std::move(huge), c.done()).is_ok());
  EXPECT_FALSE(s.submit(job + 7, round_of(1), c.done()).is_ok());
  EXPECT_EQ(s.queued_batches(), 0u);
}

TEST(Scheduler, CancelledJobsLeaveNothingBehind) {
  Scheduler s(settings());
  const JobId job = s.add_job("a");
  Capture c;
  ASSERT_TRUE(s.submit(job, round_of(4), c.done()).is_ok());
  s.worker_status(fake_status("w1", 2), t0);
  auto sent = copies(s.dispatch(t0));
  ASSERT_EQ(sent.size(), 2u);
  s.cancel_job(job);
  EXPECT_EQ(s.queued_batches(), 0u);
  EXPECT_EQ(s.issued_batches(), 0u);
  s.result(fake_answer(sent[0]), t0);
  EXPECT_EQ(s.counters().results_late, 1u);
  EXPECT_FALSE(c.outcome.has_value());
}

}  // namespace
}  // namespace mg::coordinator
