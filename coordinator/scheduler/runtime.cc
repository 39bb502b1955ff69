#include "coordinator/scheduler/runtime.h"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <type_traits>

namespace mg::coordinator {

Runtime::Runtime(CoordinatorTransport& transport, SchedulerSettings settings)
    : transport_(transport), scheduler_(settings), log_(settings.log) {}

void Runtime::log(const std::string& line) const {
  if (log_) log_(line);
}

void Runtime::send_dispatches() {
  // Sending can fail (the worker vanished between its last event and now):
  // such batches are revoked, which may make more dispatches possible.
  for (int pass = 0; pass < 2; ++pass) {
    bool failed = false;
    for (const Dispatch& d : scheduler_.dispatch(SteadyClock::now())) {
      const Status s = transport_.send_batch(*d.batch);
      if (!s.is_ok()) {
        scheduler_.send_failed(d.batch->batch_id, d.batch->attempt, s.message());
        failed = true;
      }
    }
    if (!failed) break;
  }
}

Status Runtime::turn(double max_wait_s, int stop_fd) {
  // Rounds submitted since the last turn go out before waiting.
  send_dispatches();
  // Wait no longer than the next lease deadline.
  double wait_s = std::max(0.0, max_wait_s);
  if (const auto deadline = scheduler_.next_deadline()) {
    const double until = std::chrono::duration<double>(*deadline - SteadyClock::now()).count();
    wait_s = std::clamp(until, 0.0, wait_s);
  }
  pollfd fds[2] = {{transport_.notify_fd(), POLLIN, 0}, {stop_fd, POLLIN, 0}};
  const nfds_t nfds = stop_fd >= 0 ? 2 : 1;
  const int timeout_ms = static_cast<int>(std::ceil(wait_s * 1000.0));
  if (poll(fds, nfds, timeout_ms) < 0 && errno != EINTR) {
    return Status::internal(std::string("poll: ") + std::strerror(errno));
  }
  if (nfds == 2 && (fds[1].revents & (POLLIN | POLLHUP)) != 0) stopped_ = true;

  events_.clear();
  MG_RETURN_IF_ERROR(transport_.take_events(events_));
  const SteadyTime now = SteadyClock::now();
  for (const TransportEvent& event : events_) {
    std::visit(
        [&](const auto& e) {
          using T = std::decay_t<decltype(e)>;
          if constexpr (std::is_same_v<T, proto::WorkerStatus>) {
            scheduler_.worker_status(e, now);
          } else if constexpr (std::is_same_v<T, WorkerLost>) {
            scheduler_.worker_lost(e.worker_id, now);
          } else if constexpr (std::is_same_v<T, proto::BatchResult>) {
            scheduler_.result(e, now);
          } else if constexpr (std::is_same_v<T, TransportRefusal>) {
            scheduler_.refused(e.message, e.kind, e.detail);
          } else {
            ++transport_problems_;
            log("transport: " + e.message);
          }
        },
        event);
  }
  scheduler_.expire(now);
  send_dispatches();
  return Status::ok();
}

Status Runtime::run_until(const std::function<bool()>& done, const RunLimits& limits) {
  const SteadyTime start = SteadyClock::now();
  while (!done()) {
    double wait_s = 0.5;
    if (limits.timeout_s > 0.0) {
      const double left =
          limits.timeout_s - std::chrono::duration<double>(SteadyClock::now() - start).count();
      if (left <= 0.0) {
        return Status::internal("timed out after " + std::to_string(limits.timeout_s) + " s");
      }
      wait_s = std::min(wait_s, left);
    }
    MG_RETURN_IF_ERROR(turn(wait_s, limits.stop_fd));
    if (stopped_) return Status::internal("stopped");
  }
  return Status::ok();
}

}  // namespace mg::coordinator
