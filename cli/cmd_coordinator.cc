// `morphogrid coordinator --db FILE [TOPOLOGY...] [--domain ID]
//  [--batch-creatures N] [--lease-base S] [--min-workers N] [--timeout S]
//  [--sync full|normal] [--serve] [--http ADDR:PORT] [--bench-stand-in] [--json] [--quiet]`:
// the coordinator of the distributed runtime (docs/runtime.md). It runs every experiment of the
// database that is still running (resuming after a crash), plus the given
// topologies (submitted, or resumed when their text is already stored, as
// `morphogrid run` does), with the experiment runner
// (coordinator/experiment/runner.h) over DDS workers: each ground's steps
// go out as batches to whatever workers announce themselves, and every
// applied step is committed to the database. The database then has the
// same digest (`morphogrid digest`) as after `morphogrid run` of the same
// topologies, for any number of workers, lost or added ones included.
//
// It answers `morphogrid submit` and `morphogrid cancel` between commits
// (coordinator/transport/dds_submission.h); with --serve it also waits for
// them when idle, until SIGTERM/SIGINT, instead of exiting.
//
// --http serves the dashboard (cli/dashboard_wiring.h) while it runs.
//
// Prints per experiment its status and digest, or with --json one object:
// digest (of the database), experiments [{id, name, status, digest}],
// evaluations (results received), seconds (from the start of scheduling,
// after --min-workers, to the end of the last commit), the scheduler's
// counters. Log lines go to
// standard error.
//
// Exit: 0 the work is done; 1 DDS or the database failed, an experiment
// failed, or --timeout passed; 2 bad command line or topology; 130 stopped
// by SIGINT/SIGTERM (after the commit in progress; run again to resume).
//
// --bench-stand-in is a BENCHMARK MODE: only workers in the same mode get
// work and their fitness is a stand-in (worker/service/stand_in.h); never
// use it on a database you care about.
#include <sys/signalfd.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/dashboard_wiring.h"
#include "cli/io.h"
#include "cli/run_publish.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/experiment/submissions.h"
#include "coordinator/scheduler/runtime.h"
#include "coordinator/scheduler/runtime_backend.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "coordinator/transport/dds_coordinator_transport.h"
#include "coordinator/transport/dds_submission.h"

namespace mg::cli {
namespace {


struct CoordinatorOptions {
  std::string db;
  std::vector<std::string> topologies;
  std::int64_t domain = -1;
  std::size_t batch_creatures = 24;
  double lease_base_s = 10.0;
  std::size_t min_workers = 0;
  double timeout_s = 0.0;
  std::string sync = "full";
  bool stand_in = false;
  bool json = false;
  bool quiet = false;
  bool serve = false;
  std::string http;  // --http ADDR:PORT: serve the dashboard (docs/cli.md "Dashboard")
};

void log_line(const std::string& line) {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  localtime_r(&t, &tm);
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%02d:%02d:%02d.%03d", tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  std::cerr << stamp << " coordinator: " << line << std::endl;
}

nlohmann::json counters_json(const coordinator::SchedulerCounters& c, std::uint64_t transport_problems) {
  return {{"rounds_submitted", c.rounds_submitted},   {"rounds_completed", c.rounds_completed},
          {"rounds_failed", c.rounds_failed},         {"batches_created", c.batches_created},
          {"batches_issued", c.batches_issued},       {"batches_completed", c.batches_completed},
          {"batches_reissued", c.batches_reissued},   {"creatures_completed", c.creatures_completed},
          {"steps_completed", c.steps_completed},     {"eval_ns", c.eval_ns},
          {"results_foreign", c.results_foreign},     {"results_duplicate", c.results_duplicate},
          {"results_late", c.results_late},           {"results_malformed", c.results_malformed},
          {"results_error", c.results_error},         {"leases_expired", c.leases_expired},
          {"workers_seen", c.workers_seen},           {"workers_lost", c.workers_lost},
          {"workers_ignored", c.workers_ignored},     {"send_failures", c.send_failures},
          {"transport_problems", transport_problems}};
}

// SIGTERM and SIGINT, blocked and read through a signalfd that the runtime
// polls. REQUIRES: constructed before any thread (DDS) exists.
class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&mask_);
    sigaddset(&mask_, SIGINT);
    sigaddset(&mask_, SIGTERM);
    if (sigprocmask(SIG_BLOCK, &mask_, nullptr) == 0) fd_ = signalfd(-1, &mask_, SFD_NONBLOCK | SFD_CLOEXEC);
  }
  ~StopSignals() {
    if (fd_ >= 0) close(fd_);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
  int fd() const { return fd_; }

 private:
  sigset_t mask_{};
  int fd_ = -1;
};

