// The scheduler core of the coordinator: rounds in, batches out to workers
// by credits, results back into rounds, a callback per finished round. It
// knows nothing of DDS or of the GA: the runtime (runtime.h) feeds it worker
// statuses and results from a transport and sends what dispatch() returns;
// RuntimeBackend (runtime_backend.h) turns GA plans into rounds. Time is
// passed in, so every rule here is testable with a fake clock.
//
// Jobs: a job is a fairness unit (RuntimeBackend: the step in flight of one
// ground). Each job has a queue of batches; dispatch() serves the job with
// the fewest creatures in flight (ties: the one served longest ago), so
// jobs share the workers evenly.
//
// Credits: a worker announces `capacity` batches; its load is the batches
// assigned to it here plus those it reports in hand (minus those it has
// already returned), and it gets work only while load < capacity and it is
// serving. Nothing is queued at a worker beyond its capacity.
//
// Pending table and leases: every issued batch has one current attempt
// (worker, attempt number, lease deadline). The attempt is revoked and the
// batch re-queued (at the front of its job) when its worker is lost, its
// lease expires, or sending failed. A re-issued batch prefers a worker that
// has not had it before.
//
// Results: a result is accepted only for the current attempt of a live
// batch, from the worker it was issued to, with one creature result per
// creature in batch order. Everything else is refused, counted in
// counters() and, by kind, in rejections() (proto/rejections.h; the first
// of each kind is logged): foreign_session (another coordinator's),
// unknown_batch (an id never issued), unknown_attempt (attempt 0 or one
// not issued yet), wrong_worker, duplicate (the attempt that completed the
// batch, again), late (a revoked attempt, or a batch already completed by
// another attempt), malformed (creatures missing or out of order),
// mode_mismatch (stand-in results in a real run, or the reverse). A worker
// status of another protocol or mode is refused the same way.
// An error result (the worker could not evaluate the batch) re-queues the
// batch; after max_failed_attempts of them the round fails, with the
// worker's message.
//
// Rounds complete when all their batches have; the callback gets the
// results in item order, or a non-ok Status when the round failed. Callbacks
// run after the scheduler's state is updated, from within result() or
// dispatch(), and may submit further rounds.
//
// Thread rules: not thread-safe; one thread drives it.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "coordinator/evolution/evaluator.h"
#include "coordinator/scheduler/batching.h"
#include "proto/eval_result.h"
#include "proto/idl/messages.h"
#include "proto/rejections.h"
#include "proto/status.h"

namespace mg::coordinator {

using SteadyClock = std::chrono::steady_clock;
using SteadyTime = SteadyClock::time_point;

struct SchedulerSettings {
  std::uint64_t session = 1;  // echoed by workers; results of other sessions are foreign
  BatchLimits limits;
  // Lease of an attempt: base + per_step * creatures * simulated steps per
  // creature ((eval_seconds + settle.max_s) / dt). 1 ms per step is ~50x
  // the measured cost of a 6-body step.
  double lease_base_s = 10.0;
  double lease_per_step_s = 1e-3;
  int max_failed_attempts = 3;
  // Benchmark mode: only stand-in workers (no physics) get work, and only
  // stand-in results are accepted. Off: stand-in workers are ignored.
  bool stand_in = false;
  std::function<void(const std::string&)> log;  // events worth a line; may be empty
};

struct SchedulerCounters {
  std::uint64_t rounds_submitted = 0;
  std::uint64_t rounds_completed = 0;
  std::uint64_t rounds_failed = 0;
  std::uint64_t batches_created = 0;
  std::uint64_t batches_issued = 0;     // attempts sent, re-issues included
  std::uint64_t batches_completed = 0;
  std::uint64_t batches_reissued = 0;   // attempts revoked and re-queued
  std::uint64_t creatures_completed = 0;
  std::uint64_t steps_completed = 0;    // physics steps of accepted results
  std::int64_t eval_ns = 0;             // workers' evaluation time of accepted results
  std::uint64_t results_foreign = 0;    // foreign_session, unknown_batch, unknown_attempt, wrong_worker
  std::uint64_t results_duplicate = 0;
  std::uint64_t results_late = 0;
  std::uint64_t results_malformed = 0;
  std::uint64_t results_error = 0;      // error results (re-queued or failing the round)
  std::uint64_t leases_expired = 0;
  std::uint64_t workers_seen = 0;       // distinct workers that got usable
  std::uint64_t workers_lost = 0;
  std::uint64_t workers_ignored = 0;    // wrong protocol, or stand-in mismatch
  std::uint64_t send_failures = 0;
};

using JobId = std::uint64_t;
// What a round callback gets: the results in item order, or why the round
// failed; and the workers whose results it holds (metadata only).
struct RoundOutcome {
  Result<std::vector<proto::EvalResult>> results = Status::internal("not evaluated");
  std::vector<std::string> workers;  // distinct, sorted
};
using RoundDone = std::function<void(RoundOutcome)>;

// One round of a job.
struct RoundWork {
  std::uint64_t ground = 0;  // echoed on every batch
  std::int64_t round = 0;    // round number or census pass
  bool census = false;
  EvalBatch batch;
  std::vector<TournamentSize> tournaments;  // empty: runs of equal env_seed (batching.h)
};

// A batch to send. `batch` points into the scheduler and is valid until the
// next non-const call.
struct Dispatch {
  const proto::BatchAssignment* batch = nullptr;
};

struct WorkerView {
  std::string worker_id;
  std::uint32_t capacity = 0;
  std::size_t load = 0;
  bool serving = false;
  std::string name;                  // as the worker announced it
  std::uint64_t creatures_done = 0;  // as the worker's latest status reports
};

class Scheduler {
 public:
  explicit Scheduler(SchedulerSettings settings);

