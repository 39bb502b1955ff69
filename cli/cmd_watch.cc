// `morphogrid watch [--db FILE | --domain N] [--experiment ID]
//  [--interval S] [--once]`: a live view of experiments (docs/cli.md
// "watch"). On a terminal it redraws in place (ANSI cursor home + clear)
// every --interval seconds: the grounds with progress bars, best and mean,
// and the latest promotion events, the ones that just appeared marked NEW.
// Not on a terminal it prints one line per change: a ground that appeared
// or changed state, a new promotion, an experiment that ended.
//
// Reads the database read-only (never changing it), or listens to the
// cluster's DDS status topics. Memory is bounded: the previous report and
// the last kRecentPromotions promotion lines.
//
// Exit: 0 every experiment has ended (database mode), or after one view
// with --once; 130 on SIGINT/SIGTERM; 1 DDS or a database read failed; 2
// bad command line, no such database file, another schema version, an
// unknown --experiment id.
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "cli/io.h"
#include "cli/security_option.h"
#include "coordinator/service/stop_signals.h"
#include "coordinator/status/status_source.h"
#include "coordinator/status/status_text.h"
#include "coordinator/transport/dds_coordinator_transport.h"
#include "coordinator/transport/dds_status_reader.h"

namespace mg::cli {
namespace {

constexpr std::size_t kRecentPromotions = 12;
constexpr std::chrono::milliseconds kSlice{100};

struct WatchOptions {
  std::string db;
  std::int64_t experiment = 0;  // 0: all
  std::int64_t domain = -1;
  double interval_s = 1.0;
  bool once = false;
  std::string security;
};

int terminal_width() {
  winsize ws{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  return 100;
}

class Watch {
 public:
  Watch(coordinator::StatusSource& source, const WatchOptions& o, coordinator::StopSignals& stop)
      : source_(source), o_(o), stop_(stop), terminal_(isatty(STDOUT_FILENO) == 1) {}

  int run() {
    const auto interval = std::chrono::milliseconds(static_cast<std::int64_t>(o_.interval_s * 1000.0));
    bool first = true;
    for (;;) {
      bool stopped = false;
      auto report = next(first ? std::max(interval, std::chrono::milliseconds(1000)) : interval, first, stopped);
      if (stopped) return finish_stopped();
      if (!report.ok()) {
        print_error("watch", report.status().message());
        return exit_for(report.status());
      }
      show(*report, first);
      first = false;
      if (o_.once || (!source_.is_cluster() && coordinator::all_ended(*report))) return kExitOk;
    }
  }

 private:
  // The next report: a database after waiting `interval` (not before the
  // first); the cluster after listening for `interval`. An experiment not
  // heard of yet is an empty report (it may come), except with --once.
  Result<coordinator::StatusReport> next(std::chrono::milliseconds interval, bool first, bool& stopped) {
    if (!source_.is_cluster()) {
      if (!first && stop_.wait(static_cast<int>(interval.count()))) {
        stopped = true;
        return coordinator::StatusReport{};
      }
      return source_.read();
    }
    Result<coordinator::StatusReport> report = coordinator::StatusReport{};
    const auto deadline = std::chrono::steady_clock::now() + interval;
    do {
      report = source_.read(kSlice);
      if (stop_.wait(0)) {
        stopped = true;
        return report;
      }
    } while (std::chrono::steady_clock::now() < deadline);
    if (!report.ok() && report.status().code() == Status::Code::kNotFound && !o_.once) {
      coordinator::StatusReport empty;
      empty.source = "cluster";
      return empty;
    }
    return report;
  }

  void show(const coordinator::StatusReport& report, bool first) {
    const auto changes = coordinator::status_changes(previous_, report);
    if (terminal_) {
      bool any_new = false;
      for (const auto& c : changes) {
        if (c.kind != coordinator::StatusChange::Kind::kPromotion) continue;
        if (!any_new) fresh_from_ = recent_.size();
        any_new = true;
        recent_.push_back(c.text.substr(std::string("promotion ").size()));
      }
      if (first) fresh_from_ = recent_.size();  // what was there before watch started is not new
      while (recent_.size() > kRecentPromotions) {
        recent_.pop_front();
        fresh_from_ = fresh_from_ > 0 ? fresh_from_ - 1 : 0;
      }
      std::cout << "\x1b[H\x1b[2J" << coordinator::watch_screen(report, recent_, fresh_from_, terminal_width())
                << std::flush;
    } else {
      for (const auto& c : changes) std::cout << c.text << "\n";
      std::cout << std::flush;
    }
    previous_ = report;
  }

  int finish_stopped() {
    if (terminal_) std::cout << "\n";
    std::cout << std::flush;
    return kExitStopped;
  }

  coordinator::StatusSource& source_;
  const WatchOptions& o_;
  coordinator::StopSignals& stop_;
  bool terminal_;
  coordinator::StatusReport previous_;
  std::deque<std::string> recent_;  // at most kRecentPromotions
  std::size_t fresh_from_ = 0;
};

int run_watch(const WatchOptions& o) {
  if (o.domain < -1 || o.domain > 230) {
    print_error("watch", "--domain: must be in [0, 230], got " + std::to_string(o.domain));
    return kExitBadInput;
  }
  if (!(o.interval_s >= 0.05 && o.interval_s <= 3600.0)) {
    print_error("watch", "--interval: must be in [0.05, 3600] seconds, got " + std::to_string(o.interval_s));
    return kExitBadInput;
  }
  if (!o.db.empty() && o.domain >= 0) {
    print_error("watch", "--db and --domain: give one (a database or the cluster)");
    return kExitBadInput;
  }
  auto security = security_dir(o.security);
  if (!security.ok()) {
    print_error("watch", security.status().message());
    return kExitBadInput;
  }
  coordinator::StopSignals stop;
  if (!stop.ok()) {
    print_error("watch", "signalfd: cannot create");
    return kExitFailure;
  }
  const std::optional<std::int64_t> experiment = o.experiment > 0 ? std::optional(o.experiment) : std::nullopt;
  const std::uint32_t domain = o.domain < 0 ? coordinator::kDefaultDomain : static_cast<std::uint32_t>(o.domain);
  auto source = o.db.empty() ? coordinator::open_cluster_status(domain, experiment, *security)
                             : coordinator::StatusSource::open_database(o.db, experiment);
  if (!source.ok()) {
    print_error("watch", source.status().message());
    return exit_for(source.status());
  }
  Watch watch(**source, o, stop);
  return watch.run();
}

}  // namespace

void add_watch_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<WatchOptions>();
  CLI::App* sub = app.add_subcommand("watch", "Live view of grounds and promotion events (database or cluster)");
  sub->add_option("--db", opts->db, "Database file (read-only); without it, listen to the cluster over DDS");
  sub->add_option("--domain", opts->domain, "DDS domain id (default: the configuration's)");
  add_security_option(sub, opts->security);
  sub->add_option("--experiment", opts->experiment, "Only this experiment id")->check(CLI::PositiveNumber);
  sub->add_option("--interval", opts->interval_s, "Seconds between updates")->capture_default_str();
  sub->add_flag("--once", opts->once, "Show one view and exit");
  commands.push_back({sub, [opts]() { return run_watch(*opts); }});
}

}  // namespace mg::cli
