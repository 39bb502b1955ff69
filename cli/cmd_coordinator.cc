// `morphogrid coordinator [--tasks walk,jump] [--population P]
//  [--tournaments T] [--round-size R] [--seed S] [--eval-seconds X]
//  [--domain ID] [--batch-creatures N] [--lease-base S] [--timeout S]
//  [--min-workers N] [--bench-stand-in] [--json] [--quiet]`: the coordinator of the
// distributed runtime (docs/runtime.md). It runs one Tier-1 ground per
// listed task (coordinator/scheduler/run_spec.h) to the end, sending their
// rounds as batches over DDS to whatever workers announce themselves, and
// prints the run's digest (coordinator/scheduler/run_history.h): the same
// for any number of workers, lost or added workers included.
//
// Prints one line per ground and the digest, or with --json one object:
// digest, grounds (name, state, tournaments, best, mean, digest, message),
// evaluations, steps, seconds (wall time from the start of scheduling to
// the last applied step) and the scheduler's counters. Log lines go to standard error.
//
// Exit: 0 every ground finished; 1 a ground failed, DDS failed or
// --timeout passed; 2 bad command line; 130 stopped by SIGINT/SIGTERM.
//
// --bench-stand-in is a BENCHMARK MODE: only workers in the same mode get
// work, and their fitness is a stand-in (worker/service/stand_in.h).
#include <sys/signalfd.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/io.h"
#include "coordinator/scheduler/ground_driver.h"
#include "coordinator/scheduler/run_history.h"
#include "coordinator/scheduler/run_spec.h"
#include "coordinator/scheduler/runtime.h"
#include "coordinator/transport/dds_coordinator_transport.h"

namespace mg::cli {
namespace {

constexpr int kExitStopped = 130;

struct CoordinatorOptions {
  std::string tasks = "walk,jump";
  int population = 12;
  std::int64_t tournaments = 24;
  int round_size = 0;
  std::uint64_t seed = 1;
  double eval_seconds = 2.0;
  std::int64_t domain = -1;
  std::size_t batch_creatures = 24;
  double lease_base_s = 10.0;
  double timeout_s = 0.0;
  std::size_t min_workers = 0;
  bool stand_in = false;
  bool json = false;
  bool quiet = false;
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

// Records the history and the time of the last applied step.
class Clock : public coordinator::StepObserver {
 public:
  explicit Clock(coordinator::RunHistory& history) : history_(history) {}
  void on_step(std::size_t index, const coordinator::GroundRun& run, const coordinator::RoundPlan& plan,
               std::span<const proto::EvalResult> results, const coordinator::StepOutcome& outcome) override {
    history_.on_step(index, run, plan, results, outcome);
    last_ = std::chrono::steady_clock::now();
  }
  std::chrono::steady_clock::time_point last() const { return last_; }

