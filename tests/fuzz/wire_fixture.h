// The receivers fuzz_wire hands its messages to, shared with the seed
// corpus generator (make_seeds.cc) so that the seeds are messages these
// receivers take as valid:
//   - a coordinator: a Runtime over an in-memory transport with one
//     announced worker (kWorkerId, capacity 2, session kSession) holding
//     both batches of one round (2 tournaments of 3 creatures, batches of at
//     most 3 creatures: batch ids 1 and 2, attempt 1);
//   - a worker: a WorkerService in the benchmark stand-in mode (no
//     evaluator processes), given one batch per run;
//   - a submission desk over a Runner and a store in a temporary
//     directory.
// Every input gets fresh receivers, so a crash reproduces from its input
// alone, except for the desk's runner and store: making a store costs
// about a hundred times what the rest of an input does, so one is shared
// by the inputs of a process and replaced after kDeskExperiments accepted
// submissions (the desk itself, which remembers replies, is per input).
#pragma once

#include <sys/eventfd.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/experiment/submissions.h"
#include "coordinator/scheduler/runtime.h"
#include "coordinator/store/store.h"
#include "proto/idl/messages.h"
#include "tests/fuzz/fuzz_check.h"
#include "worker/service/service.h"

namespace mg::fuzz {

// The message a selector byte picks (fuzz_wire.cc).
enum class Message : std::uint8_t {
  kWorkerStatus = 0,
  kBatch,
  kBatchResult,
  kGroundStatus,
  kPromotion,
  kCoordinatorStatus,
  kSubmission,
  kCancel,
  kSubmissionReply,
  kCancelReply,
  kCount,
};

inline constexpr const char* kWorkerId = "fuzz.host.1.00000000000000aa";
inline constexpr std::uint64_t kSession = 42;
inline constexpr std::uint32_t kCapacity = 2;

inline proto::WorkerStatus fixture_worker_status() {
  proto::WorkerStatus s;
  s.worker_id = kWorkerId;
  s.name = "fuzz";
  s.host = "host";
  s.pid = 1;
  s.version = "fuzz";
  s.processes = kCapacity;
  s.capacity = kCapacity;
  s.free_capacity = kCapacity;
  return s;
}

inline coordinator::SchedulerSettings fixture_scheduler_settings() {
  coordinator::SchedulerSettings s;
  s.session = kSession;
  s.limits.max_creatures = 3;
  return s;
}

// Two tournaments of three creatures; genome bytes the scheduler passes on
// without decoding.
inline coordinator::RoundWork fixture_round() {
  coordinator::RoundWork w;
  w.ground = 0;
  w.round = 0;
  w.batch.task.eval_seconds = 1.0;
  for (int t = 0; t < 2; ++t) {
    for (int i = 0; i < 3; ++i) {
      w.batch.items.push_back({std::vector<std::uint8_t>{static_cast<std::uint8_t>(t), static_cast<std::uint8_t>(i)},
                               100u + static_cast<unsigned>(t)});
    }
    w.tournaments.push_back({t, 3});
  }
  return w;
}

class EventFd {
 public:
  explicit EventFd(unsigned initial) : fd_(eventfd(initial, EFD_NONBLOCK | EFD_CLOEXEC)) {
    if (fd_ < 0) fail("eventfd failed");
  }
  ~EventFd() { ::close(fd_); }
  EventFd(const EventFd&) = delete;
  EventFd& operator=(const EventFd&) = delete;
  int fd() const { return fd_; }
  void signal() const { (void)!eventfd_write(fd_, 1); }

 private:
  int fd_;
};

// Events in, batches out; always readable (the runtime never waits).
class FuzzCoordinatorTransport : public coordinator::CoordinatorTransport {
 public:
  int notify_fd() const override { return notify_.fd(); }
  void push(coordinator::TransportEvent e) { events_.push_back(std::move(e)); }
  Status take_events(std::vector<coordinator::TransportEvent>& out) override {
    for (auto& e : events_) out.push_back(std::move(e));
    events_.clear();
    return Status::ok();
  }
  Status send_batch(const proto::BatchAssignment& batch) override {
    sent.push_back(batch);
    return Status::ok();
  }
  Status publish_ground_status(const proto::GroundStatus&) override { return Status::ok(); }
  Status publish_promotion(const proto::PromotionEvent&) override { return Status::ok(); }

  std::vector<proto::BatchAssignment> sent;

