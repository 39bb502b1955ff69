// `morphogrid coordinator --db FILE [TOPOLOGY...] [--domain ID]
//  [--batch-creatures N] [--lease-base S] [--min-workers N] [--max-running-grounds N] [--timeout S]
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
// --http serves the dashboard (coordinator/service/dashboard_wiring.h)
// while it runs. The process itself is coordinator/service/
// coordinator_service.h; this file parses, checks and prints.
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
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/io.h"
#include "cli/security_option.h"
#include "coordinator/service/coordinator_service.h"
#include "coordinator/service/log_line.h"
#include "coordinator/service/session_id.h"
#include "coordinator/service/stop_signals.h"
#include "coordinator/status/status.h"
#include "replay/replay.h"

namespace mg::cli {
namespace {

struct CoordinatorOptions {
  std::string db;
  std::vector<std::string> topologies;
  std::int64_t domain = -1;
  std::size_t batch_creatures = 24;
  std::size_t max_running_grounds = coordinator::kDefaultMaxRunningGrounds;
  double lease_base_s = 10.0;
  std::size_t min_workers = 0;
  double timeout_s = 0.0;
  std::string sync = "full";
  bool stand_in = false;
  bool json = false;
  bool quiet = false;
  bool serve = false;
  std::string http;  // --http ADDR:PORT: serve the dashboard (docs/cli.md "Dashboard")
  std::string security;  // --security DIR; in run_coordinator: the checked absolute path or ""
};

void log_line(const std::string& line) { coordinator::log_line("coordinator", line); }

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

// The command line's bad input, or empty.
std::string check_options(const CoordinatorOptions& o) {
  if (o.domain < -1 || o.domain > 230) return "--domain: must be in [0, 230], got " + std::to_string(o.domain);
  if (o.batch_creatures < 1 || o.batch_creatures > proto::kMaxBatchCreatures) {
    return "--batch-creatures: must be in [1, " + std::to_string(proto::kMaxBatchCreatures) + "]";
  }
  if (!(o.lease_base_s > 0.0) || !(o.timeout_s >= 0.0)) return "--lease-base must be positive and --timeout not negative";
  return {};
}

coordinator::DdsSettings dds_settings(const CoordinatorOptions& o, int stop_fd) {
  coordinator::DdsSettings dds;
  dds.domain = o.domain < 0 ? coordinator::kDefaultDomain : static_cast<std::uint32_t>(o.domain);
  dds.stop_fd = stop_fd;
  dds.scheduler.session = coordinator::random_session_id();
  dds.scheduler.limits.max_creatures = o.batch_creatures;
  dds.scheduler.lease_base_s = o.lease_base_s;
  dds.scheduler.stand_in = o.stand_in;
  if (!o.quiet) dds.scheduler.log = log_line;
  return dds;
}

Result<std::vector<std::int64_t>> attach_work(coordinator::CoordinatorService& service,
                                              const std::vector<coordinator::Topology>& topologies, bool quiet) {
  auto on_attached = [quiet](const coordinator::AttachedExperiment& a) {
    if (quiet) return;
    const char* what = a.how == coordinator::Attached::kSubmitted ? "submitted" : "resuming";
    log_line(std::string(what) + " experiment " + std::to_string(a.id) + " \"" + a.name + "\"");
  };
  coordinator::CoordinatorService::EventObserver observer;
  coordinator::CoordinatorService::PublishFailure on_failure;
  if (!quiet) {
    observer = [](const coordinator::RunnerEvent& ev) {
      if (std::string line = coordinator::runner_event_line(ev); !line.empty()) log_line(line);
    };
    on_failure = [](const coordinator::RunnerEvent& ev, const Status& s) {
      log_line("[" + ev.experiment_name + "] " + ev.ground + ": not published: " + s.message());
    };
  }
  return service.attach(topologies, coordinator::AttachScope::kTopologiesAndRunning, on_attached, observer,
                        on_failure);
}

// Prints the experiments and the database digest; false when the store
// could not be read (reported). `any_failed`: an experiment failed.
bool print_report(coordinator::CoordinatorService& service, const CoordinatorOptions& o,
                  const coordinator::ServeOutcome& outcome, bool& any_failed) {
  coordinator::Store& store = service.store();
  const coordinator::Runtime& runtime = *service.runtime();
  const coordinator::SchedulerCounters& c = runtime.scheduler().counters();
  nlohmann::json experiments = nlohmann::json::array();
  for (std::int64_t id : service.experiments()) {
    auto e = store.experiment(id);
    auto d = store.experiment_digest(id);
    if (!e.ok() || !d.ok()) {
      print_error("coordinator", (!e.ok() ? e.status() : d.status()).message());
      return false;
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
    return false;
  }
  if (o.json) {
    std::cout << nlohmann::json{{"digest", digest->hex()},
                                {"stand_in", o.stand_in},
                                {"experiments", experiments},
                                {"evaluations", c.creatures_completed},
                                {"seconds", outcome.seconds},
                                {"counters", counters_json(c, runtime.transport_problems())},
                                {"rejected", coordinator::rejections_json(service.rejections())}}
                     .dump()
              << "\n";
    return true;
  }
  for (const auto& e : experiments) {
    std::cout << "experiment " << e["id"].get<std::int64_t>() << " \"" << e["name"].get<std::string>()
              << "\": " << e["status"].get<std::string>() << ", digest " << e["digest"].get<std::string>() << "\n";
  }
  std::uint64_t rejected = 0;
  for (const proto::RejectionCount& r : service.rejections()) rejected += r.count;
  std::cout << "database " << o.db << ": digest " << digest->hex() << " (" << c.creatures_completed
            << " evaluations, " << c.batches_completed << " batches, " << c.batches_reissued << " re-issued, "
            << rejected << " messages rejected)\n";
  return true;
}

// Starts the service on the database: the dashboard, DDS, the work and the requests.
Result<std::unique_ptr<coordinator::CoordinatorService>> start_service(
    const CoordinatorOptions& o, const std::vector<coordinator::Topology>& topologies, int stop_fd) {
  coordinator::ServiceSettings settings;
  settings.db_path = o.db;
  settings.sync = o.sync == "full" ? coordinator::Store::Sync::kFull : coordinator::Store::Sync::kNormal;
  settings.http = o.http;
  settings.security = o.security;
  settings.max_running_grounds = o.max_running_grounds;
  settings.replay = [](const coordinator::Store& store, std::int64_t id) {
    return replay::replay_trajectory_json(store, id, replay::ReplayOptions{});
  };
  auto service = coordinator::CoordinatorService::open(std::move(settings));
  MG_RETURN_IF_ERROR(service);
  const coordinator::DdsSettings dds = dds_settings(o, stop_fd);
  if (Status s = (*service)->start_dds(dds); !s.is_ok()) return Status::internal(s.message());
  auto ids = attach_work(**service, topologies, o.quiet);
  MG_RETURN_IF_ERROR(ids);
  if (!o.quiet) {
    log_line(std::string(o.stand_in ? "BENCHMARK STAND-IN MODE (no physics), " : "") + std::to_string(ids->size()) +
             " experiments, database " + o.db);
  }
  // `morphogrid submit` / `cancel` requests, answered between commits
  // (and, with --serve, while idle).
  coordinator::SubmissionService::Log log;
  if (!o.quiet) log = log_line;
  if (Status s = (*service)->open_submissions(dds.domain, log); !s.is_ok()) return Status::internal(s.message());
  return service;
}

int run_coordinator(CoordinatorOptions o) {
  if (const std::string bad = check_options(o); !bad.empty()) {
    print_error("coordinator", bad);
    return kExitBadInput;
  }
  auto security = security_dir(o.security);
  if (!security.ok()) {
    print_error("coordinator", security.status().message());
    return kExitBadInput;
  }
  o.security = *security;
  auto topologies = coordinator::load_topologies(o.topologies);
  if (!topologies.ok()) {
    std::cerr << topologies.status().message() << "\n";
    return kExitBadInput;
  }
  coordinator::StopSignals signals;
  if (!signals.ok()) {
    print_error("coordinator", "cannot watch SIGTERM/SIGINT (signalfd failed)");
    return kExitFailure;
  }
  if (o.sync != "full" && o.sync != "normal") {
    print_error("coordinator", "--sync: full or normal, got \"" + o.sync + "\"");
    return kExitBadInput;
  }
  auto service = start_service(o, *topologies, signals.fd());
  if (!service.ok()) {
    print_error("coordinator", service.status().message());
    return exit_for(service.status());
  }
  const coordinator::ServeOutcome outcome = (*service)->serve({o.min_workers, o.timeout_s, o.serve, signals.fd()});
  bool any_failed = false;
  if (!outcome.status.is_ok()) {
    // First the failure (a database that cannot be written any more, DDS),
    // then what the database holds, if it can still be read.
    print_error("coordinator", outcome.status.message());
    print_report(**service, o, outcome, any_failed);
    return exit_for(outcome.status);
  }
  if (!print_report(**service, o, outcome, any_failed)) return kExitFailure;
  const coordinator::Runtime& runtime = *(*service)->runtime();
  if (runtime.stopped() && (*service)->runner().has_work()) return kExitStopped;
  if (outcome.timed_out) {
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
  add_security_option(sub, opts->security);
  sub->add_option("--batch-creatures", opts->batch_creatures, "Most creatures in one batch")->capture_default_str();
  sub->add_option("--lease-base", opts->lease_base_s, "Batch lease: seconds on top of 1 ms per simulated step")
      ->capture_default_str();
  sub->add_option("--min-workers", opts->min_workers, "Wait for this many workers before the first batch")
      ->capture_default_str();
  sub->add_option("--max-running-grounds", opts->max_running_grounds, "Grounds running at once (each keeps its population in memory; 0: no bound)")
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