// Submits each topology, or attaches the stored experiment with the same
// name and text; then attaches every other stored experiment that is still
// running. Returns the ids in that order.
Result<std::vector<std::int64_t>> attach_work(coordinator::Store& store, coordinator::Runner& runner,
                                              const std::vector<coordinator::Topology>& topologies, bool quiet) {
  auto existing = store.experiments();
  if (!existing.ok()) return existing.status();
  std::vector<std::int64_t> ids;
  for (const coordinator::Topology& t : topologies) {
    if (const coordinator::ExperimentRow* stored = coordinator::find_stored_experiment(*existing, t.name, t.text)) {
      MG_RETURN_IF_ERROR(runner.attach(stored->id));
      ids.push_back(stored->id);
      if (!quiet) log_line("resuming experiment " + std::to_string(stored->id) + " \"" + t.name + "\"");
    } else {
      auto id = runner.submit(t);
      if (!id.ok()) return id.status();
      ids.push_back(*id);
      if (!quiet) log_line("submitted experiment " + std::to_string(*id) + " \"" + t.name + "\"");
    }
  }
  for (const coordinator::ExperimentRow& e : *existing) {
    if (e.status != coordinator::ExperimentStage::kRunning) continue;
    if (std::find(ids.begin(), ids.end(), e.id) != ids.end()) continue;
    MG_RETURN_IF_ERROR(runner.attach(e.id));
    ids.push_back(e.id);
    if (!quiet) log_line("resuming experiment " + std::to_string(e.id) + " \"" + e.name + "\"");
  }
  return ids;
}

