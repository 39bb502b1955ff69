// `morphogrid run TOPOLOGY... [--db FILE] [--workers N] [--http ADDR:PORT]
//  [--quiet] [--no-figures]`: runs experiments to the end on this machine, keeping
// everything in a SQLite database (docs/cli.md "run", docs/topology.md,
// docs/schema.md).
//
// The embedded default: a coordinator (the experiment runner over the
// distributed runtime, as `morphogrid coordinator` has it) plus N local
// `morphogrid worker --procs 1` processes (default: one per core) on a
// loopback DDS domain of this run's own (cli/local_workers.h). --workers 0
// evaluates in this process instead (cli/local_evaluator.h, through an
// InProcessBackend). Either way the database ends with the same digest.
// With workers, ground statuses and promotion events are published on DDS
// (cli/run_publish.h), and --http serves the dashboard
// (cli/dashboard_wiring.h) with the live workers.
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
// two figures are drawn next to the database, unless --no-figures: the
// fitness figure (cli/plot_cairo.h) as <db stem>-fitness.svg and a
// time-lapse of the best creature of its highest tier (cli/replay.h) as
// <db stem>-best-tier<N>.svg (<db stem>-<experiment>-... with several
// experiments).
//
// SIGINT/SIGTERM stop the run after the commit in progress (exit 130) and
// stop the workers; the database is consistent at every instant anyway.
// Exit 1: an experiment failed, or the store, DDS or the workers failed.
//
// Test hook: MG_TEST_PAUSE_IN_COMMIT=N makes the Nth step commit of this
// process print "paused inside commit N" on stderr and sleep inside its
// transaction for MG_TEST_PAUSE_SECONDS (default 60) before committing, so
// a test can kill the process mid-transaction.
#include <sys/signalfd.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "cli/dashboard_wiring.h"
#include "cli/io.h"
#include "cli/local_evaluator.h"
#include "cli/local_workers.h"
#include "cli/plot_cairo.h"
#include "cli/progress.h"
#include "cli/replay.h"
#include "cli/run_publish.h"
#include "cli/run_summary.h"
#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/scheduler/runtime.h"
#include "coordinator/scheduler/runtime_backend.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "coordinator/transport/dds_coordinator_transport.h"

