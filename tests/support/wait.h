// Waiting in tests: for a condition, for a gate another thread opens, for
// a thread to block. Every wait has a deadline; reaching it means a fault
// (a test asserts on the returned false).
#pragma once

#include <sys/types.h>

#include <condition_variable>
#include <functional>
#include <mutex>

namespace mg::testing {

// Checks `cond` every 5 ms until it holds (true) or timeout_s seconds pass
// (false; `cond` is checked once more at the deadline).
bool wait_for(const std::function<bool()>& cond, double timeout_s);

// A one-shot hand-off between threads: wait() returns once some thread
// has called open(). Thread-safe.
class Gate {
 public:
  void open();
  bool is_open() const;
  // True once the gate is open; false if timeout_s seconds pass first.
  bool wait(double timeout_s) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable opened_;
  bool open_ = false;
};

// The calling thread's kernel thread id.
pid_t current_thread_id();
// Whether thread `tid` of this process is asleep in the kernel (state S
// in /proc: waiting for a lock, a condition variable, I/O) rather than
// running. False for a thread that does not exist.
bool thread_is_blocked(pid_t tid);

}  // namespace mg::testing
