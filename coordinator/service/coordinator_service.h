// The coordinator process, as `morphogrid run` and `morphogrid
// coordinator` both run it (docs/runtime.md, docs/cli.md "run"): the
// database, the dashboard, the evaluation side (DDS workers that announce
// themselves, local worker processes of its own, or an evaluator in this
// process), the experiment runner with its events published on DDS, the
// attached work, and `submit`/`cancel` requests.
//
// Order of use: open(); exactly one of start_dds(), start_local_workers()
// and evaluate_in_process(); attach(); optionally open_submissions(); then
// run() or serve(); shut_down() (also the destructor).
//
// Errors name what failed: a bad --http address is kInvalidArgument, a
// database that does not open keeps the store's code, DDS and fork
// failures are kInternal/kIoError as their parts report them.
//
// Thread rules: one thread. The dashboard serves on a thread of its own
// and reads only the database (read-only) and the live-worker snapshot.
// REQUIRES: a StopSignals exists before open(), so the dashboard's and
// DDS's threads inherit the blocked signal mask.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/dashboard/dashboard.h"
#include "coordinator/evolution/evaluator.h"
#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/scheduler/runtime.h"
#include "coordinator/scheduler/runtime_backend.h"
#include "coordinator/service/attach.h"
#include "coordinator/service/dashboard_wiring.h"
#include "coordinator/service/live_workers.h"
#include "coordinator/service/local_workers.h"
#include "coordinator/service/submission_service.h"
#include "coordinator/store/store.h"
#include "coordinator/transport/dds_coordinator_transport.h"
#include "proto/status.h"

namespace mg::coordinator {

struct ServiceSettings {
  std::string db_path;                      // created if new
  Store::Sync sync = Store::Sync::kFull;
  std::string http;                         // "ADDR:PORT": serve the dashboard; empty: none
  std::size_t max_running_grounds = kDefaultMaxRunningGrounds;  // RunnerOptions::max_running_grounds
  bool dashboard_live_workers = true;       // false: the dashboard shows the store's workers rows
  ReplayJsonFunction replay;                // the dashboard's replay panel; may be empty
  // DDS Security: an identity directory (proto/security_identity.h) for
  // every participant of this process and of its local workers; empty: none.
  std::string security;
  // Test hooks of `run`: MG_TEST_PAUSE_IN_COMMIT=N makes the Nth step
  // commit print "paused inside commit N" on stderr and sleep inside its
  // transaction for MG_TEST_PAUSE_SECONDS (default 60);
  // MG_TEST_CRASH_IN_COMMIT=N makes the Nth step commit of this process
  // print "crashing inside commit N" and raise SIGSEGV inside its
  // transaction (no core file), so that commit is lost as in a real crash.
  bool commit_pause_hook = false;
};

// The evaluation side over DDS.
struct DdsSettings {
  std::uint32_t domain = kDefaultDomain;
  std::string config;           // a Cyclone DDS configuration; empty: CYCLONEDDS_URI
  SchedulerSettings scheduler;
  int stop_fd = -1;             // readable: the runner's waits return at once (StopSignals::fd)
};

// What serve() runs for.
struct ServeLimits {
  std::size_t min_workers = 0;  // wait for this many usable workers before the first batch
  double timeout_s = 0.0;       // > 0: give up after this long (the wait for workers included)
  bool serve = false;           // when idle, wait for requests until stopped instead of returning
  int stop_fd = -1;             // readable: stop after the commit in progress
};

struct ServeOutcome {
  Status status = Status::ok();  // the runtime's, the runner's or the requests' first failure
  double seconds = 0.0;          // from the start of scheduling (after min_workers) to the end
  bool timed_out = false;        // timeout_s passed with work left
};

class CoordinatorService {
 public:
  using EventObserver = std::function<void(const RunnerEvent& event)>;
  using PublishFailure = std::function<void(const RunnerEvent& event, const Status& failure)>;

  // Starts the dashboard first (so a bad address changes nothing), then
  // opens the database read-write.
  static Result<std::unique_ptr<CoordinatorService>> open(ServiceSettings settings);
  ~CoordinatorService();
  CoordinatorService(const CoordinatorService&) = delete;
  CoordinatorService& operator=(const CoordinatorService&) = delete;

