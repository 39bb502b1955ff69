// `morphogrid run TOPOLOGY... [--db FILE] [--workers N] [--max-restarts N]
//  [--max-running-grounds N] [--http ADDR:PORT] [--quiet] [--no-figures]`: runs experiments to the end on this machine, keeping
// everything in a SQLite database (docs/cli.md "run", docs/topology.md,
// docs/schema.md).
//
// The embedded default: a coordinator (the experiment runner over the
// distributed runtime, as `morphogrid coordinator` has it) plus N local
// `morphogrid worker --procs 1` processes (default: one per core) on a
// loopback DDS domain of this run's own (coordinator/service/
// local_workers.h). --workers 0 evaluates in this process instead
// (cli/local_evaluator.h, through an InProcessBackend). Either way the
// database ends with the same digest. With workers, ground statuses and
// promotion events are published on DDS (coordinator/service/publish.h),
// and --http serves the dashboard (coordinator/service/dashboard_wiring.h)
// with the live workers. The process itself is coordinator/service/
// coordinator_service.h; this file parses, checks and prints.
//
// Every topology is validated before the database is opened: a bad one
// prints "file:line:column: key.path: message" and exits 2 with nothing
// written. An experiment whose topology text is already in the database is
// resumed (or reported, if it has ended) instead of started again, so
// running the same command after a crash or Ctrl-C continues where the
// last commit left off. Several topologies run at once, sharing the
// evaluations fairly.
//
// Progress goes to standard error (cli/progress.h): bars on a terminal,
// plain lines otherwise, nothing with --quiet. The summary goes to
// standard output (cli/run_summary.h). For every experiment that has ended
// two figures are drawn next to the database, unless --no-figures
// (plot/run_figures.h): the fitness figure as <db stem>-fitness.svg and a
// time-lapse of the best creature of its highest tier as
// <db stem>-best-tier<N>.svg (<db stem>-<experiment>-... with several
// experiments).
//
// Supervision (coordinator/service/supervisor.h): this process parses and
// validates, then forks the coordinator part (everything above) as a
// child, which it starts again, resuming from the database, when the
// child is killed by a signal it did not ask for (a crash inside Cyclone
// DDS, SIGKILL by the OOM killer), at most --max-restarts times with a
// growing backoff. The process itself has no DDS participant and no
// thread. The summary counts the restarts of the coordinator and of the
// local workers with the signals seen.
//
// SIGINT/SIGTERM stop the run after the commit in progress (exit 130) and
// stop the workers; the database is consistent at every instant anyway.
// Exit 1: an experiment failed, or the store, DDS or the workers failed,
// or the coordinator crashed once more than --max-restarts allows.
//
// Test hook: MG_TEST_PAUSE_IN_COMMIT=N makes the Nth step commit of this
// process print "paused inside commit N" on stderr and sleep inside its
// transaction for MG_TEST_PAUSE_SECONDS (default 60) before committing, so
// a test can kill the process mid-transaction. MG_TEST_CRASH_IN_COMMIT=N
// makes the Nth step commit of every coordinator process print "crashing
// inside commit N" and raise SIGSEGV inside its transaction (a crash the
// supervisor must survive; with N=1 no coordinator ever gets past its
// first commit, which uses up the restart budget).
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "cli/io.h"
#include "cli/local_evaluator.h"
#include "cli/progress.h"
#include "cli/run_summary.h"
#include "cli/security_option.h"
#include "coordinator/service/coordinator_service.h"
#include "coordinator/service/stop_signals.h"
#include "coordinator/service/supervisor.h"
#include "plot/run_figures.h"
#include "replay/replay.h"

