// Local worker processes for `morphogrid run` (docs/cli.md "run"): N
// `morphogrid worker --procs 1` processes started from /proc/self/exe on a
// loopback-only DDS domain of this run's own.
//
// Isolation: each run draws a session number; its DDS domain id is
// kRunFirstDomain + session % kRunDomainCount (210..229, clear of the ids
// the tests and benchmarks use) and every participant of the run (the coordinator
// side and its workers) carries the discovery tag "mg-run-<session hex>",
// so two runs on one machine never see each other even when their domain
// ids are equal. The DDS configuration is deploy/dds/loopback.xml embedded
// in the binary (loopback_dds_config), so `run` works from any directory
// and whatever CYCLONEDDS_URI says; workers get it as CYCLONEDDS_URI
// (inline XML).
//
// Lifetime: the workers form one process group of their own (so a Ctrl-C
// on the terminal reaches only `run`, which stops them itself) and each
// has PR_SET_PDEATHSIG(SIGKILL) set, as have their evaluator processes:
// when `run` dies, even by SIGKILL, they die with it. stop() (also the
// destructor) sends SIGTERM, waits up to its grace period, then SIGKILLs
// the group. The coordinator of `run` is itself a child of a supervisor
// (supervisor.h) that starts it again when it crashes; its workers die
// with it and the new one starts its own.
//
// Restarts: a worker that ends, whether it exits or is killed by a signal
// (SIGSEGV, SIGKILL, ...), is started again, up to max_restarts times per
// worker. The k-th restart of a worker waits first_backoff_s * 2^(k-1),
// at most max_backoff_s (0.25, 0.5, 1, 2, 4, 4, ... s by default), without
// holding up the caller: check() starts it once the time has come. With
// the defaults a worker that dies as soon as it starts is retried for
// about half a minute (a storm of crashes caused by a peer may last that
// long), while a worker that keeps failing for a reason of its own still
// ends the run within that time.
//
// Thread rules: one thread, and it must be the thread that lives as long
// as the workers (PR_SET_PDEATHSIG follows the thread that forked).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "proto/status.h"

namespace mg::coordinator {

inline constexpr std::uint32_t kRunFirstDomain = 210;
inline constexpr std::uint32_t kRunDomainCount = 20;

// deploy/dds/loopback.xml (its <CycloneDDS> element) with
// <Discovery><Tag>tag</Tag></Discovery> added (none for an empty tag).
// REQUIRES: tag holds no '<', '>' or '&'.
std::string loopback_dds_config(std::string_view discovery_tag);

struct LocalSession {
  std::uint64_t session = 0;
  std::uint32_t domain = 0;  // kRunFirstDomain + session % kRunDomainCount
  std::string tag;           // "mg-run-<16 hex digits of session>"
  std::string config;        // loopback_dds_config(tag)
};
LocalSession make_local_session(std::uint64_t session);

struct LocalWorkerOptions {
  int count = 1;                      // >= 1
  int max_restarts = 10;              // per worker, however it ended
  double first_backoff_s = 0.25;      // before a worker's first restart; doubles each time
  double max_backoff_s = 4.0;
  double grace_s = 3.0;               // stop(): SIGTERM, then SIGKILL after this long
  std::string exe = "/proc/self/exe";  // the morphogrid binary
  std::string security;               // passed on as --security; empty: none
  // Told of every worker that ended (not of those stop() ends): its name,
  // its waitpid status, its restarts so far (this one included) and
  // whether it will be restarted. May be empty.
  std::function<void(const std::string& name, int wait_status, int restarts, bool restarted)> on_death;
};

class LocalWorkers {
 public:
  // Starts the workers ("local-1" ... "local-N"). Errors: fork failed
  // (kInternal naming errno); the workers already started are stopped.
  static Result<std::unique_ptr<LocalWorkers>> start(const LocalSession& session, LocalWorkerOptions options);
  ~LocalWorkers();
  LocalWorkers(const LocalWorkers&) = delete;
  LocalWorkers& operator=(const LocalWorkers&) = delete;

  // Reaps workers that ended and starts them again once their backoff has
  // passed, up to max_restarts each. Errors: a worker ended more often
  // than that (kInternal naming it and how it last ended); call stop() then.
  Status check();
  // Stops every worker (idempotent).
  void stop();

  pid_t process_group() const { return group_; }
  std::vector<pid_t> pids() const;
  int restarts() const { return restarts_; }

 private:
  struct Worker {
    std::string name;
    pid_t pid = -1;  // -1: not running (waiting for its restart, or stopped)
    int restarts = 0;
    bool pending = false;  // to be started at restart_at
    std::chrono::steady_clock::time_point restart_at;
  };
  // A worker that ended: counts it and schedules its restart.
  Status ended(Worker& w, int wait_status);
  LocalWorkers(const LocalSession& session, LocalWorkerOptions options);
  Status spawn(Worker& w);

  LocalWorkerOptions options_;
  std::vector<std::string> env_;  // "KEY=value", CYCLONEDDS_URI replaced
  std::uint32_t domain_ = 0;
  pid_t parent_ = -1;
  pid_t group_ = 0;
  std::vector<Worker> workers_;
  int restarts_ = 0;
};

}  // namespace mg::coordinator