 private:
  coordinator::RunHistory& history_;
  std::chrono::steady_clock::time_point last_{};
};

int run_coordinator(const CoordinatorOptions& o) {
  coordinator::RunSpec spec;
  auto tasks = coordinator::parse_task_list(o.tasks);
  if (!tasks.ok()) {
    print_error("coordinator", "--tasks: " + tasks.status().message());
    return kExitBadInput;
  }
  spec.tasks = *tasks;
  spec.seed = o.seed;
  spec.population = o.population;
  spec.tournaments = o.tournaments;
  spec.round_size = o.round_size;
  spec.eval_seconds = o.eval_seconds;
  if (o.domain < -1 || o.domain > 232) {
    print_error("coordinator", "--domain: must be in [0, 232], got " + std::to_string(o.domain));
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
  auto grounds = coordinator::make_grounds(spec);
  if (!grounds.ok()) {
    print_error("coordinator", grounds.status().message());
    return kExitBadInput;
  }

  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGTERM);
  sigaddset(&mask, SIGINT);
  const int stop_fd = sigprocmask(SIG_BLOCK, &mask, nullptr) == 0 ? signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC) : -1;
  if (stop_fd < 0) {
    print_error("coordinator", "cannot watch SIGTERM/SIGINT (signalfd failed)");
    return kExitFailure;
  }
  const std::uint32_t domain = o.domain < 0 ? coordinator::kDefaultDomain : static_cast<std::uint32_t>(o.domain);
  auto transport = coordinator::DdsCoordinatorTransport::create(domain);
  if (!transport.ok()) {
    print_error("coordinator", transport.status().message());
    close(stop_fd);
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
  if (!o.quiet) {
    log_line(std::string(o.stand_in ? "BENCHMARK STAND-IN MODE (no physics), " : "") + "running " +
             std::to_string(grounds->size()) + " grounds");
  }

  Status s = Status::ok();
  if (o.min_workers > 0) {
    s = runtime.run_until([&] { return runtime.scheduler().usable_workers() >= o.min_workers; },
                          {stop_fd, o.timeout_s});
  }
  coordinator::RunHistory history(grounds->size());
  Clock clock(history);
  const auto start = std::chrono::steady_clock::now();
  if (s.is_ok()) s = coordinator::run_grounds(runtime, *grounds, &clock, {stop_fd, o.timeout_s});
  close(stop_fd);
  const double seconds = std::chrono::duration<double>(clock.last() - start).count();

  const coordinator::SchedulerCounters& c = runtime.scheduler().counters();
  const Digest128 digest = history.run_digest(*grounds);
  bool all_finished = true;
  nlohmann::json ground_list = nlohmann::json::array();
  for (std::size_t i = 0; i < grounds->size(); ++i) {
    const coordinator::GroundRun& run = (*grounds)[i];
    const coordinator::PopulationStats stats = coordinator::population_stats(run.ground.state());
    all_finished = all_finished && run.state == proto::GroundState::kFinished;
    ground_list.push_back({{"name", run.name},
                           {"state", std::string(proto::ground_state_name(run.state))},
                           {"tournaments", run.ground.state().tournaments},
                           {"best", stats.best},
                           {"mean", stats.mean},
                           {"digest", history.ground_digest(i).hex()},
                           {"message", run.message}});
  }
  if (o.json) {
    std::cout << nlohmann::json{{"digest", digest.hex()},
                                {"stand_in", o.stand_in},
                                {"grounds", ground_list},
                                {"evaluations", history.evaluations()},
                                {"steps", history.steps()},
                                {"seconds", seconds},
                                {"counters", counters_json(c, runtime.transport_problems())}}
                     .dump()
              << "\n";
  } else {
    for (const auto& g : ground_list) {
      std::cout << g["name"].get<std::string>() << ": " << g["state"].get<std::string>() << ", "
                << g["tournaments"].get<std::int64_t>() << " tournaments, best " << g["best"].get<double>()
                << ", mean " << g["mean"].get<double>() << "\n";
    }
    std::cout << "digest " << digest.hex() << " (" << history.evaluations() << " evaluations, "
              << c.batches_completed << " batches, " << c.batches_reissued << " re-issued, "
              << c.results_late + c.results_duplicate + c.results_foreign << " results ignored)\n";
  }
  if (!s.is_ok()) {
    if (runtime.stopped()) return kExitStopped;
    print_error("coordinator", s.message());
    return kExitFailure;
  }
  if (!all_finished) {
    for (const coordinator::GroundRun& run : *grounds) {
      if (run.state == proto::GroundState::kFailed) print_error("coordinator", run.name + " failed: " + run.message);
    }
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void add_coordinator_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<CoordinatorOptions>();
  CLI::App* sub = app.add_subcommand("coordinator", "Run grounds on DDS workers");
  sub->add_option("--tasks", opts->tasks, "One Tier-1 ground per task: walk, jump, light")->capture_default_str();
  sub->add_option("--population", opts->population, "Population of every ground")->capture_default_str();
  sub->add_option("--tournaments", opts->tournaments, "Tournaments of every ground after the census")
      ->capture_default_str();
  sub->add_option("--round-size", opts->round_size, "Tournaments per round (0: population / 6)")->capture_default_str();
  sub->add_option("--seed", opts->seed, "Experiment seed")->capture_default_str();
  sub->add_option("--eval-seconds", opts->eval_seconds, "Measured simulated seconds per evaluation")
      ->capture_default_str();
  sub->add_option("--domain", opts->domain, "DDS domain id (default: the configuration's)");
  sub->add_option("--batch-creatures", opts->batch_creatures, "Most creatures in one batch")->capture_default_str();
  sub->add_option("--lease-base", opts->lease_base_s, "Batch lease: seconds on top of 1 ms per simulated step")
      ->capture_default_str();
  sub->add_option("--timeout", opts->timeout_s, "Give up after this many seconds (0: never)")->capture_default_str();
  sub->add_option("--min-workers", opts->min_workers, "Wait for this many workers before the first batch")
      ->capture_default_str();
  sub->add_flag("--bench-stand-in", opts->stand_in,
                "BENCHMARK MODE: use only stand-in workers (no physics); only for bench/bench_runtime");
  sub->add_flag("--json", opts->json, "Print one JSON object");
  sub->add_flag("--quiet", opts->quiet, "No log lines on standard error");
  commands.push_back({sub, [opts]() { return run_coordinator(*opts); }});
}

}  // namespace mg::cli
