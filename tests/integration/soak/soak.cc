#include "tests/integration/soak/soak.h"

#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "proto/rng.h"
#include "tests/integration/runtime/child_process.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"

namespace mg::testing {
namespace {

constexpr double kRunTimeout = 600.0;    // the coordinator's --timeout; only a fault reaches it
constexpr double kStepTimeout = 180.0;   // for the next batches after a fault
constexpr double kStopTimeout = 60.0;

std::string topology_text(const SoakPlan& p) {
  return fill_test_data("two_tier.toml",
                        {{"name", "soak"},
                         {"seed", std::to_string(p.seed)},
                         {"walk", "replicas = " + std::to_string(p.walk_replicas) + "\npopulation = " +
                                      std::to_string(p.population) + "\ntournaments = " + std::to_string(p.tournaments) +
                                      "\neval_seconds = 2"},
                         {"more_grounds", ""},
                         {"vision", "\"svd\", \"sva\""},
                         {"follow", "population = 12\ntournaments = 24\neval_seconds = 2"},
                         {"light", "start_distance = 5.0, sensing_radius = 10.0"}});
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// The digest of `morphogrid run --workers 0` (no DDS, no faults).
std::string undisturbed_digest(const std::string& dir, const std::string& topology) {
  Child run({"run", topology, "--db", dir + "/ref.db", "--workers", "0", "--quiet", "--no-figures"}, dir, "ref");
  EXPECT_EQ(run.wait(kRunTimeout), std::optional<int>(0)) << run.err();
  Child digest({"digest", "--db", dir + "/ref.db"}, dir, "digest");
  EXPECT_EQ(digest.wait(kStopTimeout), std::optional<int>(0)) << digest.err();
  return trimmed(digest.out());
}

std::string integrity(const std::string& path) {
  sqlite3* db = nullptr;
  std::string out = "cannot open";
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW) {
      const auto* text = sqlite3_column_text(st, 0);
      out = text != nullptr ? reinterpret_cast<const char*>(text) : "";
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(db);
  return out;
}

// Processes whose command line holds `marker` (none must outlive the soak).
std::vector<std::string> processes_with(const std::string& marker) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string pid = entry.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(entry.path() / "cmdline", std::ios::binary);
    std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(marker) != std::string::npos) found.push_back(pid + ": " + cmdline);
  }
  return found;
}

enum class Fault { kKillWorker, kAddWorker, kRemoveWorker, kKillCoordinator };

class Soak {
 public:
  Soak(const SoakPlan& plan, const std::string& dir)
      : plan_(plan), dir_(dir), tag_("soak" + std::to_string(getpid()) + "w"), rng_(plan.seed) {}

