// `morphogrid status` and `morphogrid watch` as a user runs them: a small
// two-tier topology run to completion in process (`run --workers 0`), then
// `status --db --json` checked against the database with plain SQL; the
// human form; the file left unchanged; reads and `watch` while a run is
// writing; the error exits; and the live cluster (`coordinator` + one
// `worker` on a test domain) seen by `status --domain`.
#include <signal.h>
#include <sqlite3.h>
#include <sys/stat.h>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/runtime/child_process.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

constexpr double kTimeout = 120.0;

// tests/data/two_tier.toml: two walking replicas promote into a pool, a
// Tier-2 light ground with vision starts from it.
std::string topology(const std::string& name, int tier1_tournaments, int tier2_tournaments) {
  return fill_test_data("two_tier.toml",
                        {{"name", name},
                         {"seed", "7"},
                         {"walk", "replicas = 2\npopulation = 8\ntournaments = " + std::to_string(tier1_tournaments) +
                                      "\neval_seconds = 1"},
                         {"more_grounds", ""},
                         {"vision", "\"svd\", \"svaz\""},
                         {"follow", "population = 8\ntournaments = " + std::to_string(tier2_tournaments) +
                                        "\neval_seconds = 1"},
                         {"light", "start_distance = 5.0, sensing_radius = 10.0"}});
}

std::string write(const std::string& path, const std::string& text) {
  write_file(path, text);
  return path;
}

using Rows = std::vector<std::vector<std::string>>;

