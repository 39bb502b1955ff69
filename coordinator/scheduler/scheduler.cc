#include "coordinator/scheduler/scheduler.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "proto/assert.h"

namespace mg::coordinator {
namespace {

double steps_per_creature(const EvalBatch& batch) {
  const double dt = batch.physics.dt_s;
  if (!(dt > 0.0)) return 0.0;
  const double seconds = batch.task.eval_seconds + batch.task.settle.max_s;
  return std::isfinite(seconds) && seconds > 0.0 ? seconds / dt : 0.0;
}

SteadyTime after(SteadyTime now, double seconds) {
  return now + std::chrono::duration_cast<SteadyClock::duration>(std::chrono::duration<double>(seconds));
}

// Why a current result cannot be used, or nothing: the worker's error, or
// a result that does not answer the batch (refused as `kind`). An error
// result is never usable, whatever its message says (an empty one
// included).
struct ResultProblem {
  std::string why;
  std::optional<proto::Refusal> kind;  // nothing: the worker's own error
};

std::optional<ResultProblem> result_problem(const proto::BatchResult& r, const std::vector<std::uint32_t>& items,
                                            bool stand_in) {
  using proto::Refusal;
  if (!r.ok) return ResultProblem{r.error.empty() ? std::string("an error result without a message") : r.error, {}};
  if (r.stand_in != stand_in) {
    return ResultProblem{r.stand_in ? "stand_in: stand-in results in a real run" : "stand_in: real results in a stand-in run",
                         Refusal::kModeMismatch};
  }
  if (r.creatures.size() != items.size()) {
    return ResultProblem{"creatures: " + std::to_string(r.creatures.size()) + " creature results for " +
                             std::to_string(items.size()) + " creatures",
                         Refusal::kMalformed};
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (r.creatures[i].item != items[i]) {
      return ResultProblem{"creatures[" + std::to_string(i) + "].item: answers item " +
                               std::to_string(r.creatures[i].item) + ", expected " + std::to_string(items[i]),
                           Refusal::kMalformed};
    }
  }
  return std::nullopt;
}

std::string result_name(const proto::BatchResult& r) {
  return "batch " + std::to_string(r.batch_id) + " attempt " + std::to_string(r.attempt) + " from " +
         (r.worker_id.empty() ? std::string("an unnamed worker") : r.worker_id);
}

}  // namespace

std::size_t Scheduler::Worker::load() const {
  std::size_t n = assigned.size();
  for (std::uint64_t id : status.in_hand) {
    if (!assigned.contains(id) && !returned.contains(id)) ++n;
  }
  return n;
}

Scheduler::Scheduler(SchedulerSettings settings)
    : settings_(std::move(settings)), rejections_(settings_.log) {
  MG_ASSERT(settings_.limits.max_creatures > 0 && settings_.limits.max_bytes > 0,
            "Scheduler: zero batch limit");
  MG_ASSERT(settings_.max_failed_attempts > 0, "Scheduler: max_failed_attempts must be positive");
}

void Scheduler::log(const std::string& line) const {
  if (settings_.log) settings_.log(line);
}

void Scheduler::refused(proto::Incoming message, proto::Refusal kind, const std::string& detail) {
  rejections_.refuse(message, kind, detail);
}

void Scheduler::refuse_result(const proto::BatchResult& r, proto::Refusal kind, std::uint64_t& counter,
                              const std::string& why) {
  ++counter;
  rejections_.refuse(proto::Incoming::kBatchResult, kind, result_name(r) + ": " + why);
}

JobId Scheduler::add_job(std::string name) {
  const JobId id = next_job_++;
  jobs_[id].name = std::move(name);
  return id;
}

void Scheduler::cancel_job(JobId job) {
  std::vector<std::uint64_t> rounds;
  for (const auto& [id, r] : rounds_) {
    if (r.job == job) rounds.push_back(id);
  }
  for (std::uint64_t id : rounds) {
    std::vector<std::uint64_t> batch_ids;
    for (const auto& [bid, b] : batches_) {
      if (b.round == id) batch_ids.push_back(bid);
    }
    for (std::uint64_t bid : batch_ids) finish_batch(bid, kCancelled);
    rounds_.erase(id);
  }
  jobs_.erase(job);
}

Status Scheduler::submit(JobId job, RoundWork work, RoundDone done) {
  auto jit = jobs_.find(job);
  if (jit == jobs_.end()) return Status::invalid_argument("submit: unknown job " + std::to_string(job));
  auto spans = round_spans(work.batch, work.tournaments);
  if (!spans.ok()) return spans.status();
  for (std::size_t i = 0; i < work.batch.items.size(); ++i) {
    if (work.batch.items[i].genome.size() > proto::kMaxWireGenomeBytes) {
      return Status::over_budget("round.items[" + std::to_string(i) + "].genome: " +
                                 std::to_string(work.batch.items[i].genome.size()) +
                                 " bytes, more than " + std::to_string(proto::kMaxWireGenomeBytes));
    }
  }
  const std::vector<std::vector<ItemSpan>> cuts = split_round(work.batch, *spans, settings_.limits);
  const double step_cost = steps_per_creature(work.batch) * settings_.lease_per_step_s;

  const std::uint64_t round_id = next_round_++;
  Round& round = rounds_[round_id];
  round.job = job;
  round.done = std::move(done);
  round.results.resize(work.batch.items.size());
  round.open_batches = cuts.size();
  ++counters_.rounds_submitted;

  for (const std::vector<ItemSpan>& cut : cuts) {
    const std::uint64_t id = next_batch_++;
    completed_.push_back(0);
    Batch& b = batches_[id];
    b.round = round_id;
    b.job = job;
    b.msg.session = settings_.session;
    b.msg.batch_id = id;
    b.msg.attempt = 0;
    b.msg.ground = work.ground;
    b.msg.round = work.round;
    b.msg.census = work.census;
    b.msg.stand_in = settings_.stand_in;
    b.msg.settings = {work.batch.task, work.batch.physics, work.batch.budget};
    for (const ItemSpan& s : cut) {
      proto::BatchTournament t;
      t.index = s.tournament;
      t.env_seed = s.env_seed;
      for (std::size_t i = s.first; i < s.first + s.count; ++i) {
        const auto item = static_cast<std::uint32_t>(i);
        t.creatures.push_back({item, std::move(work.batch.items[i].genome)});  // `work` is ours
        b.items.push_back(item);
      }
      b.msg.tournaments.push_back(std::move(t));
    }
    b.lease_s = settings_.lease_base_s + step_cost * static_cast<double>(b.items.size());
    jit->second.queue.push_back(id);
    ++counters_.batches_created;
  }
  return Status::ok();
}

void Scheduler::worker_status(const proto::WorkerStatus& status, SteadyTime now) {
  using proto::Refusal;
  std::string why;
  Refusal kind = Refusal::kProtocol;
  if (status.protocol != proto::kRuntimeProtocol) {
    why = "protocol: " + std::to_string(status.protocol) + ", expected " + std::to_string(proto::kRuntimeProtocol);
  } else if (status.stand_in != settings_.stand_in) {
    kind = Refusal::kModeMismatch;
    why = status.stand_in ? "stand_in: it runs the benchmark stand-in mode and this coordinator does not"
                          : "stand_in: this coordinator runs the benchmark stand-in mode and it does not";
  }
  if (!why.empty()) {
    if (workers_.contains(status.worker_id)) worker_lost(status.worker_id, now);
    rejections_.refuse(proto::Incoming::kWorkerStatus, kind, "worker " + status.worker_id + ": " + why);
    if (ignored_workers_.insert(status.worker_id).second) {
      ++counters_.workers_ignored;
      log("worker " + status.worker_id + " ignored: " + why);
    }
    return;
  }
  auto [it, inserted] = workers_.try_emplace(status.worker_id);
  Worker& w = it->second;
  w.status = status;
  std::erase_if(w.returned, [&](std::uint64_t id) {
    return std::find(status.in_hand.begin(), status.in_hand.end(), id) == status.in_hand.end();
  });
  const bool usable = status.state == proto::WorkerState::kServing && status.capacity > 0;
  if (inserted) {
    ++counters_.workers_seen;
    log("worker " + status.worker_id + " joined: " + std::to_string(status.processes) +
        " processes, capacity " + std::to_string(status.capacity));
  } else if (w.usable && !usable) {
    log("worker " + status.worker_id + " is " + std::string(proto::worker_state_name(status.state)));
  }
  w.usable = usable;
}

void Scheduler::worker_lost(std::string_view worker_id, SteadyTime now) {
  (void)now;
  ignored_workers_.erase(std::string(worker_id));
  auto it = workers_.find(worker_id);
  if (it == workers_.end()) return;
  const std::vector<std::uint64_t> assigned(it->second.assigned.begin(), it->second.assigned.end());
  for (std::uint64_t id : assigned) revoke(id, "worker " + std::string(worker_id) + " lost");
  workers_.erase(it);
  ++counters_.workers_lost;
  log("worker " + std::string(worker_id) + " lost; " + std::to_string(assigned.size()) +
      " batches re-queued");
}

void Scheduler::revoke(std::uint64_t batch_id, const std::string& why) {
  auto it = batches_.find(batch_id);
  if (it == batches_.end() || !it->second.issued) return;
  Batch& b = it->second;
  auto w = workers_.find(b.msg.worker_id);
  if (w != workers_.end()) w->second.assigned.erase(batch_id);
  b.issued = false;
  Job& job = jobs_.at(b.job);
  job.in_flight -= b.items.size();
  job.queue.push_front(batch_id);
  ++counters_.batches_reissued;
  log("batch " + std::to_string(batch_id) + " attempt " + std::to_string(b.msg.attempt) +
      " revoked (" + why + ")");
}

void Scheduler::send_failed(std::uint64_t batch_id, std::uint32_t attempt, const std::string& why) {
  auto it = batches_.find(batch_id);
  if (it == batches_.end() || !it->second.issued || it->second.msg.attempt != attempt) return;
  ++counters_.send_failures;
  revoke(batch_id, "send failed: " + why);
}

void Scheduler::expire(SteadyTime now) {
  std::vector<std::uint64_t> expired;
  for (const auto& [id, b] : batches_) {
    if (b.issued && b.deadline <= now) expired.push_back(id);
  }
  for (std::uint64_t id : expired) {
    ++counters_.leases_expired;
    revoke(id, "lease expired at worker " + batches_.at(id).msg.worker_id);
  }
}

std::vector<Dispatch> Scheduler::dispatch(SteadyTime now) {
  std::vector<Dispatch> out;
  for (;;) {
    Job* job = nullptr;
    for (auto& [id, j] : jobs_) {
      if (j.queue.empty()) continue;
      if (job == nullptr || j.in_flight < job->in_flight ||
          (j.in_flight == job->in_flight && j.last_served < job->last_served)) {
        job = &j;
      }
    }
    if (job == nullptr) break;
    Batch& b = batches_.at(job->queue.front());
    Worker* pick = nullptr;
    const std::string* pick_id = nullptr;
    bool pick_tried = true;
    std::size_t pick_free = 0;
    for (auto& [id, w] : workers_) {
      if (!w.usable) continue;
      const std::size_t load = w.load();
      if (load >= w.status.capacity) continue;
      const std::size_t free = w.status.capacity - load;
      const bool tried = b.tried.contains(id);
      if (pick == nullptr || (pick_tried && !tried) || (tried == pick_tried && free > pick_free)) {
        pick = &w;
        pick_id = &id;
        pick_tried = tried;
        pick_free = free;
      }
    }
    if (pick == nullptr) break;
    job->queue.pop_front();
    b.msg.worker_id = *pick_id;
    ++b.msg.attempt;
    b.issued = true;
    b.deadline = after(now, b.lease_s);
    b.tried.insert(*pick_id);
    pick->assigned.insert(b.msg.batch_id);
    job->in_flight += b.items.size();
    job->last_served = ++serve_clock_;
    ++counters_.batches_issued;
    out.push_back({&b.msg});
  }
  deliver();
  return out;
}

void Scheduler::finish_batch(std::uint64_t batch_id, std::uint32_t mark) {
  auto it = batches_.find(batch_id);
  MG_ASSERT(it != batches_.end(), "finish_batch: not live");
  Batch& b = it->second;
  auto jit = jobs_.find(b.job);
  if (b.issued) {
    auto w = workers_.find(b.msg.worker_id);
    if (w != workers_.end()) w->second.assigned.erase(batch_id);
    if (jit != jobs_.end()) jit->second.in_flight -= b.items.size();
  } else if (jit != jobs_.end()) {
    std::erase(jit->second.queue, batch_id);
  }
  completed_[batch_id - 1] = mark;
  batches_.erase(it);
}

void Scheduler::fail_round(std::uint64_t round_id, Status status) {
  auto rit = rounds_.find(round_id);
  MG_ASSERT(rit != rounds_.end(), "fail_round: unknown round");
  std::vector<std::uint64_t> batch_ids;
  for (const auto& [id, b] : batches_) {
    if (b.round == round_id) batch_ids.push_back(id);
  }
  for (std::uint64_t id : batch_ids) finish_batch(id, kCancelled);
  ++counters_.rounds_failed;
  log("round failed: " + status.message());
  completions_.emplace_back(std::move(rit->second.done),
                            RoundOutcome{std::move(status), {rit->second.workers.begin(), rit->second.workers.end()}});
  rounds_.erase(rit);
}

void Scheduler::result(const proto::BatchResult& r, SteadyTime now) {
  (void)now;
  using proto::Refusal;
  if (r.session != settings_.session) {
    return refuse_result(r, Refusal::kForeignSession, counters_.results_foreign,
                         "session: another coordinator's session");
  }
  if (r.batch_id == 0 || r.batch_id >= next_batch_) {
    return refuse_result(r, Refusal::kUnknownBatch, counters_.results_foreign, "batch_id: never issued");
  }
  auto it = batches_.find(r.batch_id);
  if (it == batches_.end()) {
    const std::uint32_t mark = completed_[r.batch_id - 1];
    if (mark == r.attempt) {
      return refuse_result(r, Refusal::kDuplicate, counters_.results_duplicate, "the batch is already complete");
    }
    return refuse_result(r, Refusal::kLate, counters_.results_late, "the batch is no longer open");
  }
  Batch& b = it->second;
  if (r.attempt == 0 || r.attempt > b.msg.attempt) {
    return refuse_result(r, Refusal::kUnknownAttempt, counters_.results_foreign,
                         "attempt: the latest issued is " + std::to_string(b.msg.attempt));
  }
  if (!b.issued || r.attempt != b.msg.attempt) {
    return refuse_result(r, Refusal::kLate, counters_.results_late, "attempt: revoked");
  }
  if (r.worker_id != b.msg.worker_id) {
    return refuse_result(r, Refusal::kWrongWorker, counters_.results_foreign,
                         "worker_id: the attempt was issued to " + b.msg.worker_id);
  }
  auto w = workers_.find(r.worker_id);
  if (w != workers_.end()) w->second.returned.insert(r.batch_id);

  if (const std::optional<ResultProblem> problem = result_problem(r, b.items, settings_.stand_in)) {
    if (problem->kind) {
      refuse_result(r, *problem->kind, counters_.results_malformed, problem->why);
    } else {
      ++counters_.results_error;
    }
    const std::string what = "batch " + std::to_string(r.batch_id) + " (ground " +
                             std::to_string(b.msg.ground) + ", round " + std::to_string(b.msg.round) +
                             ") at worker " + r.worker_id + ": " + problem->why;
    if (++b.failed_attempts >= settings_.max_failed_attempts) {
      fail_round(b.round, Status::internal(what + " (" + std::to_string(b.failed_attempts) +
                                           " failed attempts)"));
    } else {
      revoke(r.batch_id, what);
    }
    deliver();
    return;
  }

  Round& round = rounds_.at(b.round);
  for (std::size_t i = 0; i < b.items.size(); ++i) {
    const proto::EvalResult& er = r.creatures[i].result;
    round.results[b.items[i]] = er;
    counters_.steps_completed += static_cast<std::uint64_t>(std::max<std::int64_t>(er.steps, 0));
  }
  round.workers.insert(r.worker_id);
  counters_.creatures_completed += b.items.size();
  counters_.eval_ns += r.eval_ns;
  ++counters_.batches_completed;
  const std::uint64_t round_id = b.round;
  finish_batch(r.batch_id, r.attempt);
  if (--round.open_batches == 0) {
    ++counters_.rounds_completed;
    completions_.emplace_back(std::move(round.done),
                              RoundOutcome{std::move(round.results), {round.workers.begin(), round.workers.end()}});
    rounds_.erase(round_id);
  }
  deliver();
}

void Scheduler::deliver() {
  while (!completions_.empty()) {
    auto batch = std::move(completions_);
    completions_.clear();
    for (auto& [done, outcome] : batch) {
      if (done) done(std::move(outcome));
    }
  }
}

std::optional<SteadyTime> Scheduler::next_deadline() const {
  std::optional<SteadyTime> next;
  for (const auto& [id, b] : batches_) {
    if (b.issued && (!next || b.deadline < *next)) next = b.deadline;
  }
  return next;
}

std::vector<WorkerView> Scheduler::workers() const {
  std::vector<WorkerView> out;
  for (const auto& [id, w] : workers_) {
    out.push_back({id, w.status.capacity, w.load(), w.usable, w.status.name, w.status.creatures_done});
  }
  return out;
}

std::size_t Scheduler::usable_workers() const {
  return static_cast<std::size_t>(
      std::count_if(workers_.begin(), workers_.end(), [](const auto& kv) { return kv.second.usable; }));
}

std::size_t Scheduler::queued_batches() const {
  std::size_t n = 0;
  for (const auto& [id, j] : jobs_) n += j.queue.size();
  return n;
}

std::size_t Scheduler::issued_batches() const {
  return static_cast<std::size_t>(
      std::count_if(batches_.begin(), batches_.end(), [](const auto& kv) { return kv.second.issued; }));
}

}  // namespace mg::coordinator
