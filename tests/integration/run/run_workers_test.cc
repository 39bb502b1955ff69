// `morphogrid run` with local worker processes, end to end on
// experiments/smoke.toml: the same database digest with 0, 1 and 2
// workers; the promotion events it publishes on DDS are the store's
// promotions; its summary names the promoted individuals by their
// user-facing ids; SIGINT stops it after a commit with exit 130 and no
// worker left, and running it again ends with the undisturbed digest; a
// SIGKILLed run leaves no process behind; on a terminal it draws progress
// bars. The smoke run's fitness figure is kept as a test artifact.
//
// Synchronisation is by polling the database and the processes' output,
// never by sleeping a fixed time; every child is killed when a test fails
// (tests/integration/runtime/child_process.h).
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "coordinator/service/local_workers.h"
#include "coordinator/store/store.h"
#include "proto/genome/binary_codec.h"
#include "proto/idl/dds_handle.h"
#include "proto/idl/wire.h"
#include "tests/integration/run/supervised_run.h"
#include "tests/integration/runtime/child_process.h"
#include "tests/support/chromium.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

constexpr double kRunTimeout = 240.0;

std::string smoke_path() { return std::string(MG_SOURCE_DIR) + "/experiments/smoke.toml"; }

// Every descendant of `root`.
std::vector<pid_t> descendants(pid_t root) {
  std::vector<pid_t> out;
  std::vector<pid_t> todo = {root};
  while (!todo.empty()) {
    const pid_t p = todo.back();
    todo.pop_back();
    for (pid_t c : children_of(p)) {
      out.push_back(c);
      todo.push_back(c);
    }
  }
  return out;
}

// Alive and not a zombie.
bool alive(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const std::size_t close = text.rfind(')');
  return close != std::string::npos && close + 2 < text.size() && text[close + 2] != 'Z';
}

// Subscribes to mg_promotion of a run, from its announced domain and tag
// ("run: N local workers on loopback DDS domain D (TAG)").
class PromotionListener {
 public:
  PromotionListener(std::uint32_t domain, const std::string& tag) {
    domain_ = dds_create_domain(domain, coordinator::loopback_dds_config(tag).c_str());
    EXPECT_GT(domain_, 0) << dds_strretcode(domain_);
    participant_ = dds_create_participant(domain, nullptr, nullptr);
    EXPECT_GT(participant_, 0) << dds_strretcode(participant_);
    const dds_entity_t topic =
        dds_create_topic(participant_, &mg_idl_PromotionEvent_desc, proto::kPromotionTopic, nullptr, nullptr);
    EXPECT_GT(topic, 0) << dds_strretcode(topic);
    proto::dds::Qos qos;
    proto::dds::set_status_qos(qos);
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_ALL, 0);
    reader_ = dds_create_reader(participant_, topic, qos.get(), nullptr);
    EXPECT_GT(reader_, 0) << dds_strretcode(reader_);
  }
  ~PromotionListener() {
    if (domain_ > 0) dds_delete(domain_);
  }
  PromotionListener(const PromotionListener&) = delete;
  PromotionListener& operator=(const PromotionListener&) = delete;

  void take(std::vector<proto::PromotionEvent>& out) {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_take(reader_, samples, infos, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      auto e = proto::wire::from_wire(*static_cast<const mg_idl_PromotionEvent*>(samples[i]));
      EXPECT_TRUE(e.ok()) << e.status().message();
      if (e.ok()) out.push_back(std::move(e).value());
    }
    if (n > 0) dds_return_loan(reader_, samples, n);
  }

 private:
  dds_entity_t domain_ = 0;
  dds_entity_t participant_ = 0;
  dds_entity_t reader_ = 0;
};

// "run: 2 local workers on loopback DDS domain 213 (mg-run-...)".
bool announced_session(const std::string& err, std::uint32_t& domain, std::string& tag) {
  std::smatch m;
  if (!std::regex_search(err, m, std::regex("loopback DDS domain ([0-9]+) \\((mg-run-[0-9a-f]{16})\\)"))) return false;
  domain = static_cast<std::uint32_t>(std::stoul(m[1].str()));
  tag = m[2].str();
  return true;
}

