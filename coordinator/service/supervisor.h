// Supervision of `morphogrid run` (docs/cli.md "run", docs/runtime.md
// "Failure handling"): the coordinator part of the run is a child process
// that the original process, the supervisor, forks and starts again when
// it dies abnormally (killed by a signal that the supervisor did not ask
// for: SIGSEGV, SIGABRT, SIGBUS, SIGKILL from the OOM killer, ...). The
// coordinator resumes exactly from its database, so a restarted child ends
// with the digest of an undisturbed run.
//
// Why a process and not a thread or a handler: a crash inside a library
// (Cyclone DDS parsing a malformed discovery message) cannot be caught in
// the process it happens in; the supervisor holds no DDS participant and
// no thread, so nothing a peer sends can reach it, and fork() from it is
// safe (REQUIRES: called before any thread exists).
//
// Stop signals: SIGINT/SIGTERM reach the supervisor (a StopSignals, made
// before the first fork) and are passed on to the child, which stops after
// the commit in progress and exits 130 as an unsupervised run would; a
// clean exit status of the child (0, 1, 2, 130) is the supervisor's.
//
// Bound: at most max_restarts restarts in all, each after a backoff that
// doubles (first_backoff_s, 2x, 4x, ... up to max_backoff_s); one more
// abnormal death ends the run with exit 1, naming the signal.
//
// RestartLedger counts the restarts of the coordinator and of the local
// workers with the causes seen, in memory shared by the supervisor and
// every child (so the child that prints the summary knows what happened
// to its predecessors and the supervisor knows what its children saw).
//
// Thread rules: supervise() runs on the only thread of the supervisor;
// RestartLedger's counters are atomics (any process, any thread).
#pragma once

#include <sys/types.h>

#include <array>
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "coordinator/service/stop_signals.h"

namespace mg::coordinator {

// How a process ended, for messages: "SIGSEGV", "exit status 3".
std::string death_text(int wait_status);

// Deaths by cause: index 0 a process that exited (any status), 1..64 the
// signal that killed it.
inline constexpr int kDeathCauses = 65;

struct RestartCounts {
  int coordinator_restarts = 0;
  int worker_restarts = 0;
  std::array<int, kDeathCauses> coordinator_deaths{};
  std::array<int, kDeathCauses> worker_deaths{};
};

// "restarts: coordinator 1 (SIGSEGV x1), workers 2 (SIGKILL x1, exit x1)":
// each count, then in parentheses how the processes died (a death that
// used up the budget is a cause without a restart).
std::string restart_summary(const RestartCounts& counts);

class RestartLedger {
 public:
  // Shared anonymous memory: children forked afterwards write to the same
  // counters. Errors: mmap failed (then nullptr).
  static std::unique_ptr<RestartLedger> create();
  ~RestartLedger();
  RestartLedger(const RestartLedger&) = delete;
  RestartLedger& operator=(const RestartLedger&) = delete;

  void coordinator_died(int wait_status, bool restarted);
  void worker_died(int wait_status, bool restarted);
  RestartCounts counts() const;

 private:
  struct Shared {
    std::atomic<int> coordinator_restarts;
    std::atomic<int> worker_restarts;
    std::array<std::atomic<int>, kDeathCauses> coordinator_deaths;
    std::array<std::atomic<int>, kDeathCauses> worker_deaths;
  };
  explicit RestartLedger(Shared* shared) : shared_(shared) {}
  Shared* shared_;
};

struct SupervisorOptions {
  int max_restarts = 5;         // restarts of the child in all (>= 0)
  double first_backoff_s = 0.5;  // wait before the first restart; doubles each time
  double max_backoff_s = 8.0;
  int exit_stopped = 130;       // when a stop signal came while no child ran
  int exit_failure = 1;         // the budget is used up, or fork failed
};

// Runs `child_main` in a child process (its return value is the child's
// exit status), restarting it as described above; returns the exit status
// for the supervisor. `say` prints a progress line (on standard error).
// The child has PR_SET_PDEATHSIG(SIGKILL): it never outlives the
// supervisor.
int supervise(const std::function<int()>& child_main, StopSignals& signals, RestartLedger& ledger,
              const SupervisorOptions& options, const std::function<void(const std::string&)>& say);

// Waits (up to timeout_s) until no process holds the write lock of the
// database at `path` (Store::open's flock): the coordinator child of a
// supervisor that was just SIGKILLed dies a moment after it. True when
// free (or no such file).
bool wait_for_database_unlocked(const std::string& path, double timeout_s);

}  // namespace mg::coordinator