  JobId add_job(std::string name);
  // Drops a job's queued and issued work; its pending callbacks are not
  // called. Results still arriving for it count as late.
  void cancel_job(JobId job);

  // Errors (nothing queued, callback not called): unknown job, a malformed
  // round (batching.h), a genome over proto::kMaxWireGenomeBytes.
  Status submit(JobId job, RoundWork work, RoundDone done);

  void worker_status(const proto::WorkerStatus& status, SteadyTime now);
  void worker_lost(std::string_view worker_id, SteadyTime now);
  void result(const proto::BatchResult& result, SteadyTime now);
  // Revokes the attempt of a batch that could not be sent.
  void send_failed(std::uint64_t batch_id, std::uint32_t attempt, const std::string& why);
  // A sample the transport refused before it could be a message (it did not
  // decode, or came from an impostor): counted and logged like the rest.
  void refused(proto::Incoming message, proto::Refusal kind, const std::string& detail);
  void expire(SteadyTime now);
  // Assigns queued batches to workers with credit; marks them issued.
  std::vector<Dispatch> dispatch(SteadyTime now);

  std::optional<SteadyTime> next_deadline() const;
  const SchedulerCounters& counters() const { return counters_; }
  const proto::RejectionLedger& rejections() const { return rejections_; }
  bool stand_in() const { return settings_.stand_in; }  // the benchmark mode of the settings
  std::vector<WorkerView> workers() const;
  std::size_t usable_workers() const;
  std::size_t open_rounds() const { return rounds_.size(); }
  std::size_t queued_batches() const;
  std::size_t issued_batches() const;

 private:
  struct Round {
    JobId job = 0;
    RoundDone done;
    std::vector<proto::EvalResult> results;
    std::set<std::string> workers;
    std::size_t open_batches = 0;
  };
  struct Batch {
    std::uint64_t round = 0;
    JobId job = 0;
    proto::BatchAssignment msg;  // worker_id and attempt set per issue
    std::vector<std::uint32_t> items;  // in batch order
    double lease_s = 0.0;
    bool issued = false;
    SteadyTime deadline{};
    int failed_attempts = 0;
    std::set<std::string> tried;
  };
  struct Job {
    std::string name;
    std::deque<std::uint64_t> queue;
    std::size_t in_flight = 0;  // creatures
    std::uint64_t last_served = 0;
  };
  struct Worker {
    proto::WorkerStatus status;
    bool usable = false;
    std::set<std::uint64_t> assigned;
    std::set<std::uint64_t> returned;  // results received, still reported in hand
    std::size_t load() const;
  };
  // completed_[id - 1]: 0 live or never issued, kCancelled, or the attempt that completed it.
  static constexpr std::uint32_t kCancelled = 0xFFFFFFFFu;

  void revoke(std::uint64_t batch_id, const std::string& why);
  void fail_round(std::uint64_t round_id, Status status);
  void finish_batch(std::uint64_t batch_id, std::uint32_t mark);
  void deliver();
  void log(const std::string& line) const;
  void refuse_result(const proto::BatchResult& r, proto::Refusal kind, std::uint64_t& counter,
                     const std::string& why);

  SchedulerSettings settings_;
  SchedulerCounters counters_;
  proto::RejectionLedger rejections_;
  std::uint64_t next_job_ = 1;
  std::uint64_t next_round_ = 1;
  std::uint64_t next_batch_ = 1;
  std::uint64_t serve_clock_ = 0;
  std::map<JobId, Job> jobs_;
  std::map<std::uint64_t, Round> rounds_;
  std::map<std::uint64_t, Batch> batches_;  // live batches
  std::map<std::string, Worker, std::less<>> workers_;
  std::set<std::string, std::less<>> ignored_workers_;
  std::vector<std::uint32_t> completed_;
  std::vector<std::pair<RoundDone, RoundOutcome>> completions_;
};

}  // namespace mg::coordinator
