// `morphogrid run TOPOLOGY... [--db FILE] [--quiet]`: runs experiments to
// the end in this process, keeping everything in a SQLite database
// (docs/topology.md, docs/schema.md).
//
// Every topology is validated before the database is opened: a bad one
// prints "file:line:column: key.path: message" and exits 2 with nothing
// written. An experiment whose topology text is already in the database is
// resumed (or reported, if it has ended) instead of started again, so
// running the same command after a crash or Ctrl-C continues where the
// last commit left off. Several topologies run at once, sharing the
// evaluations fairly.
//
// The embedded default evaluates in this process (cli/local_evaluator.h)
// through an InProcessBackend; another EvalBackend (local worker
// processes, the DDS runtime) changes only make_backend() below.
//
// SIGINT/SIGTERM stop the run after the commit in progress (exit 130); the
// database is consistent at every instant anyway.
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
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/commands.h"
#include "cli/io.h"
#include "cli/local_evaluator.h"
#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"

namespace mg::cli {
namespace {

constexpr int kExitInterrupted = 130;

struct RunOptions {
  std::vector<std::string> topologies;
  std::string db;
  bool quiet = false;
};

// SIGINT and SIGTERM, blocked and read through a signalfd, so a signal is
// noticed between commits and never interrupts one.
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

int exit_for(const Status& s) {
  return s.code() == Status::Code::kInvalidArgument || s.code() == Status::Code::kCorruption ||
                 s.code() == Status::Code::kNotFound
             ? kExitBadInput
             : kExitFailure;
}

std::unique_ptr<coordinator::EvalBackend> make_backend(coordinator::Evaluator& evaluator) {
  return std::make_unique<coordinator::InProcessBackend>(evaluator, "local");
}

// Progress: ground starts and ends, and one line per ground each time it
// passes another tenth of its tournaments.
class Progress {
 public:
  explicit Progress(bool quiet) : quiet_(quiet) {}
  void operator()(const coordinator::RunnerEvent& ev) {
    using Kind = coordinator::RunnerEvent::Kind;
    if (quiet_) return;
    const std::string who = "[" + ev.experiment_name + "] ";
    switch (ev.kind) {
      case Kind::kGroundStarted: std::cout << who << ev.ground << ": started, " << ev.message << "\n"; break;
      case Kind::kStepCommitted: {
        const std::int64_t tenth = ev.total_tournaments > 0 ? ev.tournaments * 10 / ev.total_tournaments : 10;
        auto& last = shown_[std::to_string(ev.experiment) + "/" + ev.ground];
        if (tenth <= last) return;
        last = tenth;
        std::cout << who << ev.ground << ": tournament " << ev.tournaments << "/" << ev.total_tournaments;
        if (ev.stats.valid > 0) std::cout << "  best " << ev.stats.best << "  mean " << ev.stats.mean;
        std::cout << "\n";
        break;
      }
      case Kind::kGroundFinished: std::cout << who << ev.ground << ": finished, " << ev.message << "\n"; break;
      case Kind::kGroundFailed: std::cout << who << ev.ground << ": FAILED: " << ev.message << "\n"; break;
      case Kind::kExperimentFinished: std::cout << who << "experiment " << ev.message << "\n"; break;
    }
    std::cout.flush();
  }

 private:
  bool quiet_;
  std::map<std::string, std::int64_t> shown_;
};

Status print_summary(const coordinator::Store& store, std::int64_t id) {
  auto e = store.experiment(id);
  MG_RETURN_IF_ERROR(e);
  auto grounds = store.summary(id);
  MG_RETURN_IF_ERROR(grounds);
  auto digest = store.experiment_digest(id);
  MG_RETURN_IF_ERROR(digest);
  std::cout << "experiment " << id << " \"" << e->name << "\": " << coordinator::status_name(e->status);
  if (!e->error.empty()) std::cout << " (" << e->error << ")";
  std::cout << "\n";
  for (const coordinator::GroundSummary& g : *grounds) {
    std::cout << "  " << g.label << " (tier " << g.tier << "): " << coordinator::status_name(g.status) << ", "
              << g.tournaments_done << " tournaments, " << g.evaluations << " evaluations";
    if (g.best) std::cout << ", best " << *g.best << ", mean " << *g.mean;
    if (!g.pool.empty()) std::cout << ", " << g.promoted << " promoted into " << g.pool;
    if (!g.error.empty()) std::cout << ", error: " << g.error;
    std::cout << "\n";
  }
  std::cout << "  digest " << digest->hex() << "\n";
  return Status::ok();
}

int run_run(const RunOptions& o) {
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
  auto opened = coordinator::Store::open(db_path, coordinator::Store::Mode::kReadWrite);
  if (!opened.ok()) {
    print_error("run", opened.status().message());
    return exit_for(opened.status());
  }
  coordinator::Store& store = **opened;

  if (const char* pause = std::getenv("MG_TEST_PAUSE_IN_COMMIT")) {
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

  StopSignals signals;
  if (!signals.ok()) {
    print_error("run", "cannot watch SIGINT/SIGTERM (signalfd failed)");
    return kExitFailure;
  }
  LocalEvaluator evaluator;
  auto backend = make_backend(evaluator);
  Progress progress(o.quiet);
  coordinator::RunnerOptions options;
  options.on_event = [&progress](const coordinator::RunnerEvent& ev) { progress(ev); };
  coordinator::Runner runner(store, *backend, options);

  auto existing = store.experiments();
  if (!existing.ok()) {
    print_error("run", existing.status().message());
    return exit_for(existing.status());
  }
  std::vector<std::int64_t> ids;
  for (const coordinator::Topology& t : topologies) {
    const coordinator::ExperimentRow* stored = coordinator::find_stored_experiment(*existing, t.name, t.text);
    Status s;
    if (stored != nullptr) {
      const bool running = stored->status == coordinator::ExperimentStage::kRunning;
      if (!o.quiet) {
        std::cout << "[" << t.name << "] " << (running ? "resuming" : "already ended:") << " experiment "
                  << stored->id << " in " << db_path << "\n";
      }
      s = runner.attach(stored->id);
      ids.push_back(stored->id);
    } else {
      auto id = runner.submit(t);
      s = id.ok() ? Status::ok() : id.status();
      if (id.ok()) {
        ids.push_back(*id);
        if (!o.quiet) std::cout << "[" << t.name << "] experiment " << *id << " in " << db_path << "\n";
      }
    }
    if (!s.is_ok()) {
      print_error("run", s.message());
      return exit_for(s);
    }
  }

  const Status ran = runner.run([&signals] { return signals.stop_requested(); });
  if (!ran.is_ok()) {
    print_error("run", ran.message());
    return exit_for(ran);
  }
  for (std::int64_t id : ids) {
    const Status s = print_summary(store, id);
    if (!s.is_ok()) {
      print_error("run", s.message());
      return kExitFailure;
    }
  }
  std::cout << "database " << db_path << "\n";
  if (signals.stop_requested() && runner.has_work()) {
    std::cout << "stopped by " << signals.name() << " after the latest commit; run the same command to resume\n";
    return kExitInterrupted;
  }
  return kExitOk;
}

}  // namespace

void add_run_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "Run experiments (topology files) in this process, stored in SQLite");
  sub->add_option("topology", opts->topologies, "Topology files (TOML, docs/topology.md)")->required();
  sub->add_option("--db", opts->db, "Database file (default: <first topology's name>.db here)");
  sub->add_flag("--quiet", opts->quiet, "Print only the summary");
  commands.push_back({sub, [opts]() { return run_run(*opts); }});
}

}  // namespace mg::cli