namespace mg::cli {
namespace {

constexpr int kMaxWorkers = 1024;

struct RunOptions {
  std::vector<std::string> topologies;
  std::string db;
  int workers = -1;  // -1: one per core
  std::string http;
  bool quiet = false;
  bool no_figures = false;
};

// SIGINT and SIGTERM, blocked and read through a signalfd, so a signal is
// noticed between commits and never interrupts one. REQUIRES: constructed
// before any thread exists.
class StopSignals {
 public:
  StopSignals() {
    sigemptyset(&mask_);
    sigaddset(&mask_, SIGINT);
    sigaddset(&mask_, SIGTERM);
    if (sigprocmask(SIG_BLOCK, &mask_, &old_) == 0) fd_ = signalfd(-1, &mask_, SFD_NONBLOCK | SFD_CLOEXEC);
  }
  ~StopSignals() {
    if (fd_ >= 0) ::close(fd_);
    sigprocmask(SIG_SETMASK, &old_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  bool ok() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  // True once a signal arrived (remembers it).
  bool stop_requested() {
    signalfd_siginfo info{};
    while (fd_ >= 0 && ::read(fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
      signal_ = static_cast<int>(info.ssi_signo);
    }
    return signal_ != 0;
  }
  const char* name() const { return signal_ == SIGTERM ? "SIGTERM" : "SIGINT"; }

 private:
  sigset_t mask_{};
  sigset_t old_{};
  int fd_ = -1;
  int signal_ = 0;
};

std::string default_db(const std::string& topology) {
  return std::filesystem::path(topology).stem().string() + ".db";
}

// Next to the database: <stem>-<what>.svg, or <stem>-<experiment>-<what>.svg
// when the run has several experiments.
std::string figure_path(const std::string& db_path, const std::string& experiment, bool several,
                        const std::string& what) {
  const std::filesystem::path db(db_path);
  const std::string name = db.stem().string() + (several ? "-" + experiment : "") + "-" + what + ".svg";
  return (db.parent_path() / name).string();
}

// The creature a run's time-lapse shows: the best valid evaluation of the
// experiment's highest tier (ties: the earlier ground). Empty when no
// ground of that tier has a valid evaluation.
struct BestCreature {
  coordinator::IndividualRef individual;
  int tier = 1;
  std::string ground;
  double fitness = 0.0;
};

Result<std::optional<BestCreature>> best_of_top_tier(const coordinator::Store& store, std::int64_t experiment) {
  auto grounds = store.grounds(experiment);
  MG_RETURN_IF_ERROR(grounds);
  int top = 1;
  for (const coordinator::GroundRow& g : *grounds) top = std::max(top, g.tier);
  std::optional<BestCreature> best;
  for (const coordinator::GroundRow& g : *grounds) {
    if (g.tier != top) continue;
    auto e = store.best_evaluation(g.id);
    MG_RETURN_IF_ERROR(e);
    if (!e->has_value() || (best && (*e)->fitness <= best->fitness)) continue;
    auto ref = store.individual_ref(g.id, (*e)->individual);
    MG_RETURN_IF_ERROR(ref);
    best = BestCreature{*ref, g.tier, g.label, (*e)->fitness};
  }
  return best;
}

// Draws an ended experiment's figures next to the database: the fitness
// figure and a time-lapse of its best top-tier creature. A figure that
// cannot be drawn is only reported.
void draw_figures(const coordinator::Store& store, std::int64_t id, const std::string& name, bool several,
                  const std::string& db_path, std::vector<std::string>& figures) {
  const std::string plot = figure_path(db_path, name, several, "fitness");
  const Status drawn = write_fitness_plot(store, id, plot, coordinator::PlotGrouping::kAuto);
  if (drawn.is_ok()) {
    figures.push_back(plot + "  (fitness against tournaments)");
  } else {
    print_error("run", "fitness figure not written: " + drawn.message());
  }
  auto best = best_of_top_tier(store, id);
  if (!best.ok()) {
    print_error("run", "time-lapse not drawn: " + best.status().message());
    return;
  }
  if (!best->has_value()) return;
  const BestCreature& b = **best;
  const std::string lapse = figure_path(db_path, name, several, "best-tier" + std::to_string(b.tier));
  const Status replayed = write_replay(store, b.individual.id, lapse, ReplayOptions{});
  if (replayed.is_ok()) {
    figures.push_back(lapse + "  (time-lapse of the best Tier-" + std::to_string(b.tier) + " creature, individual " +
                      std::to_string(b.individual.id) + " of " + b.ground + ")");
  } else {
    print_error("run", "time-lapse not drawn: " + replayed.message());
  }
}

int default_workers() {
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 1 : static_cast<int>(std::min(cores, static_cast<unsigned>(kMaxWorkers)));
}

void install_pause_hook(coordinator::Store& store) {
  const char* pause = std::getenv("MG_TEST_PAUSE_IN_COMMIT");
  if (pause == nullptr) return;
  const long target = std::strtol(pause, nullptr, 10);
  const char* secs = std::getenv("MG_TEST_PAUSE_SECONDS");
  const long seconds = secs != nullptr ? std::strtol(secs, nullptr, 10) : 60;
  auto count = std::make_shared<long>(0);
  store.set_commit_hook([target, seconds, count](std::string_view what) {
    if (what != "commit_step" || ++*count != target) return;
    std::cerr << "paused inside commit " << target << std::endl;
    std::this_thread::sleep_for(std::chrono::seconds(seconds));
  });
}

// The evaluation side of a run: local workers over DDS, or this process.
struct Engine {
  std::optional<LocalSession> session;
  std::unique_ptr<LocalWorkers> workers;
  std::unique_ptr<coordinator::DdsCoordinatorTransport> transport;
  std::unique_ptr<coordinator::Runtime> runtime;
  std::unique_ptr<LocalEvaluator> evaluator;
  std::unique_ptr<coordinator::EvalBackend> backend;
  LiveWorkers live;
};

Status start_engine(Engine& engine, int workers, int stop_fd) {
  if (workers == 0) {
    engine.evaluator = std::make_unique<LocalEvaluator>();
    engine.backend = std::make_unique<coordinator::InProcessBackend>(*engine.evaluator, "local");
    return Status::ok();
  }
  std::random_device source;
  const std::uint64_t session = (static_cast<std::uint64_t>(source()) << 32) ^ source();
  engine.session = make_local_session(session);
  // Fork the workers before this process has DDS threads.
  LocalWorkerOptions wo;
  wo.count = workers;
  auto started = LocalWorkers::start(*engine.session, wo);
  MG_RETURN_IF_ERROR(started);
  engine.workers = std::move(started).value();
  auto transport = coordinator::DdsCoordinatorTransport::create(engine.session->domain, engine.session->config);
  MG_RETURN_IF_ERROR(transport);
  engine.transport = std::move(transport).value();
  coordinator::SchedulerSettings settings;
  settings.session = session;
  engine.runtime = std::make_unique<coordinator::Runtime>(*engine.transport, settings);
  coordinator::RuntimeBackendSettings backend_settings;
  backend_settings.stop_fd = stop_fd;
  engine.backend = std::make_unique<coordinator::RuntimeBackend>(*engine.runtime, backend_settings);
  return Status::ok();
}

Result<std::vector<std::int64_t>> attach_topologies(coordinator::Store& store, coordinator::Runner& runner,
                                                    const std::vector<coordinator::Topology>& topologies,
                                                    const std::string& db_path, bool quiet) {
  auto existing = store.experiments();
  MG_RETURN_IF_ERROR(existing);
  std::vector<std::int64_t> ids;
  for (const coordinator::Topology& t : topologies) {
    if (const coordinator::ExperimentRow* stored = coordinator::find_stored_experiment(*existing, t.name, t.text)) {
      const bool running = stored->status == coordinator::ExperimentStage::kRunning;
      if (!quiet) {
        std::cout << "[" << t.name << "] " << (running ? "resuming" : "already ended:") << " experiment "
                  << stored->id << " in " << db_path << "\n";
      }
      MG_RETURN_IF_ERROR(runner.attach(stored->id));
      ids.push_back(stored->id);
    } else {
      auto id = runner.submit(t);
      MG_RETURN_IF_ERROR(id);
      ids.push_back(*id);
      if (!quiet) std::cout << "[" << t.name << "] experiment " << *id << " in " << db_path << "\n";
    }
  }
  std::cout.flush();
  return ids;
}

int run_run(const RunOptions& o) {
  if (o.workers < -1 || o.workers > kMaxWorkers) {
    print_error("run", "--workers: must be in [0, " + std::to_string(kMaxWorkers) + "], got " +
                           std::to_string(o.workers));
    return kExitBadInput;
  }
  std::vector<coordinator::Topology> topologies;
  for (const std::string& path : o.topologies) {
    auto t = coordinator::load_topology_file(path);
    if (!t.ok()) {
      std::cerr << t.status().message() << "\n";
      return kExitBadInput;  // unreadable or invalid: nothing was opened or written
    }
    topologies.push_back(std::move(t).value());
  }
  const std::string db_path = o.db.empty() ? default_db(o.topologies.front()) : o.db;
  StopSignals signals;  // before any thread
  if (!signals.ok()) {
    print_error("run", "cannot watch SIGINT/SIGTERM (signalfd failed)");
    return kExitFailure;
  }
  const int workers = o.workers < 0 ? default_workers() : o.workers;
  Engine engine;
  // The dashboard first, so a bad --http address changes nothing; its
  // requests open the database read-only, which exists a moment later.
  std::unique_ptr<coordinator::Dashboard> dashboard;
  if (!o.http.empty()) {
    auto d = start_dashboard(o.http, db_path, workers > 0 ? engine.live.getter() : std::function<nlohmann::json()>());
    if (!d.ok()) {
      print_error("run", d.status().message());
      return exit_for(d.status());
    }
    dashboard = std::move(d).value();
  }
  auto opened = coordinator::Store::open(db_path, coordinator::Store::Mode::kReadWrite);
  if (!opened.ok()) {
    print_error("run", opened.status().message());
    return exit_for(opened.status());
  }
  coordinator::Store& store = **opened;
  install_pause_hook(store);
  if (const Status s = start_engine(engine, workers, signals.fd()); !s.is_ok()) {
    print_error("run", s.message());
    return kExitFailure;
  }

  const Progress::Mode mode = o.quiet                    ? Progress::Mode::kQuiet
                              : isatty(STDERR_FILENO) != 0 ? Progress::Mode::kBars
                                                           : Progress::Mode::kLines;
  Progress progress(mode, store, std::cerr);
  if (engine.session && !o.quiet) {
    progress.message("run: " + std::to_string(workers) + " local worker" + (workers == 1 ? "" : "s") +
                     " on loopback DDS domain " + std::to_string(engine.session->domain) + " (" +
                     engine.session->tag + ")");
  }
  coordinator::RunnerOptions options;
  options.on_event = [&](const coordinator::RunnerEvent& ev) {
    progress.on_event(ev);
    if (!engine.transport) return;
    const Status published = publish_runner_event(*engine.transport, store, ev);
    if (!published.is_ok()) progress.message("run: not published on DDS: " + published.message());
  };
  coordinator::Runner runner(store, *engine.backend, options);
  auto ids = attach_topologies(store, runner, topologies, db_path, o.quiet);
  if (!ids.ok()) {
    print_error("run", ids.status().message());
    return exit_for(ids.status());
  }
  for (std::int64_t id : *ids) progress.add_experiment(id);

  Status workers_failed = Status::ok();
  const Status ran = runner.run([&] {
    if (engine.workers) {
      workers_failed = engine.workers->check();
      engine.live.update(engine.runtime->scheduler());
    }
    progress.tick();
    return signals.stop_requested() || !workers_failed.is_ok();
  });
  progress.finish();
  dashboard.reset();
  if (engine.workers) engine.workers->stop();
  if (!ran.is_ok() || !workers_failed.is_ok()) {
    const Status& s = !ran.is_ok() ? ran : workers_failed;
    print_error("run", s.message());
    return ran.is_ok() ? kExitFailure : exit_for(s);
  }
  bool any_failed = false;
  std::vector<std::string> figures;
  for (std::int64_t id : *ids) {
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
    draw_figures(store, id, e->name, ids->size() > 1, db_path, figures);
  }
  print_summary_footer(db_path, figures, std::cout);
  if (signals.stop_requested() && runner.has_work()) {
    std::cout << "stopped by " << signals.name() << " after the latest commit; run the same command to resume\n";
    return kExitStopped;
  }
  return any_failed ? kExitFailure : kExitOk;
}

}  // namespace

void add_run_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "Run experiments (topology files) on this machine, stored in SQLite");
  sub->add_option("topology", opts->topologies, "Topology files (TOML, docs/topology.md)")->required();
  sub->add_option("--db", opts->db, "Database file (default: <first topology's name>.db here)");
  sub->add_option("--workers", opts->workers,
                  "Local worker processes on loopback DDS (default: one per core; 0: evaluate in this process)");
  sub->add_option("--http", opts->http, "Serve the dashboard on ADDR:PORT (loopback only, e.g. 127.0.0.1:8080)");
  sub->add_flag("--quiet", opts->quiet, "No progress; print only the summary");
  sub->add_flag("--no-figures", opts->no_figures,
                "Do not draw the figures (<db stem>-fitness.svg and <db stem>-best-tier<N>.svg next to the database)");
  commands.push_back({sub, [opts]() { return run_run(*opts); }});
}

}  // namespace mg::cli