  void run() {
    std::ofstream(dir_ + "/soak.toml") << topology_text(plan_);
    const std::string reference = undisturbed_digest(dir_, dir_ + "/soak.toml");
    ASSERT_EQ(reference.size(), 32u) << reference;
    for (int i = 0; i < plan_.workers; ++i) add_worker();
    start_coordinator(true);
    for (const Fault f : faults()) {
      ASSERT_TRUE(coordinator_->running()) << "the run ended before every fault was made; make the topology bigger";
      ASSERT_TRUE(await_more_batches(static_cast<int>(rng_.range(2, 6)))) << "no batches published\n"
                                                                          << coordinator_->err();
      act(f);
    }
    const auto status = coordinator_->wait(kRunTimeout + 30.0);
    ASSERT_EQ(status, std::optional<int>(0)) << coordinator_->err();
    const auto j = nlohmann::json::parse(coordinator_->out(), nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << coordinator_->out();
    EXPECT_EQ(j["digest"], reference);
    EXPECT_EQ(j["experiments"][0]["status"], "finished");
    for (auto& w : live_) {
      w->signal(SIGTERM);
      EXPECT_EQ(w->wait(kStopTimeout), std::optional<int>(0)) << w->err();
    }
    EXPECT_EQ(integrity(dir_ + "/run.db"), "ok");
    EXPECT_EQ(kills_, plan_.worker_kills);
    EXPECT_EQ(restarts_, plan_.coordinator_kills);
    // A worker's evaluator processes end just after it does.
    const auto leftovers = [&] {
      auto p = processes_with(tag_);
      auto q = processes_with(dir_ + "/run.db");
      p.insert(p.end(), q.begin(), q.end());
      return p;
    };
    wait_for([&] { return leftovers().empty(); }, kStopTimeout);
    EXPECT_EQ(leftovers(), std::vector<std::string>{});
  }

 private:
  std::vector<Fault> faults() {
    std::vector<Fault> f;
    f.insert(f.end(), static_cast<std::size_t>(plan_.worker_kills), Fault::kKillWorker);
    f.insert(f.end(), static_cast<std::size_t>(plan_.worker_adds), Fault::kAddWorker);
    f.insert(f.end(), static_cast<std::size_t>(plan_.worker_removes), Fault::kRemoveWorker);
    f.insert(f.end(), static_cast<std::size_t>(plan_.coordinator_kills), Fault::kKillCoordinator);
    for (std::size_t i = f.size(); i > 1; --i) std::swap(f[i - 1], f[rng_.below(i)]);  // Fisher-Yates
    return f;
  }

  void act(Fault f) {
    switch (f) {
      case Fault::kKillWorker: {
        std::unique_ptr<Child> w = take_random_worker();
        w->signal_group(SIGKILL);
        EXPECT_EQ(w->wait(kStopTimeout), std::optional<int>(128 + SIGKILL));
        gone_.push_back(std::move(w));
        ++kills_;
        add_worker();  // the cluster keeps its size
        break;
      }
      case Fault::kAddWorker:
        add_worker();
        break;
      case Fault::kRemoveWorker: {
        if (live_.size() < 2) add_worker();
        std::unique_ptr<Child> w = take_random_worker();
        // A removal is of a worker that serves: one signalled before its
        // start blocked SIGTERM (a few ms after exec, longer on a loaded
        // machine) dies by the signal instead of draining.
        EXPECT_TRUE(wait_for([&] { return !lines_with(w->err(), "serving with").empty() || !w->running(); },
                             kStepTimeout))
            << w->err();
        w->signal(SIGTERM);
        EXPECT_EQ(w->wait(kStopTimeout), std::optional<int>(0)) << w->err();
        gone_.push_back(std::move(w));
        break;
      }
      case Fault::kKillCoordinator:
        coordinator_->signal(SIGKILL);
        EXPECT_EQ(coordinator_->wait(kStopTimeout), std::optional<int>(128 + SIGKILL));
        ++restarts_;
        start_coordinator(false);
        break;
    }
  }

  void add_worker() {
    const std::string name = tag_ + std::to_string(next_worker_++);
    live_.push_back(std::make_unique<Child>(
        std::vector<std::string>{"worker", "--domain", std::to_string(plan_.domain), "--name", name, "--procs", "1",
                                 "--log-batches", "--drain-timeout", "5"},
        dir_, name));
  }

  std::unique_ptr<Child> take_random_worker() {
    const std::size_t i = rng_.below(live_.size());
    std::unique_ptr<Child> w = std::move(live_[i]);
    live_.erase(live_.begin() + static_cast<std::ptrdiff_t>(i));
    return w;
  }

  // The first start submits the topology; a restart resumes the database's
  // running experiment.
  void start_coordinator(bool first) {
    std::vector<std::string> args = {"coordinator", "--db", dir_ + "/run.db"};
    if (first) args.push_back(dir_ + "/soak.toml");
    const std::vector<std::string> rest = {"--domain", std::to_string(plan_.domain), "--batch-creatures", "3",
                                           "--lease-base", "2", "--sync", "normal", "--json",
                                           "--timeout", std::to_string(kRunTimeout)};
    args.insert(args.end(), rest.begin(), rest.end());
    coordinator_ = std::make_unique<Child>(args, dir_, "coordinator" + std::to_string(restarts_));
  }

  std::size_t published() {
    std::size_t n = 0;
    for (const auto* set : {&live_, &gone_}) {
      for (const auto& w : *set) n += lines_with(w->err(), "published batch").size();
    }
    return n;
  }

  bool await_more_batches(int n) {
    const std::size_t target = published() + static_cast<std::size_t>(n);
    return wait_for([&] { return published() >= target || !coordinator_->running(); }, kStepTimeout) &&
           coordinator_->running();
  }

  SoakPlan plan_;
  std::string dir_;
  std::string tag_;  // in every worker's name
  Rng rng_;
  std::unique_ptr<Child> coordinator_;
  std::vector<std::unique_ptr<Child>> live_;
  std::vector<std::unique_ptr<Child>> gone_;  // killed or removed, kept for their logs
  int next_worker_ = 0;
  int kills_ = 0;
  int restarts_ = 0;
};

}  // namespace

void run_soak(const SoakPlan& plan) {
  const TestDir tmp("soak");
  Soak soak(plan, tmp.path());
  soak.run();
}

}  // namespace mg::testing