namespace mg::cli {
namespace {

constexpr int kMaxWorkers = 1024;
constexpr int kMaxRestartsLimit = 1000;

struct RunOptions {
  std::vector<std::string> topologies;
  std::string db;
  int workers = -1;  // -1: one per core
  int max_restarts = coordinator::SupervisorOptions{}.max_restarts;  // of the coordinator process
  std::string http;
  bool quiet = false;
  bool no_figures = false;
  std::size_t max_running_grounds = coordinator::kDefaultMaxRunningGrounds;
  std::string security;  // --security DIR; in run_run: the checked absolute path or ""
};

std::string default_db(const std::string& topology) {
  return std::filesystem::path(topology).stem().string() + ".db";
}

int default_workers() {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 1 : static_cast<int>(std::min(cores, static_cast<unsigned>(kMaxWorkers)));
}

using WorkerDeathObserver = std::function<void(const std::string&, int, int, bool)>;

// The dashboard first (inside open), so a bad --http address changes
// nothing; its requests open the database read-only, which exists a
// moment later. Then the evaluation side: local workers, or `evaluator`.
Result<std::unique_ptr<coordinator::CoordinatorService>> start_service(const RunOptions& o,
                                                                        const std::string& db_path, int workers,
                                                                        LocalEvaluator& evaluator, int stop_fd,
                                                                        WorkerDeathObserver on_worker_death) {
  coordinator::ServiceSettings settings;
  settings.db_path = db_path;
  settings.http = o.http;
  settings.dashboard_live_workers = workers > 0;
  settings.max_running_grounds = o.max_running_grounds;
  settings.security = o.security;
  settings.replay = [](const coordinator::Store& store, std::int64_t id) {
    return replay::replay_trajectory_json(store, id, replay::ReplayOptions{});
  };
  settings.commit_pause_hook = true;
  auto service = coordinator::CoordinatorService::open(std::move(settings));
  MG_RETURN_IF_ERROR(service);
  if (workers == 0) {
    (*service)->evaluate_in_process(evaluator);
  } else if (Status s = (*service)->start_local_workers(workers, stop_fd, std::move(on_worker_death)); !s.is_ok()) {
    return Status::internal(s.message());
  }
  return service;
}

// Attaches the topologies, saying which experiment each is.
Result<std::vector<std::int64_t>> attach_work(coordinator::CoordinatorService& service,
                                              const std::vector<coordinator::Topology>& topologies,
                                              const std::string& db_path, bool quiet, Progress& progress) {
  auto on_attached = [&](const coordinator::AttachedExperiment& a) {
    if (quiet) return;
    const char* what = a.how == coordinator::Attached::kResumed ? "resuming "
                       : a.how == coordinator::Attached::kEnded ? "already ended: "
                                                                : "";
    std::cout << "[" << a.name << "] " << what << "experiment " << a.id << " in " << db_path << "\n";
  };
  auto ids = service.attach(
      topologies, coordinator::AttachScope::kTopologies, on_attached,
      [&progress](const coordinator::RunnerEvent& ev) { progress.on_event(ev); },
      [&progress](const coordinator::RunnerEvent&, const Status& s) {
        progress.message("run: not published on DDS: " + s.message());
      });
  std::cout.flush();
  return ids;
}

// The summary and the figures of the experiments that have ended.
int print_results(coordinator::Store& store, const std::vector<std::int64_t>& ids, const RunOptions& o,
                  const std::string& db_path, const coordinator::RestartLedger& ledger) {
  bool any_failed = false;
  plot::RunFigures figures;
  for (std::int64_t id : ids) {
    const Status s = print_experiment_summary(store, id, std::cout);
    if (!s.is_ok()) {
      print_error("run", s.message());
      return kExitFailure;
    }
    auto e = store.experiment(id);
    any_failed = any_failed || (e.ok() && e->status == coordinator::ExperimentStage::kFailed);
    // The figures of an experiment that has ended (not of one stopped
    // half-way).
    if (o.no_figures || !e.ok() || e->status == coordinator::ExperimentStage::kRunning) continue;
    plot::draw_run_figures(store, id, e->name, ids.size() > 1, db_path, figures);
    for (const std::string& problem : figures.problems) print_error("run", problem);
    figures.problems.clear();
  }
  std::cout << coordinator::restart_summary(ledger.counts()) << "\n";
  print_summary_footer(db_path, figures.written, std::cout);
  return any_failed ? kExitFailure : kExitOk;
}

// "run: local worker local-2 died (SIGKILL); restarting it (1 of 10)",
// counted in the ledger the summary prints.
WorkerDeathObserver worker_death_observer(coordinator::RestartLedger& ledger, Progress*& progress) {
  return [&ledger, &progress](const std::string& name, int status, int restarts, bool restarted) {
    ledger.worker_died(status, restarted);
    if (progress == nullptr) return;
    const std::string how = coordinator::death_text(status);
    progress->message("run: local worker " + name + " died (" + how + "); " +
                      (restarted ? "restarting it (" + std::to_string(restarts) + " of " +
                                       std::to_string(coordinator::LocalWorkerOptions{}.max_restarts) + ")"
                                 : "not restarted: it has been restarted " + std::to_string(restarts) + " times"));
  };
}

// The coordinator part of the run, in the supervisor's child process.
int run_coordinator(const RunOptions& o, const std::vector<coordinator::Topology>& topologies,
                    const std::string& db_path, coordinator::StopSignals& signals,
                    coordinator::RestartLedger& ledger) {
  const int workers = o.workers < 0 ? default_workers() : o.workers;
  LocalEvaluator evaluator;
  Progress* progress_ptr = nullptr;  // set once it exists; workers are checked only while it does
  auto service = start_service(o, db_path, workers, evaluator, signals.fd(), worker_death_observer(ledger, progress_ptr));
  if (!service.ok()) {
    print_error("run", service.status().message());
    return exit_for(service.status());
  }
  coordinator::Store& store = (*service)->store();
  const Progress::Mode mode = o.quiet                    ? Progress::Mode::kQuiet
                              : isatty(STDERR_FILENO) != 0 ? Progress::Mode::kBars
                                                           : Progress::Mode::kLines;
  Progress progress(mode, store, std::cerr);
  progress_ptr = &progress;
  if (const coordinator::LocalSession* session = (*service)->local_session(); session != nullptr && !o.quiet) {
    progress.message("run: " + std::to_string(workers) + " local worker" + (workers == 1 ? "" : "s") +
                     " on loopback DDS domain " + std::to_string(session->domain) + " (" + session->tag + ")");
  }
  auto ids = attach_work(**service, topologies, db_path, o.quiet, progress);
  if (!ids.ok()) {
    print_error("run", ids.status().message());
    return exit_for(ids.status());
  }
  for (std::int64_t id : *ids) progress.add_experiment(id);
  const Status ran = (*service)->run([&] {
    progress.tick();
    return signals.stop_requested();
  });
  progress.finish();
  progress_ptr = nullptr;
  (*service)->shut_down();
  if (!ran.is_ok()) {
    print_error("run", ran.message());
    return exit_for(ran);
  }
  const int status = print_results(store, *ids, o, db_path, ledger);
  if (signals.stop_requested() && (*service)->runner().has_work()) {
    std::cout << "stopped by " << signals.name() << " after the latest commit; run the same command to resume\n";
    return kExitStopped;
  }
  return status;
}

int run_run(RunOptions o) {
  if (o.workers < -1 || o.workers > kMaxWorkers) {
    print_error("run", "--workers: must be in [0, " + std::to_string(kMaxWorkers) + "], got " +
                           std::to_string(o.workers));
    return kExitBadInput;
  }
  if (o.max_restarts < 0 || o.max_restarts > kMaxRestartsLimit) {
    print_error("run", "--max-restarts: must be in [0, " + std::to_string(kMaxRestartsLimit) + "], got " +
                           std::to_string(o.max_restarts));
    return kExitBadInput;
  }
  auto security = security_dir(o.security);
  if (!security.ok()) {
    print_error("run", security.status().message());
    return kExitBadInput;
  }
  o.security = *security;
  auto topologies = coordinator::load_topologies(o.topologies);
  if (!topologies.ok()) {
    std::cerr << topologies.status().message() << "\n";
    return kExitBadInput;  // unreadable or invalid: nothing was opened or written
  }
  const std::string db_path = o.db.empty() ? default_db(o.topologies.front()) : o.db;
  coordinator::StopSignals signals;  // before any thread (there is none here) and before the fork
  if (!signals.ok()) {
    print_error("run", "cannot watch SIGINT/SIGTERM (signalfd failed)");
    return kExitFailure;
  }
  auto ledger = coordinator::RestartLedger::create();
  if (ledger == nullptr) {
    print_error("run", "cannot map the shared restart counters (mmap failed)");
    return kExitFailure;
  }
  // A run SIGKILLed a moment ago leaves its coordinator dying (it follows
  // its supervisor by PR_SET_PDEATHSIG); let it release the database.
  coordinator::wait_for_database_unlocked(db_path, 2.0);
  coordinator::SupervisorOptions supervision;
  supervision.max_restarts = o.max_restarts;
  supervision.exit_stopped = kExitStopped;
  supervision.exit_failure = kExitFailure;
  return coordinator::supervise([&] { return run_coordinator(o, *topologies, db_path, signals, *ledger); }, signals,
                                *ledger, supervision, [](const std::string& line) { std::cerr << line << std::endl; });
}

}  // namespace

void add_run_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "Run experiments (topology files) on this machine, stored in SQLite");
  sub->add_option("topology", opts->topologies, "Topology files (TOML, docs/topology.md)")->required();
  sub->add_option("--db", opts->db, "Database file (default: <first topology's name>.db here)");
  sub->add_option("--workers", opts->workers,
                  "Local worker processes on loopback DDS (default: one per core; 0: evaluate in this process)");
  sub->add_option("--max-restarts", opts->max_restarts,
                  "Restarts of the coordinator process after a crash (a signal), each resuming from the database "
                  "(default: " + std::to_string(coordinator::SupervisorOptions{}.max_restarts) + ")");
  sub->add_option("--http", opts->http, "Serve the dashboard on ADDR:PORT (loopback only, e.g. 127.0.0.1:8080)");
  sub->add_option("--max-running-grounds", opts->max_running_grounds, "Grounds running at once (each keeps its population in memory; 0: no bound)")
      ->capture_default_str();
  sub->add_flag("--quiet", opts->quiet, "No progress; print only the summary");
  add_security_option(sub, opts->security);
  sub->add_flag("--no-figures", opts->no_figures,
                "Do not draw the figures (<db stem>-fitness.svg and <db stem>-best-tier<N>.svg next to the database)");
  commands.push_back({sub, [opts]() { return run_run(*opts); }});
}

}  // namespace mg::cli
