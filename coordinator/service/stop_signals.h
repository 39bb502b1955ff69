// SIGINT and SIGTERM for a long-running process (`run`, `coordinator`,
// `worker`, `watch`): both are blocked and read through a non-blocking
// signalfd, so a signal is noticed where the process polls for it (the
// runtime's poll(), between commits) and never interrupts a transaction
// or a system call.
//
// REQUIRES: constructed before any other thread exists (DDS, the
// dashboard), so that every thread inherits the blocked mask; processes
// forked afterwards inherit it too and must set their own mask.
// The destructor reads what is pending (so a signal already noticed does
// not terminate the process), closes the descriptor and restores the
// previous mask.
//
// Thread rules: one thread (the one that constructed it).
#pragma once

#include <csignal>

namespace mg::coordinator {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // False when the mask or the signalfd could not be set up; then fd() is -1.
  bool ok() const { return fd_ >= 0; }
  // Readable while a signal is pending (poll it; stop_requested() reads it).
  int fd() const { return fd_; }
  // True once a signal arrived; reads what is pending and remembers it.
  bool stop_requested();
  // Waits up to `timeout_ms` for a signal; true once one arrived.
  bool wait(int timeout_ms);
  // "SIGTERM" or "SIGINT": the latest signal read (SIGINT before any).
  const char* name() const;
  // SIGINT or SIGTERM: the latest signal read (SIGINT before any), to pass on.
  int signal_number() const { return signal_ == 0 ? SIGINT : signal_; }

 private:
  sigset_t mask_{};
  sigset_t old_{};
  int fd_ = -1;
  int signal_ = 0;
};

}  // namespace mg::coordinator
