#include "coordinator/experiment/step_writer.h"

#include <algorithm>
#include <iterator>
#include <utility>

namespace mg::coordinator {

StepWriter::StepWriter(Store& store, std::size_t max_queued, std::size_t max_group)
    : store_(store), max_queued_(max_queued), max_group_(std::max<std::size_t>(max_group, 1)) {
  if (max_queued_ > 0) thread_ = std::thread([this] { run(); });
}

StepWriter::~StepWriter() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void StepWriter::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  std::vector<StepRecord> group;
  for (;;) {
    changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, and everything is written
    const std::size_t n = std::min(queue_.size(), max_group_);
    group.assign(std::make_move_iterator(queue_.begin()), std::make_move_iterator(queue_.begin() + n));
    queue_.erase(queue_.begin(), queue_.begin() + n);
    writing_ = n;
    changed_.notify_all();  // room in the queue
    lock.unlock();
    Status s = store_.commit_steps(group);
    group.clear();
    lock.lock();
    writing_ = 0;
    if (s.is_ok()) {
      committed_ += n;
    } else {
      failure_ = std::move(s);
      failed_at_ = committed_;
      queue_.clear();  // they follow the rolled-back steps
    }
    changed_.notify_all();
  }
}

Status StepWriter::take_failure() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!failure_) return Status::ok();
  Status s = std::move(*failure_);
  failure_.reset();
  committed_ = pushed_;  // the dropped steps count as settled
  return s;
}

Status StepWriter::push(StepRecord record) {
  if (max_queued_ == 0) {
    const std::uint64_t seq = pushed_++;
    Status s = store_.commit_step(record);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!s.is_ok()) failed_at_ = seq;
    committed_ = pushed_;
    return s;
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return failure_.has_value() || queue_.size() < max_queued_; });
    if (!failure_) {
      queue_.push_back(std::move(record));
      ++pushed_;
      lock.unlock();
      changed_.notify_all();
      return Status::ok();
    }
  }
  return take_failure();
}

std::uint64_t StepWriter::dropped_from() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return failed_at_;
}

std::uint64_t StepWriter::committed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return committed_;
}

bool StepWriter::wait_for_commit(std::uint64_t seen, std::chrono::milliseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return committed_ > seen || failure_.has_value(); });
}

Status StepWriter::drain() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return failure_.has_value() || (queue_.empty() && writing_ == 0); });
  }
  return take_failure();
}

}  // namespace mg::coordinator
