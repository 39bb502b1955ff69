// The worker's evaluator processes: N forks of the worker process, each
// evaluating one creature at a time (the determinism contract: ODE's
// process-global state is touched by one evaluation at a time), talking to
// the service over a socket pair (eval_pipe.h).
//
// start() forks. REQUIRES: the calling process has no threads besides the
// caller, so in particular no DDS participant exists yet (DDS runs threads,
// and forking a threaded process leaves locks held in the child).
//
// A child exits when its socket closes (the service ended or died; it also
// asks the kernel for SIGKILL when its parent dies). A child that dies
// (crash, OOM kill) is reported by collect() with its exit status; the pool
// goes on with the others.
//
// Thread rules: one thread uses a pool.
#pragma once

#include <sys/types.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "proto/eval_result.h"
#include "proto/status.h"
#include "worker/service/eval_pipe.h"

namespace mg::worker {

using EvalFunction = std::function<proto::EvalResult(const EvalJob&)>;

// The evaluation the worker runs: worker::evaluate_encoded on the job.
proto::EvalResult evaluate_job(const EvalJob& job);

class ProcessPool {
 public:
  // Errors: socketpair or fork failed (processes started so far are ended).
  static Result<std::unique_ptr<ProcessPool>> start(int processes, EvalFunction fn);
  ~ProcessPool();  // closes the sockets and reaps the children
  ProcessPool(const ProcessPool&) = delete;
  ProcessPool& operator=(const ProcessPool&) = delete;

  int size() const { return static_cast<int>(procs_.size()); }
  int alive() const;
  bool is_alive(int i) const { return procs_[index(i)].fd >= 0; }
  bool is_busy(int i) const { return procs_[index(i)].busy; }
  pid_t pid(int i) const { return procs_[index(i)].pid; }
  // Readable when a busy process has its result ready (or has died).
  int fd(int i) const { return procs_[index(i)].fd; }

  // REQUIRES: is_alive(i) && !is_busy(i). Errors: the process is gone
  // (it is then marked dead).
  Status submit(int i, const EvalJob& job);
  // Reads the result of a busy process (blocks until it is there). Errors:
  // the process died or sent garbage; it is then killed, reaped and marked
  // dead, and the message says how it ended.
  Result<proto::EvalResult> collect(int i);

 private:
  struct Proc {
    pid_t pid = -1;
    int fd = -1;
    bool busy = false;
  };
  ProcessPool() = default;
  static std::size_t index(int i) { return static_cast<std::size_t>(i); }
  std::string bury(int i);  // kills, reaps, closes; returns how it ended

  std::vector<Proc> procs_;
};

}  // namespace mg::worker
