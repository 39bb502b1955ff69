// StepWriter: commits a runner's steps to the store on a thread of its
// own, so that the runner applies step N+1 of its grounds while step N is
// being written (docs/runtime.md, "Commit pipeline").
//
// - Order: steps are committed in the order they were pushed.
// - Atomicity: a step is never split; when several steps are waiting, the
//   writer commits all of them (at most max_group) in one transaction
//   (group commit: Store::commit_steps), all or none. A ground's state row
//   always matches its evaluations, so a process killed at any instant
//   restarts from a consistent database, as with one step per transaction.
// - Backpressure: push() blocks while max_queued steps wait.
// - Failure: a failed commit rolls its whole group back; that step and
//   every step pushed after it are dropped, and the error is returned once
//   by the next push(), drain() or take_failure(); the writer then accepts
//   steps again (the caller reloads what was dropped from the database).
// - max_queued == 0: no thread; push() commits the step before it returns.
//
// Thread rules: one thread (the runner's) calls every method.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "coordinator/store/store.h"
#include "proto/status.h"

namespace mg::coordinator {

class StepWriter {
 public:
  // REQUIRES: store (read-write) outlives the writer.
  explicit StepWriter(Store& store, std::size_t max_queued = kDefaultQueued, std::size_t max_group = kDefaultGroup);
  // Commits what is queued, then stops the thread.
  ~StepWriter();
  StepWriter(const StepWriter&) = delete;
  StepWriter& operator=(const StepWriter&) = delete;

  static constexpr std::size_t kDefaultQueued = 32;
  static constexpr std::size_t kDefaultGroup = 16;

  // Queues one step (sequence number pushed() - 1). Blocks while
  // max_queued steps wait. Returns an earlier commit's failure, if any,
  // instead of queuing.
  Status push(StepRecord record);
  // Steps pushed so far, and committed so far (a prefix of them).
  std::uint64_t pushed() const { return pushed_; }
  std::uint64_t committed() const;
  // Waits until committed() > `seen` or `timeout` passes; true when it did.
  bool wait_for_commit(std::uint64_t seen, std::chrono::milliseconds timeout) const;
  // Waits until everything pushed is committed, or a commit failed (its
  // error, once).
  Status drain();
  // A failure not yet reported (then cleared), or ok.
  Status take_failure();
  // Sequence number of the first step that was dropped by the latest
  // failure (valid after a failure was reported).
  std::uint64_t dropped_from() const;

 private:
  void run();

  Store& store_;
  const std::size_t max_queued_;
  const std::size_t max_group_;
  std::uint64_t pushed_ = 0;          // runner thread only

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::deque<StepRecord> queue_;      // waiting, in order
  std::size_t writing_ = 0;           // taken by the thread, being committed
  std::uint64_t committed_ = 0;       // under mutex_
  std::optional<Status> failure_;     // under mutex_
  std::uint64_t failed_at_ = 0;       // sequence number of the first dropped step
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace mg::coordinator