 private:
  EventFd notify_{1};
  std::vector<coordinator::TransportEvent> events_;
};

class CoordinatorFixture {
 public:
  CoordinatorFixture() {
    transport.push(fixture_worker_status());
    const coordinator::JobId job = runtime.scheduler().add_job("fuzz");
    const Status s = runtime.scheduler().submit(job, fixture_round(), [this](coordinator::RoundOutcome o) {
      ++outcomes;
      outcome = std::move(o);
    });
    if (!s.is_ok()) fail("fixture round refused: " + s.to_string());
    turn();
    if (transport.sent.size() != 2) fail("fixture: the worker did not get both batches");
  }

  // One turn of the runtime: what it does when the transport has events.
  void turn() {
    const Status s = runtime.turn(0.0);
    if (!s.is_ok()) fail("Runtime::turn failed: " + s.to_string());
  }

  FuzzCoordinatorTransport transport;
  coordinator::Runtime runtime{transport, fixture_scheduler_settings()};
  int outcomes = 0;  // round callbacks called
  std::optional<coordinator::RoundOutcome> outcome;
};

// Hands the service its one batch, then asks it to stop.
class FuzzWorkerTransport : public worker::WorkerTransport {
 public:
  int notify_fd() const override { return notify_.fd(); }
  int stop_fd() const { return stop_.fd(); }
  Status take_batches(std::vector<worker::IncomingBatch>& out) override {
    if (pending.empty()) return Status::ok();
    for (auto& b : pending) out.push_back(std::move(b));
    pending.clear();
    stop_.signal();
    return Status::ok();
  }
  Status publish_status(const proto::WorkerStatus&) override { return Status::ok(); }
  Status publish_result(const proto::BatchResult& result) override {
    results.push_back(result);
    return Status::ok();
  }
  Status withdraw_status(const proto::WorkerStatus&) override { return Status::ok(); }

  std::vector<worker::IncomingBatch> pending;
  std::vector<proto::BatchResult> results;

 private:
  EventFd notify_{1};
  EventFd stop_{0};
};

inline worker::WorkerSettings fixture_worker_settings() {
  worker::WorkerSettings s;
  s.worker_id = kWorkerId;
  s.name = "fuzz";
  s.host = "host";
  s.version = "fuzz";
  s.capacity = kCapacity;
  s.stand_in = true;
  s.drain_timeout_s = 1.0;
  return s;
}

// The backend of the desk's runner never evaluates: the fuzz target
// submits and cancels, it does not run experiments.
class NoEvaluator : public coordinator::Evaluator {
 public:
  Result<std::vector<proto::EvalResult>> evaluate(const coordinator::EvalBatch&) override {
    return Status::internal("fuzz: no evaluation");
  }
};

inline constexpr int kDeskExperiments = 64;

class DeskFixture {
 public:
  DeskFixture() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "mg-fuzz-desk-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) fail("mkdtemp failed");
    dir_ = tmpl;
    auto store = coordinator::Store::open((dir_ / "desk.db").string(), coordinator::Store::Mode::kReadWrite,
                                          coordinator::Store::Sync::kNormal);
    if (!store.ok()) fail("fixture store: " + store.status().to_string());
    store_ = std::move(store).value();
    coordinator::RunnerOptions options;
    options.commit_queue = 0;  // no writer thread: every input runs alike
    runner_ = std::make_unique<coordinator::Runner>(*store_, backend_, options);
  }
  ~DeskFixture() {
    runner_.reset();
    store_.reset();
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
  DeskFixture(const DeskFixture&) = delete;
  DeskFixture& operator=(const DeskFixture&) = delete;

  coordinator::Runner& runner() { return *runner_; }
  // The process's fixture, made on first use.
  static DeskFixture& shared() {
    if (!slot()) slot() = std::make_unique<DeskFixture>();
    return *slot();
  }
  // Between inputs (nothing may hold the runner): a fixture that holds
  // kDeskExperiments is replaced.
  static void renew_if_full() {
    if (slot() && slot()->accepted >= kDeskExperiments) slot().reset();
  }
  int accepted = 0;  // submissions stored

 private:
  static std::unique_ptr<DeskFixture>& slot() {
    static std::unique_ptr<DeskFixture> fixture;
    return fixture;
  }

  std::filesystem::path dir_;
  NoEvaluator evaluator_;
  coordinator::InProcessBackend backend_{evaluator_, "fuzz"};
  std::unique_ptr<coordinator::Store> store_;
  std::unique_ptr<coordinator::Runner> runner_;
};

}  // namespace mg::fuzz