// The promotion events, the summary (`out`) and the progress (`err`, when
// given) name what the store of a finished smoke run holds.
void expect_events_match_store(const std::vector<proto::PromotionEvent>& events, const std::string& db,
                               const std::string& out, const std::string& err) {
  auto store = coordinator::Store::open(db, coordinator::Store::Mode::kReadOnly);
  ASSERT_TRUE(store.ok()) << store.status().message();
  auto promotions = (*store)->promotions(1);
  auto grounds = (*store)->grounds(1);
  ASSERT_TRUE(promotions.ok() && grounds.ok());
  ASSERT_EQ(promotions->size(), 4u);  // best 2 of each walk replica
  std::map<std::int64_t, std::string> label;
  for (const auto& g : *grounds) label[g.id] = g.label;
  std::size_t matched = 0;
  ASSERT_EQ(events.size(), 2u);
  for (const coordinator::PromotionRow& p : *promotions) {
    auto ref = (*store)->individual_ref(p.ground_id, p.individual);
    ASSERT_TRUE(ref.ok());
    std::ostringstream line;
    line << "individual " << ref->id << " (fitness ";
    if (!out.empty()) {
      EXPECT_FALSE(lines_with(out, line.str()).empty()) << line.str() << "\n" << out;
    }
    if (!err.empty()) {
      EXPECT_FALSE(lines_with(err, "promoted individual " + std::to_string(ref->id) + " ").empty()) << err;
    }
    for (const proto::PromotionEvent& e : events) {
      EXPECT_EQ(e.experiment, 1);
      EXPECT_EQ(e.pool, "walkers");
      if (e.ground != label[p.ground_id]) continue;
      ASSERT_EQ(e.creatures.size(), 2u);
      const proto::PromotedCreature& c = e.creatures[static_cast<std::size_t>(p.rank)];
      EXPECT_EQ(c.id, static_cast<std::uint64_t>(ref->id));
      EXPECT_EQ(c.fitness, p.fitness);
      auto genome = (*store)->genome(p.ground_id, p.individual);
      ASSERT_TRUE(genome.ok());
      EXPECT_EQ(c.genome, proto::encode_genome(*genome));
      ++matched;
    }
  }
  EXPECT_EQ(matched, 4u);
}

TEST(RunWorkers, SameDigestWithZeroOneAndTwoWorkersAndPromotionsOnDds) {
  const std::string reference = undisturbed_digest(smoke_path());
  ASSERT_EQ(reference.size(), 32u) << reference;
  for (int n = 1; n <= 2; ++n) {
    SCOPED_TRACE(std::to_string(n) + " workers");
    const TestDir tmp(std::to_string(n));
    const std::string db = tmp.path() + "/run.db";
    Child run({"run", smoke_path(), "--db", db, "--workers", std::to_string(n)}, tmp.path(), "run");
    std::uint32_t domain = 0;
    std::string tag;
    ASSERT_TRUE(wait_for([&] { return announced_session(run.err(), domain, tag) || !run.running(); }, 60.0));
    ASSERT_TRUE(announced_session(run.err(), domain, tag)) << run.err();
    EXPECT_GE(domain, coordinator::kRunFirstDomain);
    EXPECT_LT(domain, coordinator::kRunFirstDomain + coordinator::kRunDomainCount);
    PromotionListener listener(domain, tag);
    std::vector<proto::PromotionEvent> events;
    // The two Tier-1 replicas promote; the Tier-2 ground has no promotion rule.
    wait_for([&] {
      listener.take(events);
      return events.size() >= 2 || !run.running();
    }, kRunTimeout);
    listener.take(events);
    ASSERT_EQ(run.wait(kRunTimeout), std::optional<int>(0)) << run.err();
    EXPECT_EQ(digest_of(db, tmp.path()), reference);

    const std::string out = run.out();
    EXPECT_NE(out.find("experiment 1 \"smoke\": finished"), std::string::npos) << out;
    EXPECT_NE(out.find("digest " + reference), std::string::npos) << out;
    EXPECT_NE(out.find("database " + db), std::string::npos) << out;
    // The fitness figure, next to the database; kept as a test artifact.
    const std::string figure = tmp.path() + "/run-fitness.svg";
    EXPECT_NE(out.find("figure " + figure + "  (fitness against tournaments)\n"), std::string::npos) << out;
    const std::string svg = read_file(figure);
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    EXPECT_NE(svg.find("class=\"panel\""), std::string::npos);
    // The time-lapse of the best Tier-2 creature, next to it.
    const std::string lapse = tmp.path() + "/run-best-tier2.svg";
    EXPECT_NE(out.find("figure " + lapse + "  (time-lapse of the best Tier-2 creature, individual "),
              std::string::npos) << out;
    EXPECT_NE(read_file(lapse).find("<svg"), std::string::npos);
    if (n == 2) {
      std::filesystem::copy_file(figure, artifact_path("run-smoke-fitness.svg"),
                                 std::filesystem::copy_options::overwrite_existing);
      std::filesystem::copy_file(lapse, artifact_path("run-smoke-best-tier2.svg"),
                                 std::filesystem::copy_options::overwrite_existing);
    }
    // Plain progress lines (standard error is a file here).
    const std::string err = run.err();
    EXPECT_FALSE(lines_with(err, "[smoke] walk#1: started").empty()) << err;
    EXPECT_FALSE(lines_with(err, "[smoke] follow: finished").empty()) << err;
    EXPECT_EQ(err.find("\x1b["), std::string::npos) << "no terminal control codes in a file";

    expect_events_match_store(events, db, out, err);
  }
}