int run_coordinator(const CoordinatorOptions& o) {
  if (o.domain < -1 || o.domain > 230) {
    print_error("coordinator", "--domain: must be in [0, 230], got " + std::to_string(o.domain));
    return kExitBadInput;
  }
  if (o.batch_creatures < 1 || o.batch_creatures > proto::kMaxBatchCreatures) {
    print_error("coordinator", "--batch-creatures: must be in [1, " + std::to_string(proto::kMaxBatchCreatures) + "]");
    return kExitBadInput;
  }
  if (!(o.lease_base_s > 0.0) || !(o.timeout_s >= 0.0)) {
    print_error("coordinator", "--lease-base must be positive and --timeout not negative");
    return kExitBadInput;
  }
  std::vector<coordinator::Topology> topologies;
  for (const std::string& path : o.topologies) {
    auto t = coordinator::load_topology_file(path);
    if (!t.ok()) {
      std::cerr << t.status().message() << "\n";
      return kExitBadInput;
    }
    topologies.push_back(std::move(t).value());
  }
  StopSignals signals;
  if (signals.fd() < 0) {
    print_error("coordinator", "cannot watch SIGTERM/SIGINT (signalfd failed)");
    return kExitFailure;
  }
  if (o.sync != "full" && o.sync != "normal") {
    print_error("coordinator", "--sync: full or normal, got \"" + o.sync + "\"");
    return kExitBadInput;
  }
  auto opened = coordinator::Store::open(o.db, coordinator::Store::Mode::kReadWrite,
                                         o.sync == "full" ? coordinator::Store::Sync::kFull
                                                          : coordinator::Store::Sync::kNormal);
  if (!opened.ok()) {
    print_error("coordinator", opened.status().message());
    return exit_for(opened.status());
  }
  coordinator::Store& store = **opened;
  LiveWorkers live;  // the workers the scheduler sees, updated after every pass (cli/run_publish.h)
  std::unique_ptr<coordinator::Dashboard> dashboard;
  if (!o.http.empty()) {
    auto started = start_dashboard(o.http, o.db, live.getter());
    if (!started.ok()) {
      print_error("coordinator", started.status().message());
      return exit_for(started.status());
    }
    dashboard = std::move(started).value();
  }

  const std::uint32_t domain = o.domain < 0 ? coordinator::kDefaultDomain : static_cast<std::uint32_t>(o.domain);
  auto transport = coordinator::DdsCoordinatorTransport::create(domain);
  if (!transport.ok()) {
    print_error("coordinator", transport.status().message());
    return kExitFailure;
  }
  coordinator::SchedulerSettings settings;
  std::random_device source;
  settings.session = (static_cast<std::uint64_t>(source()) << 32) ^ source();
  settings.limits.max_creatures = o.batch_creatures;
  settings.lease_base_s = o.lease_base_s;
  settings.stand_in = o.stand_in;
  if (!o.quiet) settings.log = log_line;
  coordinator::Runtime runtime(**transport, settings);
  coordinator::RuntimeBackendSettings backend_settings;
  backend_settings.stop_fd = signals.fd();
  coordinator::RuntimeBackend backend(runtime, backend_settings);

  coordinator::RunnerOptions options;
  coordinator::CoordinatorTransport& dds = **transport;
  options.on_event = [&dds, &store, quiet = o.quiet](const coordinator::RunnerEvent& ev) {
    using Kind = coordinator::RunnerEvent::Kind;
    const std::string who = "[" + ev.experiment_name + "] " + ev.ground;
    if (!quiet) {
      switch (ev.kind) {
        case Kind::kGroundStarted: log_line(who + ": started, " + ev.message); break;
        case Kind::kGroundFinished: log_line(who + ": finished, " + ev.message); break;
        case Kind::kGroundFailed: log_line(who + ": FAILED: " + ev.message); break;
        case Kind::kExperimentFinished: log_line("[" + ev.experiment_name + "] experiment " + ev.message); break;
        case Kind::kStepCommitted: break;
      }
    }
    // The ground's status and, when it finished, its promotion events.
    const Status published = publish_runner_event(dds, store, ev);
    if (!published.is_ok() && !quiet) log_line(who + ": not published: " + published.message());
  };
  coordinator::Runner runner(store, backend, options);
  auto ids = attach_work(store, runner, topologies, o.quiet);
  if (!ids.ok()) {
    print_error("coordinator", ids.status().message());
    return exit_for(ids.status());
  }
  if (!o.quiet) {
    log_line(std::string(o.stand_in ? "BENCHMARK STAND-IN MODE (no physics), " : "") + std::to_string(ids->size()) +
             " experiments, database " + o.db);
  }

  // `morphogrid submit` / `cancel` requests, answered between commits
  // (and, with --serve, while idle).
  auto submissions = coordinator::DdsSubmissionServer::create(domain);
  if (!submissions.ok()) {
    print_error("coordinator", submissions.status().message());
    return kExitFailure;
  }
  coordinator::SubmissionDesk desk(runner);
  auto serve_requests = [&]() -> Status {
    std::vector<coordinator::SubmitRequest> submits;
    std::vector<coordinator::CancelRequest> cancels;
    MG_RETURN_IF_ERROR((*submissions)->take(submits, cancels));
    for (const coordinator::SubmitRequest& r : submits) {
      const coordinator::SubmitReply reply = desk.submit(r);
      if (reply.accepted && std::find(ids->begin(), ids->end(), static_cast<std::int64_t>(reply.experiment)) == ids->end()) {
        ids->push_back(static_cast<std::int64_t>(reply.experiment));
      }
      if (!o.quiet) {
        log_line(r.submitter + " submitted " + r.topology_name + ": " +
                 (reply.accepted ? "experiment " + std::to_string(reply.experiment) : "rejected: " + reply.message));
      }
      MG_RETURN_IF_ERROR((*submissions)->reply(reply));
    }
    for (const coordinator::CancelRequest& r : cancels) {
      const coordinator::CancelReply reply = desk.cancel(r);
      if (!o.quiet) log_line(r.submitter + " cancel " + std::to_string(r.experiment) + ": " + reply.message);
      MG_RETURN_IF_ERROR((*submissions)->reply(reply));
    }
    return Status::ok();
  };

  Status s = Status::ok();
  if (o.min_workers > 0) {
    s = runtime.run_until([&] { return runtime.scheduler().usable_workers() >= o.min_workers; },
                          {signals.fd(), o.timeout_s});
  }
  const auto start = std::chrono::steady_clock::now();
  if (s.is_ok()) {
    Status served = Status::ok();
    auto stop = [&] {
      live.update(runtime.scheduler());
      served = serve_requests();
      if (!served.is_ok() || runtime.stopped()) return true;
      if (o.timeout_s > 0.0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > o.timeout_s) {
        return true;
      }
      return false;
    };
    s = runner.run(stop);
    // --serve: idle until a request or SIGTERM/SIGINT, then run what came.
    while (s.is_ok() && served.is_ok() && o.serve && !runtime.stopped()) {
      s = runtime.turn(0.2, signals.fd());
      live.update(runtime.scheduler());
      if (s.is_ok()) served = serve_requests();
      if (s.is_ok() && served.is_ok() && runner.has_work()) s = runner.run(stop);
    }
    if (s.is_ok()) s = served;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const bool timed_out = s.is_ok() && runner.has_work() && !runtime.stopped();

  const coordinator::SchedulerCounters& c = runtime.scheduler().counters();
  nlohmann::json experiments = nlohmann::json::array();
  bool any_failed = false;
  for (std::int64_t id : *ids) {
    auto e = store.experiment(id);
    auto d = store.experiment_digest(id);
    if (!e.ok() || !d.ok()) {
      print_error("coordinator", (!e.ok() ? e.status() : d.status()).message());
      return kExitFailure;
    }
    any_failed = any_failed || e->status == coordinator::ExperimentStage::kFailed;
    experiments.push_back({{"id", id},
                           {"name", e->name},
                           {"status", std::string(coordinator::status_name(e->status))},
                           {"error", e->error},
                           {"digest", d->hex()}});
  }
  auto digest = store.digest();
  if (!digest.ok()) {
    print_error("coordinator", digest.status().message());
    return kExitFailure;
  }
  if (o.json) {
    std::cout << nlohmann::json{{"digest", digest->hex()},
                                {"stand_in", o.stand_in},
                                {"experiments", experiments},
                                {"evaluations", c.creatures_completed},
                                {"seconds", seconds},
                                {"counters", counters_json(c, runtime.transport_problems())}}
                     .dump()
              << "\n";
  } else {
    for (const auto& e : experiments) {
      std::cout << "experiment " << e["id"].get<std::int64_t>() << " \"" << e["name"].get<std::string>()
                << "\": " << e["status"].get<std::string>() << ", digest " << e["digest"].get<std::string>() << "\n";
    }
    std::cout << "database " << o.db << ": digest " << digest->hex() << " (" << c.creatures_completed
              << " evaluations, " << c.batches_completed << " batches, " << c.batches_reissued << " re-issued, "
              << c.results_late + c.results_duplicate + c.results_foreign << " results ignored)\n";
  }
  if (!s.is_ok()) {
    print_error("coordinator", s.message());
    return exit_for(s);
  }
  if (runtime.stopped() && runner.has_work()) return kExitStopped;
  if (timed_out) {
    print_error("coordinator", "timed out after " + std::to_string(o.timeout_s) + " s with work left");
    return kExitFailure;
  }
  return any_failed ? kExitFailure : kExitOk;
}

}  // namespace

