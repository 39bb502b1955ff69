#include "coordinator/service/coordinator_service.h"

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <thread>

#include "coordinator/service/publish.h"
#include "coordinator/service/session_id.h"
#include "proto/assert.h"
#include "proto/version.h"

namespace mg::coordinator {
namespace {

long env_number(const char* name, long otherwise) {
  const char* text = std::getenv(name);
  return text != nullptr ? std::strtol(text, nullptr, 10) : otherwise;
}

// The test hooks of ServiceSettings::commit_pause_hook, counted over this
// process's step commits.
void install_test_commit_hooks(Store& store) {
  const long pause_at = env_number("MG_TEST_PAUSE_IN_COMMIT", 0);
  const long crash_at = env_number("MG_TEST_CRASH_IN_COMMIT", 0);
  if (pause_at <= 0 && crash_at <= 0) return;
  const long seconds = env_number("MG_TEST_PAUSE_SECONDS", 60);
  auto count = std::make_shared<long>(0);
  store.set_commit_hook([pause_at, crash_at, seconds, count](std::string_view what) {
    if (what != "commit_step") return;
    ++*count;
    if (*count == pause_at) {
      std::cerr << "paused inside commit " << pause_at << std::endl;
      std::this_thread::sleep_for(std::chrono::seconds(seconds));
    }
    if (*count == crash_at) {
      std::cerr << "crashing inside commit " << crash_at << std::endl;
      const rlimit no_core{0, 0};
      setrlimit(RLIMIT_CORE, &no_core);
      // A death by the signal itself, also where a handler for it is
      // installed (AddressSanitizer's would make it an exit with status 1).
      std::signal(SIGSEGV, SIG_DFL);
      std::raise(SIGSEGV);
    }
  });
}

}  // namespace

Result<std::unique_ptr<CoordinatorService>> CoordinatorService::open(ServiceSettings settings) {
  std::unique_ptr<CoordinatorService> service(new CoordinatorService());
  service->security_ = settings.security;
  service->max_running_grounds_ = settings.max_running_grounds;
  if (!settings.http.empty()) {
    LiveSources live;
    if (settings.dashboard_live_workers) {
      live.workers = service->live_.getter();
      live.rejections = service->live_rejections_.getter();
    }
    auto dashboard = start_dashboard(settings.http, settings.db_path, std::move(live), std::move(settings.replay));
    MG_RETURN_IF_ERROR(dashboard);
    service->dashboard_ = std::move(dashboard).value();
  }
  auto store = Store::open(settings.db_path, Store::Mode::kReadWrite, settings.sync);
  MG_RETURN_IF_ERROR(store);
  service->store_ = std::move(store).value();
  if (settings.commit_pause_hook) install_test_commit_hooks(*service->store_);
  return service;
}

CoordinatorService::~CoordinatorService() { shut_down(); }

Status CoordinatorService::start_dds(DdsSettings settings) {
  MG_ASSERT(backend_ == nullptr, "CoordinatorService: one evaluation side");
  auto transport = DdsCoordinatorTransport::create(settings.domain, settings.config, security_);
  MG_RETURN_IF_ERROR(transport);
  dds_session_ = settings.scheduler.session;
  transport_ = std::move(transport).value();
  runtime_ = std::make_unique<Runtime>(*transport_, std::move(settings.scheduler));
  RuntimeBackendSettings backend_settings;
  backend_settings.stop_fd = settings.stop_fd;
  backend_ = std::make_unique<RuntimeBackend>(*runtime_, backend_settings);
  return Status::ok();
}

Status CoordinatorService::start_local_workers(int count, int stop_fd,
                                               std::function<void(const std::string&, int, int, bool)> on_worker_death) {
  MG_ASSERT(backend_ == nullptr, "CoordinatorService: one evaluation side");
  session_ = make_local_session(random_session_id());
  LocalWorkerOptions options;
  options.count = count;
  options.on_death = std::move(on_worker_death);
  options.security = security_;
  auto started = LocalWorkers::start(*session_, options);
  MG_RETURN_IF_ERROR(started);
  workers_ = std::move(started).value();
  DdsSettings dds;
  dds.domain = session_->domain;
  dds.config = session_->config;
  dds.scheduler.session = session_->session;
  dds.stop_fd = stop_fd;
  return start_dds(std::move(dds));
}

void CoordinatorService::evaluate_in_process(Evaluator& evaluator) {
  MG_ASSERT(backend_ == nullptr, "CoordinatorService: one evaluation side");
  backend_ = std::make_unique<InProcessBackend>(evaluator, "local");
}

Result<std::vector<std::int64_t>> CoordinatorService::attach(
    const std::vector<Topology>& topologies, AttachScope scope,
    const std::function<void(const AttachedExperiment&)>& on_attached, EventObserver observer,
    PublishFailure on_publish_failure) {
  MG_ASSERT(backend_ != nullptr && runner_ == nullptr, "CoordinatorService::attach: once, after the evaluation side");
  RunnerOptions options;
  options.max_running_grounds = max_running_grounds_;
  options.on_event = [this, observer = std::move(observer),
                      on_failure = std::move(on_publish_failure)](const RunnerEvent& ev) {
    if (observer) observer(ev);
    if (!transport_) return;
    // The ground's status and, when it finished, its promotion events.
    const Status published = publish_runner_event(*transport_, *store_, ev);
    if (!published.is_ok() && on_failure) on_failure(ev, published);
  };
  runner_ = std::make_unique<Runner>(*store_, *backend_, std::move(options));
  auto ids = attach_experiments(*store_, *runner_, topologies, scope, on_attached);
  MG_RETURN_IF_ERROR(ids);
  experiments_ = *ids;
  return ids;
}

Status CoordinatorService::open_submissions(std::uint32_t domain, SubmissionService::Log log) {
  MG_ASSERT(runner_ != nullptr, "CoordinatorService::open_submissions: after attach");
  auto submissions = SubmissionService::create(domain, security_, *runner_, std::move(log));
  MG_RETURN_IF_ERROR(submissions);
  submissions_ = std::move(submissions).value();
  return Status::ok();
}

std::vector<proto::RejectionCount> CoordinatorService::rejections() const {
  std::vector<proto::RejectionCount> out;
  if (runtime_) out = runtime_->scheduler().rejections().counts();
  if (submissions_) {
    for (proto::RejectionCount& r : submissions_->rejections().counts()) out.push_back(std::move(r));
  }
  return out;
}

Status CoordinatorService::tend() {
  if (workers_) MG_RETURN_IF_ERROR(workers_->check());
  if (runtime_) live_.update(runtime_->scheduler());
  if (submissions_) MG_RETURN_IF_ERROR(submissions_->serve(experiments_));
  if (transport_) MG_RETURN_IF_ERROR(publish_coordinator_status());
  return Status::ok();
}

Status CoordinatorService::publish_coordinator_status() {
  const auto now = std::chrono::steady_clock::now();
  if (published_ && now - published_at_ < std::chrono::seconds(1)) return Status::ok();
  auto refused = transport_->participants_refused();
  MG_RETURN_IF_ERROR(refused);
  proto::CoordinatorStatus s;
  s.session = dds_session_;
  char host[256] = {};
  s.host = gethostname(host, sizeof host - 1) == 0 && host[0] != '\0' ? host : "localhost";
  s.pid = static_cast<std::uint32_t>(getpid());
  s.version = proto::kVersion;
  s.secured = transport_->secured();
  s.participants_refused = *refused;
  if (runtime_) {
    const SchedulerCounters& c = runtime_->scheduler().counters();
    s.workers_seen = c.workers_seen;
    s.workers_lost = c.workers_lost;
    s.batches_created = c.batches_created;
    s.batches_completed = c.batches_completed;
    s.batches_reissued = c.batches_reissued;
    s.results_foreign = c.results_foreign;
    s.results_duplicate = c.results_duplicate;
    s.results_late = c.results_late;
    s.results_malformed = c.results_malformed;
    s.evaluations = c.creatures_completed;
    s.transport_problems = runtime_->transport_problems();
  }
  s.rejected = rejections();
  live_rejections_.update(s.rejected);  // the dashboard's, at the same pace
  published_at_ = now;
  if (published_ && *published_ == s) return Status::ok();
  MG_RETURN_IF_ERROR(transport_->publish_coordinator_status(s));
  published_ = std::move(s);
  return Status::ok();
}

Status CoordinatorService::run(const std::function<bool()>& should_stop) {
  Status tended = Status::ok();
  const Status ran = runner_->run([&] {
    tended = tend();
    return !tended.is_ok() || should_stop();
  });
  return ran.is_ok() ? tended : ran;
}

ServeOutcome CoordinatorService::serve(const ServeLimits& limits) {
  MG_ASSERT(runtime_ != nullptr, "CoordinatorService::serve: over DDS");
  ServeOutcome out;
  Runtime& rt = *runtime_;
  if (limits.min_workers > 0) {
    out.status = rt.run_until([&] { return rt.scheduler().usable_workers() >= limits.min_workers; },
                              {limits.stop_fd, limits.timeout_s});
  }
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  auto stop = [&] { return rt.stopped() || (limits.timeout_s > 0.0 && elapsed() > limits.timeout_s); };
  if (out.status.is_ok()) out.status = run(stop);
  // --serve: idle until a request or a stop signal, then run what came.
  while (out.status.is_ok() && limits.serve && !rt.stopped()) {
    out.status = rt.turn(0.2, limits.stop_fd);
    if (out.status.is_ok()) out.status = tend();
    if (out.status.is_ok() && runner_->has_work()) out.status = run(stop);
  }
  out.seconds = elapsed();
  out.timed_out = out.status.is_ok() && runner_->has_work() && !rt.stopped();
  return out;
}

void CoordinatorService::shut_down() {
  dashboard_.reset();
  if (workers_) workers_->stop();
}

}  // namespace mg::coordinator