// The light options travel in the batch (batch.idl LightOptions): the
// smoke topology with `trials = 3` gives the same digest on two DDS workers
// as in this process, and another one than the single-trial smoke run.
TEST(RunWorkers, LightTrialsReachTheWorkersAndGiveTheInProcessDigest) {
  const TestDir tmp("trials");
  const std::string topology = tmp.path() + "/trials.toml";
  write_file(topology, replace_once(read_file(smoke_path()), "light = { start_distance = 5.0, sensing_radius = 10.0 }",
                                    "light = { start_distance = 5.0, sensing_radius = 10.0, trials = 3 }"));
  const std::string reference = undisturbed_digest(topology);
  ASSERT_EQ(reference.size(), 32u) << reference;
  EXPECT_NE(reference, undisturbed_digest(smoke_path()));
  const std::string db = tmp.path() + "/run.db";
  Child run({"run", topology, "--db", db, "--workers", "2", "--no-figures"}, tmp.path(), "run");
  ASSERT_EQ(run.wait(kRunTimeout), std::optional<int>(0)) << run.err();
  EXPECT_EQ(digest_of(db, tmp.path()), reference);
}

TEST(RunWorkers, SigintStopsWorkersAndTheRerunReachesTheUndisturbedDigest) {
  const std::string reference = undisturbed_digest(smoke_path());
  const TestDir tmp("sigint");
  const std::string db = tmp.path() + "/int.db";
  const std::vector<std::string> args = {"run", smoke_path(), "--db", db, "--workers", "2"};
  {
    Child run(args, tmp.path(), "interrupted");
    ASSERT_TRUE(wait_for([&] { return rounds_in(db) >= 6 || !run.running(); }, 120.0));
    ASSERT_TRUE(run.running()) << "the run ended before the signal\n" << run.err();
    const std::vector<pid_t> family = descendants(run.pid());
    EXPECT_GE(family.size(), 4u) << "2 workers with an evaluator each";
    run.signal(SIGINT);
    ASSERT_EQ(run.wait(60.0), std::optional<int>(130)) << run.err();
    EXPECT_NE(run.out().find("stopped by SIGINT after the latest commit"), std::string::npos) << run.out();
    for (pid_t p : family) {
      EXPECT_TRUE(wait_for([&] { return !alive(p); }, 10.0)) << "process " << p << " outlived the run";
    }
  }
  Child again(args, tmp.path(), "resumed");
  ASSERT_EQ(again.wait(kRunTimeout), std::optional<int>(0)) << again.err();
  EXPECT_NE(again.out().find("resuming experiment 1"), std::string::npos) << again.out();
  EXPECT_EQ(digest_of(db, tmp.path()), reference);
}

// A run on a pseudo-terminal: progress bars, then SIGKILL; its workers and
// their evaluators die with it.
TEST(RunWorkers, BarsOnATerminalAndASigkilledRunLeavesNoProcessBehind) {
  const TestDir tmp("pty");
  const std::string db = tmp.path() + "/pty.db";
  ProcessOptions options;
  options.argv = {cli_path(), "run", smoke_path(), "--db", db, "--workers", "2"};
  options.terminal = true;
  Process run(std::move(options));
  ASSERT_TRUE(run.started()) << run.start_error();
  const bool drawn =
      wait_for([&] { return run.out().find("ev/s") != std::string::npos && rounds_in(db) >= 3; }, 120.0);
  const std::vector<pid_t> family = descendants(run.pid());
  run.signal(SIGKILL);
  const std::optional<int> status = run.wait(60.0);
  const std::string screen = run.out();
  ASSERT_TRUE(drawn) << screen;
  EXPECT_EQ(status, std::optional<int>(128 + SIGKILL));
  EXPECT_NE(screen.find("[smoke] tier 1"), std::string::npos) << screen;
  EXPECT_NE(screen.find("\x1b[J"), std::string::npos) << "redrawn in place";
  EXPECT_TRUE(std::regex_search(screen, std::regex("walk#1 +\\[[#.]{24}\\] [0-9]+/24"))) << screen;
  EXPECT_GE(family.size(), 4u);
  for (pid_t p : family) {
    EXPECT_TRUE(wait_for([&] { return !alive(p); }, 10.0)) << "process " << p << " outlived the killed run";
  }
}

