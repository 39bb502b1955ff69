#include "coordinator/scheduler/runtime_backend.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace mg::coordinator {

RuntimeBackend::RuntimeBackend(Runtime& runtime, RuntimeBackendSettings settings)
    : runtime_(runtime), settings_(settings) {}

RuntimeBackend::~RuntimeBackend() {
  // The scheduler's callbacks point here.
  for (const auto& [key, job] : jobs_) runtime_.scheduler().cancel_job(job);
}

std::size_t RuntimeBackend::free_slots() const {
  std::size_t capacity = 0;
  for (const WorkerView& w : runtime_.scheduler().workers()) {
    if (w.serving) capacity += w.capacity;
  }
  const auto target = std::max(settings_.min_queued_batches,
                               static_cast<std::size_t>(std::ceil(settings_.queue_factor * static_cast<double>(capacity))));
  const std::size_t queued = runtime_.scheduler().queued_batches();
  return queued < target ? target - queued : 0;
}

Status RuntimeBackend::submit(std::uint64_t key, RoundPlan& plan) {
  if (plan.batch.items.empty()) {
    done_.push_back({key, std::vector<proto::EvalResult>{}, {}});
    return Status::ok();
  }
  RoundWork work;
  work.round = plan.number;
  work.census = plan.census;
  work.batch = take_batch(plan);
  for (const PlannedTournament& t : plan.tournaments) work.tournaments.push_back({t.index, t.slots.size()});
  Scheduler& scheduler = runtime_.scheduler();
  const JobId job = scheduler.add_job("step " + std::to_string(key));
  const Status s = scheduler.submit(job, std::move(work), [this, key, job](RoundOutcome outcome) {
    done_.push_back({key, std::move(outcome.results), std::move(outcome.workers)});
    jobs_.erase(key);
    runtime_.scheduler().cancel_job(job);  // the job is spent: one round each
  });
  if (!s.is_ok()) {
    scheduler.cancel_job(job);
    return s;
  }
  jobs_[key] = job;
  return Status::ok();
}

Result<std::vector<BatchDone>> RuntimeBackend::collect(std::chrono::milliseconds max_wait) {
  const auto deadline = SteadyClock::now() + max_wait;
  while (done_.empty()) {
    const double left = std::chrono::duration<double>(deadline - SteadyClock::now()).count();
    MG_RETURN_IF_ERROR(runtime_.turn(std::max(0.0, left), settings_.stop_fd));
    if (runtime_.stopped() || left <= 0.0) break;
  }
  std::vector<BatchDone> out = std::move(done_);
  done_.clear();
  return out;
}

EvaluationMode RuntimeBackend::evaluation() const {
  return runtime_.scheduler().stand_in() ? EvaluationMode::kStandIn : EvaluationMode::kPhysics;
}

void RuntimeBackend::discard(std::uint64_t key) {
  auto it = jobs_.find(key);
  if (it != jobs_.end()) {
    runtime_.scheduler().cancel_job(it->second);
    jobs_.erase(it);
  }
  std::erase_if(done_, [key](const BatchDone& d) { return d.key == key; });
}

}  // namespace mg::coordinator