void add_coordinator_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<CoordinatorOptions>();
  CLI::App* sub = app.add_subcommand("coordinator", "Run the database's experiments on DDS workers");
  sub->add_option("--db", opts->db, "Database file (created if new)")->required();
  sub->add_option("topology", opts->topologies, "Topology files to submit (or resume) first");
  sub->add_option("--domain", opts->domain, "DDS domain id (default: the configuration's)");
  sub->add_option("--batch-creatures", opts->batch_creatures, "Most creatures in one batch")->capture_default_str();
  sub->add_option("--lease-base", opts->lease_base_s, "Batch lease: seconds on top of 1 ms per simulated step")
      ->capture_default_str();
  sub->add_option("--min-workers", opts->min_workers, "Wait for this many workers before the first batch")
      ->capture_default_str();
  sub->add_option("--timeout", opts->timeout_s, "Give up after this many seconds (0: never)")->capture_default_str();
  sub->add_option("--sync", opts->sync,
                  "full: every commit on disk when it returns; normal: survives a killed process, not a power loss")
      ->capture_default_str();
  sub->add_flag("--bench-stand-in", opts->stand_in,
                "BENCHMARK MODE: use only stand-in workers (no physics); only for bench/bench_runtime");
  sub->add_flag("--json", opts->json, "Print one JSON object");
  sub->add_flag("--quiet", opts->quiet, "No log lines on standard error");
  sub->add_flag("--serve", opts->serve,
                "Keep running when idle, for `morphogrid submit` and `cancel` (until SIGTERM/SIGINT)");
  sub->add_option("--http", opts->http,
                  "Serve the dashboard on ADDR:PORT (loopback only, e.g. 127.0.0.1:8080; port 0: any free one)");
  commands.push_back({sub, [opts]() { return run_coordinator(*opts); }});
}

}  // namespace mg::cli
