#include <algorithm>

#include "coordinator/experiment/backend.h"

namespace mg::coordinator {

InProcessBackend::InProcessBackend(Evaluator& evaluator, std::string worker_name, std::size_t capacity)
    : evaluator_(evaluator), worker_(std::move(worker_name)), capacity_(capacity) {
  MG_ASSERT(capacity_ >= 1, "InProcessBackend needs a capacity of at least 1");
}

std::size_t InProcessBackend::free_slots() const {
  return queue_.size() >= capacity_ ? 0 : capacity_ - queue_.size();
}

Status InProcessBackend::submit(std::uint64_t key, RoundPlan& plan) {
  if (free_slots() == 0) return Status::internal("in-process backend: no free slot");
  queue_.emplace_back(key, take_batch(plan));
  return Status::ok();
}

Result<std::vector<BatchDone>> InProcessBackend::collect(std::chrono::milliseconds) {
  std::vector<BatchDone> out;
  if (queue_.empty()) return out;
  auto [key, batch] = std::move(queue_.front());
  queue_.pop_front();
  BatchDone done;
  done.key = key;
  done.workers = {worker_};
  done.results = evaluator_.evaluate(batch);
  if (done.results.ok()) evaluations_ += done.results->size();
  out.push_back(std::move(done));
  return out;
}

void InProcessBackend::discard(std::uint64_t key) {
  queue_.erase(std::remove_if(queue_.begin(), queue_.end(), [&](const auto& q) { return q.first == key; }),
               queue_.end());
}

}  // namespace mg::coordinator
