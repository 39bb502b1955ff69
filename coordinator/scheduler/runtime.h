// The coordinator's event loop: a Scheduler driven by a CoordinatorTransport.
// Each turn sends what can be dispatched now (rounds submitted since the
// last turn), then waits (poll) for transport events, a stop request or the
// next lease deadline; feeds statuses, lost workers and results to the
// scheduler (whose round callbacks run here); expires leases; and
// dispatches and sends again. A batch that cannot be sent is revoked and
// re-queued.
//
// Thread rules: one thread runs turns; round callbacks run on it.
#pragma once

#include <functional>
#include <string>

#include "coordinator/scheduler/scheduler.h"
#include "coordinator/scheduler/transport.h"
#include "proto/status.h"

namespace mg::coordinator {

struct RunLimits {
  int stop_fd = -1;        // readable: stop (e.g. a signalfd for SIGTERM/SIGINT)
  double timeout_s = 0.0;  // > 0: give up after this long
};

class Runtime {
 public:
  // REQUIRES: `transport` outlives the runtime.
  Runtime(CoordinatorTransport& transport, SchedulerSettings settings);

  Scheduler& scheduler() { return scheduler_; }
  const Scheduler& scheduler() const { return scheduler_; }
  CoordinatorTransport& transport() { return transport_; }

  // One turn, waiting at most max_wait_s. Errors: the transport failed.
  Status turn(double max_wait_s, int stop_fd = -1);
  // Turns until done() holds. Errors: the transport failed, the stop fd
  // became readable (stopped() is then true), or the timeout passed; the
  // message says which.
  Status run_until(const std::function<bool()>& done, const RunLimits& limits);
  bool stopped() const { return stopped_; }
  std::uint64_t transport_problems() const { return transport_problems_; }
  // A line to the settings' log sink (if any).
  void log(const std::string& line) const;

 private:
  void send_dispatches();

  CoordinatorTransport& transport_;
  Scheduler scheduler_;
  std::function<void(const std::string&)> log_;
  bool stopped_ = false;
  std::uint64_t transport_problems_ = 0;
  std::vector<TransportEvent> events_;
};

}  // namespace mg::coordinator
