// The worker service (`morphogrid worker`, docs/runtime.md): announces the
// worker with its capacity, takes the batches the coordinator sends to its
// partition, spreads their creatures over the evaluator processes (one
// creature at a time each, in batch order), and publishes one result per
// batch as soon as all its creatures are done.
//
// State: nothing beyond the batches in hand. The worker can be killed at
// any instant; the coordinator's leases re-issue what it held.
//
// Errors are answers, not crashes: a batch that does not decode, is for
// another worker, another protocol or another mode gets an error result
// naming the problem; a creature whose genome does not decode is an invalid
// result (Failure::kInvalidGenome, with the decoder's message); an
// evaluator process that dies turns its batch into an error result (the
// coordinator re-issues it elsewhere) and the worker goes on with the
// processes it has left.
//
// Stop: when stop_fd becomes readable the worker drains: it announces
// "draining" (no new work), finishes the batches in hand within
// drain_timeout_s, withdraws its status and returns. Batches arriving while
// draining are dropped unstarted (the coordinator re-issues them when the
// status is withdrawn). stop_fd readable again (a second SIGTERM) abandons
// the batches in hand at once.
//
// Thread rules: run() on one thread; the transport's listeners only make
// its notify fd readable.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <list>
#include <string>
#include <vector>

#include "proto/idl/messages.h"
#include "proto/rejections.h"
#include "proto/status.h"
#include "worker/service/process_pool.h"
#include "worker/service/transport.h"

namespace mg::worker {

struct WorkerSettings {
  std::string worker_id;  // unique per incarnation (make_worker_id)
  std::string name;
  std::string host;
  std::string version;
  std::uint32_t capacity = 0;  // batches held at once; 0: processes + 1
  bool stand_in = false;       // BENCHMARK MODE (stand_in.h): no evaluator processes
  double drain_timeout_s = 60.0;
  std::function<void(const std::string&)> log;  // may be empty
  bool log_batches = false;  // a log line per batch accepted and per result published
};

// "<name>.<host>.<pid>.<16 hex digits from the system's random source>".
std::string make_worker_id(const std::string& name, const std::string& host);

struct WorkerCounters {
  std::uint64_t batches_done = 0;      // results published (errors included)
  std::uint64_t creatures_done = 0;
  std::uint64_t batches_rejected = 0;  // error results for malformed or misdirected batches
  std::uint64_t batches_failed = 0;    // error results because an evaluator process died
  std::uint64_t batches_dropped = 0;   // unstarted or abandoned at stop
};

class WorkerService {
 public:
  // REQUIRES: `pool` is non-null unless settings.stand_in; the transport and
  // the pool outlive the service.
  WorkerService(WorkerTransport& transport, ProcessPool* pool, WorkerSettings settings);

  // Serves until stopped (see above). Errors: the transport failed, or
  // every evaluator process died.
  Status run(int stop_fd);

  const WorkerCounters& counters() const { return counters_; }
  // Batches refused by kind (proto/rejections.h): malformed, oversized,
  // protocol, wrong_worker, mode_mismatch. Each still gets an error result.
  const proto::RejectionLedger& rejections() const { return rejections_; }
  proto::WorkerStatus status() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Slot {
    std::size_t tournament = 0;
    std::size_t creature = 0;
  };
  struct Held {
    proto::BatchAssignment batch;
    std::vector<Slot> slots;                    // creatures in batch order
    std::vector<proto::CreatureResult> results;
    std::size_t next = 0;     // next slot to start
    std::size_t finished = 0;
    int running = 0;
    std::string error;        // set when an evaluator died on one of its creatures
    Clock::time_point received;
    std::int64_t eval_ns = 0;
  };
  struct Running {
    Held* held = nullptr;
    std::size_t slot = 0;
    Clock::time_point started;
  };

  void log(const std::string& line) const;
  Status accept(IncomingBatch incoming);
  Status publish(proto::BatchResult result);
  void start_work();
  Status collect(int proc);
  Status finish_ready();

  WorkerTransport& transport_;
  ProcessPool* pool_;
  WorkerSettings settings_;
  WorkerCounters counters_;
  proto::RejectionLedger rejections_;  // the first of each kind is logged
  std::list<Held> held_;
  std::vector<Running> running_;
  bool draining_ = false;
  bool status_dirty_ = true;
};

}  // namespace mg::worker