  Store& store() { return *store_; }

  // Evaluation by whatever workers announce themselves on settings.domain.
  Status start_dds(DdsSettings settings);
  // `count` >= 1 local worker processes on a loopback session of their own
  // (local_workers.h), then start_dds() on it. REQUIRES: this process has
  // no DDS participant yet (the workers are forked first). `on_worker_death`
  // (may be empty) is told of every worker that ended (LocalWorkerOptions::on_death).
  Status start_local_workers(int count, int stop_fd,
                             std::function<void(const std::string&, int, int, bool)> on_worker_death = {});
  // Evaluation in this process. REQUIRES: `evaluator` outlives the service.
  void evaluate_in_process(Evaluator& evaluator);

  // The local session (start_local_workers), else nullptr.
  const LocalSession* local_session() const { return session_ ? &*session_ : nullptr; }
  // The DDS runtime (start_dds, start_local_workers), else nullptr.
  Runtime* runtime() { return runtime_.get(); }

  // Makes the runner and attaches the work (attach.h). Every runner event
  // goes to `observer` (may be empty), then, with DDS, is published
  // (publish.h); a failed publication goes to `on_publish_failure` (may be
  // empty). REQUIRES: an evaluation side was started; called once.
  Result<std::vector<std::int64_t>> attach(const std::vector<Topology>& topologies, AttachScope scope,
                                           const std::function<void(const AttachedExperiment&)>& on_attached,
                                           EventObserver observer, PublishFailure on_publish_failure);
  // The attached experiments, and those accepted from `submit` since.
  const std::vector<std::int64_t>& experiments() const { return experiments_; }
  Runner& runner() { return *runner_; }

  // Every message refused so far (proto/rejections.h), by type and kind:
  // worker statuses and results (the DDS runtime's), submissions and
  // cancels. Empty without DDS.
  std::vector<proto::RejectionCount> rejections() const;

  // Answers `submit`/`cancel` requests on `domain` from now on.
  // REQUIRES: after attach().
  Status open_submissions(std::uint32_t domain, SubmissionService::Log log);

  // Runs the work until it is done or `should_stop` (asked between
  // commits) says so, tending the workers and requests meanwhile. Errors:
  // the runner's first, else a local worker that keeps dying (kInternal)
  // or the requests' (DDS).
  Status run(const std::function<bool()>& should_stop);
  // `morphogrid coordinator`: run() within `limits`, then with
  // limits.serve idles for requests until stopped.
  // REQUIRES: start_dds() or start_local_workers().
  ServeOutcome serve(const ServeLimits& limits);

  // Stops the dashboard and the local workers (idempotent).
  void shut_down();

 private:
  CoordinatorService() = default;
  // Updates the live workers, restarts local workers that exited, answers
  // requests. Errors as run()'s.
  Status tend();

  LiveWorkers live_;  // before the dashboard, which reads it
  LiveRejections live_rejections_;  // likewise
  std::unique_ptr<Dashboard> dashboard_;
  std::unique_ptr<Store> store_;
  // Publishes the coordinator's status (coordinator.idl) when it changed,
  // at most once a second. Errors: DDS.
  Status publish_coordinator_status();

  std::string security_;  // ServiceSettings::security
  std::size_t max_running_grounds_ = kDefaultMaxRunningGrounds;
  std::uint64_t dds_session_ = 0;
  std::optional<proto::CoordinatorStatus> published_;
  std::chrono::steady_clock::time_point published_at_{};
  std::optional<LocalSession> session_;
  std::unique_ptr<LocalWorkers> workers_;
  std::unique_ptr<DdsCoordinatorTransport> transport_;
  std::unique_ptr<Runtime> runtime_;
  std::unique_ptr<EvalBackend> backend_;
  std::unique_ptr<Runner> runner_;
  std::unique_ptr<SubmissionService> submissions_;
  std::vector<std::int64_t> experiments_;
};

}  // namespace mg::coordinator