// A longer smoke topology (the run is still going when the test looks).
std::string long_smoke(const std::string& dir) {
  const std::string path = dir + "/long.toml";
  write_file(path, replace_once(read_file(smoke_path()), "population = 12\ntournaments = 24",
                                "population = 12\ntournaments = 2000"));
  return path;
}

TEST(RunWorkers, HttpServesTheDashboardWithTheLiveWorkers) {
  const TestDir tmp("http");
  const std::string db = tmp.path() + "/http.db";
  Child run({"run", long_smoke(tmp.path()), "--db", db, "--workers", "2", "--http", "127.0.0.1:0"}, tmp.path(),
            "run");
  std::smatch m;
  std::string err;
  ASSERT_TRUE(wait_for([&] {
    err = run.err();
    return std::regex_search(err, m, std::regex("dashboard: http://127\\.0\\.0\\.1:([0-9]+)/")) || !run.running();
  }, 60.0)) << err;
  ASSERT_TRUE(run.running()) << err;
  const int port = std::stoi(m[1].str());
  httplib::Client client("127.0.0.1", port);
  nlohmann::json workers;
  const bool seen = wait_for([&] {
    auto r = client.Get("/api/status");
    if (!r || r->status != 200) return false;
    auto j = nlohmann::json::parse(r->body, nullptr, false);
    if (j.is_discarded() || !j.contains("workers")) return false;
    workers = j["workers"];
    int busy_or_counted = 0;
    for (const auto& w : workers) {
      if (w.value("alive", false) && w.value("evaluations", 0) > 0) ++busy_or_counted;
    }
    return workers.size() == 2 && busy_or_counted == 2;
  }, 120.0);
  EXPECT_TRUE(seen) << workers.dump();
  ASSERT_EQ(workers.size(), 2u) << workers.dump();
  EXPECT_EQ(workers[0]["name"], "local-1");
  EXPECT_EQ(workers[1]["name"], "local-2");
  for (const auto& w : workers) {
    for (const char* key : {"name", "alive", "busy", "evaluations", "evaluations_per_s"}) {
      EXPECT_TRUE(w.contains(key)) << key << " in " << w.dump();
    }
  }
  run.signal(SIGINT);
  EXPECT_EQ(run.wait(60.0), std::optional<int>(130)) << run.err();
}

// `morphogrid coordinator` publishes the same promotion events (domain 209
// is this test's; the tag is the one child_process.h gives every child).
TEST(CoordinatorPromotions, PublishedWhenAGroundFinishes) {
  const TestDir tmp("coordinator");
  const std::string db = tmp.path() + "/coord.db";
  PromotionListener listener(209, "mg-test-" + std::to_string(getpid()));
  Child coordinator({"coordinator", "--db", db, smoke_path(), "--domain", "209", "--min-workers", "1", "--sync",
                     "normal", "--timeout", "200", "--quiet"},
                    tmp.path(), "coordinator");
  Child worker({"worker", "--domain", "209", "--procs", "1", "--quiet"}, tmp.path(), "worker");
  std::vector<proto::PromotionEvent> events;
  wait_for([&] {
    listener.take(events);
    return events.size() >= 2 || !coordinator.running();
  }, kRunTimeout);
  ASSERT_EQ(coordinator.wait(kRunTimeout), std::optional<int>(0)) << coordinator.err();
  listener.take(events);
  worker.signal(SIGTERM);
  EXPECT_EQ(worker.wait(60.0), std::optional<int>(0));
  expect_events_match_store(events, db, "", "");
}

TEST(RunWorkers, BadOptionsExitTwoBeforeAnythingRuns) {
  const TestDir tmp("bad");
  Child many({"run", smoke_path(), "--db", tmp.path() + "/a.db", "--workers", "5000"}, tmp.path(), "many");
  EXPECT_EQ(many.wait(30.0), std::optional<int>(2));
  EXPECT_NE(many.err().find("--workers: must be in [0, 1024], got 5000"), std::string::npos) << many.err();
  EXPECT_FALSE(std::filesystem::exists(tmp.path() + "/a.db"));
  Child remote({"run", smoke_path(), "--db", tmp.path() + "/b.db", "--workers", "1", "--http", "8.8.8.8:80"},
               tmp.path(), "remote");
  EXPECT_EQ(remote.wait(30.0), std::optional<int>(2)) << remote.err();
  EXPECT_NE(remote.err().find("--http"), std::string::npos) << remote.err();
  EXPECT_FALSE(std::filesystem::exists(tmp.path() + "/b.db"));
}

}  // namespace
}  // namespace mg::testing