// Plain SQL, read-only, independent of the Store.
Rows query(const std::string& db_path, const std::string& sql) {
  Rows rows;
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  while (st != nullptr && sqlite3_step(st) == SQLITE_ROW) {
    std::vector<std::string> row;
    for (int c = 0; c < sqlite3_column_count(st); ++c) {
      const auto* p = sqlite3_column_text(st, c);
      row.emplace_back(p != nullptr ? reinterpret_cast<const char*>(p) : "NULL");
    }
    rows.push_back(std::move(row));
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return rows;
}

using Ran = CliResult;

// MG_CLI with `args` on the loopback DDS configuration, to its end.
Ran morphogrid(const std::vector<std::string>& args, double timeout = kTimeout) {
  return run_cli(args, loopback_cli(timeout));
}

nlohmann::json parse(const Ran& r) {
  auto j = nlohmann::json::parse(r.out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << r.out << r.err;
  return j.is_discarded() ? nlohmann::json::object() : j;
}

// MG_CLI with `args` on a pseudo-terminal (so it sees a terminal on
// standard output): what it wrote and its exit status; ended with its
// group after `timeout_s`.
Ran on_terminal(const std::vector<std::string>& args, double timeout_s) {
  ProcessOptions o;
  o.argv = {cli_path()};
  o.argv.insert(o.argv.end(), args.begin(), args.end());
  o.env = loopback_env();
  o.terminal = true;
  Process p(std::move(o));
  EXPECT_TRUE(p.started()) << p.start_error();
  const Process::Finished done = p.finish(timeout_s);
  EXPECT_FALSE(done.timed_out) << "timed out";
  Ran r;
  r.status = done.status;
  r.timed_out = done.timed_out;
  r.out = p.out();
  return r;
}

TEST(StatusCli, AFinishedTwoTierRunIsReportedCompletely) {
  const TestDir tmp("finished");
  const std::string& dir = tmp.path();
  const std::string db = dir + "/two.db";
  const std::string topo = write(dir + "/two.toml", topology("two-tier", 8, 6));
  const Ran run = morphogrid({"run", topo, "--db", db, "--workers", "0", "--quiet"});
  ASSERT_EQ(run.status, 0) << run.err;

  struct stat before {};
  ASSERT_EQ(stat(db.c_str(), &before), 0);
  const std::string bytes_before = read_file(db);

  const Ran st = morphogrid({"status", "--db", db, "--json"});
  ASSERT_EQ(st.status, 0) << st.err;
  const nlohmann::json j = parse(st);
  EXPECT_EQ(j["source"], "database");
  EXPECT_EQ(j["database"], db);
  ASSERT_EQ(j["experiments"].size(), 1u);
  const nlohmann::json& e = j["experiments"][0];
  EXPECT_EQ(e["name"], "two-tier");
  EXPECT_EQ(e["status"], "finished");

  // Every ground, with tournaments done equal to total, as stored.
  const Rows grounds = query(db, "SELECT id, label, tier, tournaments FROM grounds ORDER BY ground_index, replica");
  ASSERT_EQ(e["grounds"].size(), grounds.size());
  ASSERT_EQ(grounds.size(), 3u);
  for (std::size_t i = 0; i < grounds.size(); ++i) {
    const nlohmann::json& g = e["grounds"][i];
    SCOPED_TRACE(g.dump());
    EXPECT_EQ(std::to_string(g["id"].get<long long>()), grounds[i][0]);
    EXPECT_EQ(g["label"], grounds[i][1]);
    EXPECT_EQ(std::to_string(g["tier"].get<int>()), grounds[i][2]);
    EXPECT_EQ(std::to_string(g["tournaments_total"].get<long long>()), grounds[i][3]);
    EXPECT_EQ(g["tournaments_done"], g["tournaments_total"]);
    EXPECT_EQ(g["state"], "finished");
    EXPECT_TRUE(g["best"].is_number());
    EXPECT_TRUE(g["mean"].is_number());
  }

  // Every promotion of the store, named by the individuals row id.
  const Rows promotions = query(db,
                                "SELECT i.id, g.label, p.name, pr.rank FROM promotions pr "
                                "JOIN grounds g ON g.id = pr.ground_id JOIN pools p ON p.id = pr.pool_id "
                                "JOIN individuals i ON i.ground_id = pr.ground_id AND i.individual = pr.individual "
                                "ORDER BY p.pool_index, g.ground_index, g.replica, pr.rank");
  ASSERT_EQ(promotions.size(), 4u);  // the best 2 of each walk replica
  ASSERT_EQ(e["promotions"].size(), promotions.size());
  for (std::size_t i = 0; i < promotions.size(); ++i) {
    const nlohmann::json& p = e["promotions"][i];
    EXPECT_EQ(std::to_string(p["individual"].get<long long>()), promotions[i][0]);
    EXPECT_EQ(p["from_ground"], promotions[i][1]);
    EXPECT_EQ(p["pool"], promotions[i][2]);
    EXPECT_EQ(std::to_string(p["rank"].get<int>()), promotions[i][3]);
  }

  // The pool's members are its promotions in the store.
  ASSERT_EQ(e["pools"].size(), 1u);
  EXPECT_EQ(e["pools"][0]["name"], "walkers");
  std::multiset<std::string> members;
  for (const nlohmann::json& m : e["pools"][0]["members"]) {
    members.insert(std::to_string(m["individual"].get<long long>()) + "@" + m["ground"].get<std::string>());
  }
  std::multiset<std::string> stored;
  for (const auto& row : promotions) stored.insert(row[0] + "@" + row[1]);
  EXPECT_EQ(members, stored);

  // The Tier-2 ground names its seed individual.
  const Rows seed = query(db,
                          "SELECT i.id, sg.label FROM grounds g JOIN promotions pr ON pr.id = g.seed_promotion_id "
                          "JOIN grounds sg ON sg.id = pr.ground_id "
                          "JOIN individuals i ON i.ground_id = pr.ground_id AND i.individual = pr.individual "
                          "WHERE g.tier = 2");
  ASSERT_EQ(seed.size(), 1u);
  const nlohmann::json& follow = e["grounds"][2];
  ASSERT_TRUE(follow["seed_individual"].is_object()) << follow.dump();
  EXPECT_EQ(std::to_string(follow["seed_individual"]["individual"].get<long long>()), seed[0][0]);
  EXPECT_EQ(follow["seed_individual"]["ground"], seed[0][1]);
  EXPECT_EQ(follow["seed_individual"]["pool"], "walkers");
  EXPECT_TRUE(e["grounds"][0]["seed_individual"].is_null());

  ASSERT_EQ(j["workers"].size(), 1u);
  EXPECT_TRUE(j["workers"][0]["alive"].is_null());

  // The human form mentions every ground, the seed and every promoted individual.
  const Ran text = morphogrid({"status", "--db", db});
  ASSERT_EQ(text.status, 0) << text.err;
  for (const auto& g : grounds) EXPECT_NE(text.out.find(g[1]), std::string::npos) << g[1] << "\n" << text.out;
  EXPECT_NE(text.out.find("#" + seed[0][0] + " of " + seed[0][1]), std::string::npos) << text.out;
  for (const auto& p : promotions) EXPECT_NE(text.out.find("#" + p[0]), std::string::npos) << p[0];
  EXPECT_NE(text.out.find("tier 2"), std::string::npos);

  // watch on a finished database: one line per ground and promotion, exit 0.
  const Ran watch = morphogrid({"watch", "--db", db, "--interval", "0.1"});
  ASSERT_EQ(watch.status, 0) << watch.err;
  EXPECT_EQ(lines_with(watch.out, "promotion [two-tier]").size(), promotions.size()) << watch.out;
  EXPECT_EQ(lines_with(watch.out, ": finished, ").size(), grounds.size()) << watch.out;
  EXPECT_EQ(lines_with(watch.out, "experiment finished").size(), 1u) << watch.out;

  // On a terminal: one screen drawn in place, every ground at 100%.
  const Ran screen = on_terminal({"watch", "--db", db, "--interval", "0.1"}, 30.0);
  ASSERT_EQ(screen.status, 0) << screen.out;
  EXPECT_EQ(screen.out.rfind("\x1b[H\x1b[2J", 0), 0u) << screen.out;
  EXPECT_EQ(lines_with(screen.out, "] 100%").size(), grounds.size()) << screen.out;
  EXPECT_NE(screen.out.find("latest promotions"), std::string::npos) << screen.out;
  EXPECT_EQ(screen.out.find("NEW"), std::string::npos) << "what was there before watch started is not new";

  // Nothing of that changed the file.
  struct stat after {};
  ASSERT_EQ(stat(db.c_str(), &after), 0);
  EXPECT_EQ(after.st_mtim.tv_sec, before.st_mtim.tv_sec);
  EXPECT_EQ(after.st_mtim.tv_nsec, before.st_mtim.tv_nsec);
  EXPECT_EQ(after.st_size, before.st_size);
  EXPECT_TRUE(read_file(db) == bytes_before) << "the database file changed";
}

TEST(StatusCli, ReadsWhileARunWritesAndWatchFollowsItToTheEnd) {
  const TestDir tmp("concurrent");
  const std::string& dir = tmp.path();
  const std::string db = dir + "/busy.db";
  const std::string topo = write(dir + "/busy.toml", topology("busy", 60, 30));
  Child run({"run", topo, "--db", db, "--workers", "0", "--quiet"}, dir, "run");
  // Once the database exists with its experiment, start watching it.
  ASSERT_TRUE(wait_for([&] { return morphogrid({"status", "--db", db, "--json"}, 10.0).status == 0; },
                       kTimeout))
      << run.err();
  Child watch({"watch", "--db", db, "--interval", "0.1"}, dir, "watch");
  Ran screens;
  std::jthread terminal([&] { screens = on_terminal({"watch", "--db", db, "--interval", "0.1"}, kTimeout); });
  int reads = 0;
  bool saw_running = false;
  while (run.running() && reads < 200) {
    const Ran st = morphogrid({"status", "--db", db, "--json"}, 30.0);
    ASSERT_EQ(st.status, 0) << st.err;
    const nlohmann::json j = parse(st);
    ASSERT_EQ(j["experiments"].size(), 1u);
    for (const nlohmann::json& g : j["experiments"][0]["grounds"]) {
      EXPECT_LE(g["tournaments_done"].get<long long>(), g["tournaments_total"].get<long long>());
      if (g["state"] == "running" && g["tournaments_done"].get<long long>() < g["tournaments_total"].get<long long>()) {
        saw_running = true;
      }
    }
    ++reads;
  }
  EXPECT_TRUE(saw_running) << "no read happened while the run was in progress";
  ASSERT_EQ(run.wait(kTimeout), std::optional<int>(0)) << run.err();
  // watch ends by itself once the experiment has ended, having shown its
  // grounds finish and every promotion.
  ASSERT_EQ(watch.wait(30.0), std::optional<int>(0)) << watch.err();
  terminal.join();
  // On a terminal: redrawn in place while it ran, the promotions marked NEW
  // as they appeared.
  EXPECT_EQ(screens.status, 0) << screens.out;
  EXPECT_GT(lines_with(screens.out, "\x1b[H\x1b[2J").size(), 3u);
  EXPECT_GE(lines_with(screens.out, "  NEW [busy] walk#").size(), 1u) << screens.out;
  const std::string out = watch.out();
  EXPECT_EQ(lines_with(out, "running -> finished").size() + lines_with(out, "waiting -> finished").size() +
                lines_with(out, ": finished, ").size(),
            3u)
      << out;
  const Rows promotions = query(db, "SELECT count(*) FROM promotions");
  ASSERT_EQ(promotions.size(), 1u);
  EXPECT_EQ(std::to_string(lines_with(out, "promotion [busy]").size()), promotions[0][0]) << out;
  EXPECT_EQ(lines_with(out, "experiment finished").size(), 1u) << out;
  // The run the readers watched is the run without them: same digest as a
  // second, unwatched run of the topology.
  const std::string quiet_db = dir + "/quiet.db";
  ASSERT_EQ(morphogrid({"run", topo, "--db", quiet_db, "--workers", "0", "--quiet"}).status, 0);
  const Ran d1 = morphogrid({"digest", "--db", db});
  const Ran d2 = morphogrid({"digest", "--db", quiet_db});
  EXPECT_EQ(d1.status, 0);
  EXPECT_EQ(d1.out, d2.out);
}

TEST(StatusCli, BadInputExitsWithStatus2AndAClearMessage) {
  const TestDir tmp("errors");
  const std::string& dir = tmp.path();
  const std::string db = dir + "/e.db";
  const std::string topo = write(dir + "/e.toml", topology("errors", 2, 2));
  ASSERT_EQ(morphogrid({"run", topo, "--db", db, "--workers", "0", "--quiet"}).status, 0);

  for (const char* command : {"status", "watch"}) {
    SCOPED_TRACE(command);
    const Ran missing = morphogrid({command, "--db", dir + "/nope.db"});
    EXPECT_EQ(missing.status, 2);
    EXPECT_NE(missing.err.find("nope.db: no such database file"), std::string::npos) << missing.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/nope.db"));

    const Ran unknown = morphogrid({command, "--db", db, "--experiment", "42"});
    EXPECT_EQ(unknown.status, 2);
    EXPECT_NE(unknown.err.find("no experiment with id 42"), std::string::npos) << unknown.err;

    const Ran not_db = morphogrid({command, "--db", topo});
    EXPECT_EQ(not_db.status, 2) << not_db.err;
  }

  // A database of another schema version.
  const std::string other = dir + "/other.db";
  std::filesystem::copy_file(db, other);
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(other.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h, "UPDATE meta SET value = '99' WHERE key = 'schema_version'; PRAGMA user_version = 99;",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(h);
  const Ran version = morphogrid({"status", "--db", other, "--json"});
  EXPECT_EQ(version.status, 2);
  EXPECT_NE(version.err.find("99"), std::string::npos) << version.err;
  EXPECT_EQ(morphogrid({"watch", "--db", other}).status, 2);

  EXPECT_EQ(morphogrid({"watch", "--db", db, "--domain", "3"}).status, 2);
  EXPECT_EQ(morphogrid({"watch", "--db", db, "--interval", "0"}).status, 2);
  EXPECT_EQ(morphogrid({"status", "--wait", "-1"}).status, 2);
}

TEST(StatusCli, TheLiveClusterShowsItsGroundsWorkersAndPromotions) {
  const int domain = 181;
  const TestDir tmp("live");
  const std::string& dir = tmp.path();
  const std::string db = dir + "/live.db";
  // Tier 1 finishes quickly and promotes; the Tier-2 ground then runs long.
  const std::string topo = write(dir + "/live.toml", topology("live", 6, 4000));
  Child worker({"worker", "--domain", std::to_string(domain), "--name", "w1", "--procs", "1", "--log-batches"}, dir,
               "worker");
  Child coordinator({"coordinator", "--db", db, topo, "--domain", std::to_string(domain), "--sync", "normal",
                     "--serve", "--timeout", "200"},
                    dir, "coordinator");
  ASSERT_TRUE(wait_for([&] { return lines_with(coordinator.err(), "follow: started").size() == 1; }, kTimeout))
      << coordinator.err();

  const Ran st = morphogrid({"status", "--json", "--domain", std::to_string(domain), "--wait", "3"}, 30.0);
  ASSERT_EQ(st.status, 0) << st.err;
  const nlohmann::json j = parse(st);
  EXPECT_EQ(j["source"], "cluster");
  EXPECT_TRUE(j["database"].is_null());
  ASSERT_EQ(j["experiments"].size(), 1u) << j.dump(2);
  const nlohmann::json& e = j["experiments"][0];
  EXPECT_EQ(e["name"], "live");
  std::map<std::string, nlohmann::json> by_label;
  for (const nlohmann::json& g : e["grounds"]) by_label[g["label"].get<std::string>()] = g;
  ASSERT_EQ(by_label.size(), 3u) << e.dump(2);
  for (const char* label : {"walk#0", "walk#1"}) {
    ASSERT_TRUE(by_label.count(label)) << label;
    EXPECT_EQ(by_label[label]["state"], "finished");
    EXPECT_EQ(by_label[label]["tournaments_done"], 6);
  }
  ASSERT_TRUE(by_label.count("follow"));
  EXPECT_EQ(by_label["follow"]["state"], "running");
  EXPECT_EQ(by_label["follow"]["tournaments_total"], 4000);
  EXPECT_EQ(e["status"], "running");

  // The promotions heard are promotions of the database (a late reader
  // hears the latest event of the pool: one ground's best two).
  const Rows stored = query(db,
                            "SELECT i.id || '@' || g.label FROM promotions pr JOIN grounds g ON g.id = pr.ground_id "
                            "JOIN individuals i ON i.ground_id = pr.ground_id AND i.individual = pr.individual");
  std::set<std::string> in_db;
  for (const auto& row : stored) in_db.insert(row[0]);
  ASSERT_EQ(in_db.size(), 4u);
  ASSERT_GE(e["promotions"].size(), 2u) << e.dump(2);
  for (const nlohmann::json& p : e["promotions"]) {
    EXPECT_EQ(in_db.count(std::to_string(p["individual"].get<long long>()) + "@" + p["from_ground"].get<std::string>()),
              1u)
        << p.dump();
    EXPECT_EQ(p["pool"], "walkers");
    // A ground whose promotion was heard names the pool it promotes into.
    EXPECT_EQ(by_label[p["from_ground"].get<std::string>()]["promotion_pool"], "walkers");
  }
  ASSERT_EQ(e["pools"].size(), 1u);
  EXPECT_EQ(e["pools"][0]["members"].size(), e["promotions"].size());

  // The worker: alive, and evaluating the Tier-2 ground.
  ASSERT_EQ(j["workers"].size(), 1u) << j.dump(2);
  const nlohmann::json& w = j["workers"][0];
  EXPECT_EQ(w["name"], "w1");
  EXPECT_EQ(w["alive"], true);
  EXPECT_GT(w["evaluations"].get<long long>(), 0);
  EXPECT_TRUE(w["evaluations_per_s"].is_number()) << w.dump();
  EXPECT_TRUE(w["id"].get<std::string>().rfind("w1.", 0) == 0) << w.dump();

  // The human form and one watch view of the cluster.
  const Ran text = morphogrid({"status", "--domain", std::to_string(domain), "--wait", "2"}, 30.0);
  ASSERT_EQ(text.status, 0) << text.err;
  for (const char* label : {"walk#0", "walk#1", "follow", "w1"}) EXPECT_NE(text.out.find(label), std::string::npos);
  const Ran once = morphogrid({"watch", "--domain", std::to_string(domain), "--once", "--interval", "1.5"}, 30.0);
  ASSERT_EQ(once.status, 0) << once.err;
  EXPECT_EQ(lines_with(once.out, "[live] follow: running").size(), 1u) << once.out;

  // watch of the cluster runs until Ctrl-C.
  Child live_watch({"watch", "--domain", std::to_string(domain), "--interval", "0.2"}, dir, "live-watch");
  ASSERT_TRUE(wait_for([&] { return !lines_with(live_watch.out(), "[live] follow: running").empty(); }, 30.0))
      << live_watch.out() << live_watch.err();
  live_watch.signal(SIGINT);
  EXPECT_EQ(live_watch.wait(30.0), std::optional<int>(130)) << live_watch.err();

  // When the worker leaves, the cluster shows it no longer alive.
  worker.signal(SIGTERM);
  ASSERT_EQ(worker.wait(60.0), std::optional<int>(0)) << worker.err();
  const Ran gone = morphogrid({"status", "--json", "--domain", std::to_string(domain), "--wait", "2"}, 30.0);
  ASSERT_EQ(gone.status, 0) << gone.err;
  const nlohmann::json after = parse(gone);
  for (const nlohmann::json& x : after["workers"]) EXPECT_EQ(x["alive"], false) << x.dump();
  coordinator.signal(SIGTERM);
  EXPECT_EQ(coordinator.wait(60.0), std::optional<int>(130)) << coordinator.err();
}

}  // namespace
}  // namespace mg::testing
