// status_from_store() and status_json() on a finished two-tier experiment
// run by the runner with a fake evaluator, checked against the database
// with plain SQL; an unfinished experiment; unknown ids; the evaluation
// mode (a stand-in experiment says so in every view, a physics one never).
#include <sqlite3.h>

#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/dashboard/dashboard_data.h"
#include "coordinator/figures/fitness_series.h"
#include "coordinator/status/status.h"
#include "coordinator/status/status_text.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::coordinator {
namespace {

// tests/data/two_tier.toml: two walking replicas promote into a pool; a
// Tier-2 light ground with vision starts from it.
std::string two_tier() {
  return mg::testing::fill_test_data("two_tier.toml",
                                     {{"name", "status-test"},
                                      {"seed", "11"},
                                      {"walk", "replicas = 2\npopulation = 8\ntournaments = 6\neval_seconds = 1"},
                                      {"more_grounds", ""},
                                      {"vision", "\"svd\", \"svaz\""},
                                      {"follow", "population = 8\ntournaments = 5\neval_seconds = 1"},
                                      {"light", "start_distance = 5.0, sensing_radius = 10.0"}});
}

using Rows = std::vector<std::vector<std::string>>;

struct Env {
  mg::testing::TestDir dir;
  std::string path = dir.file("s.db");
  std::unique_ptr<Store> store;
  testing::FakeEvaluator eval;
  InProcessBackend backend{eval, "fake"};

  Env() {
    auto s = Store::open(path, Store::Mode::kReadWrite, Store::Sync::kNormal);
    EXPECT_TRUE(s.ok()) << s.status().message();
    if (s.ok()) store = std::move(s).value();
  }
  std::int64_t submit(Runner& runner) {
    auto parsed = parse_topology(two_tier(), "t.toml");
    EXPECT_TRUE(parsed.ok()) << parsed.status().message();
    auto id = runner.submit(*parsed);
    EXPECT_TRUE(id.ok()) << id.status().message();
    return id.ok() ? *id : 0;
  }
  // Plain SQL, independent of the Store's reads.
  Rows query(const std::string& sql) const {
    Rows rows;
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    while (sqlite3_step(st) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int c = 0; c < sqlite3_column_count(st); ++c) {
        if (sqlite3_column_type(st, c) == SQLITE_FLOAT) {
          char buf[40];
          std::snprintf(buf, sizeof buf, "%.17g", sqlite3_column_double(st, c));
          row.emplace_back(buf);
          continue;
        }
        const auto* p = sqlite3_column_text(st, c);
        row.emplace_back(p != nullptr ? reinterpret_cast<const char*>(p) : "NULL");
      }
      rows.push_back(std::move(row));
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
    return rows;
  }
};

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

TEST(StatusModel, AFinishedTwoTierExperimentMatchesTheDatabase) {
  Env env;
  Runner runner(*env.store, env.backend);
  const std::int64_t id = env.submit(runner);
  ASSERT_TRUE(runner.run().is_ok());

  auto report = status_from_store(*env.store);
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_EQ(report->source, "database");
  EXPECT_EQ(report->database, std::optional<std::string>(env.path));
  ASSERT_EQ(report->experiments.size(), 1u);
  const ExperimentStatus& e = report->experiments[0];
  EXPECT_EQ(e.id, id);
  EXPECT_EQ(e.name, "status-test");
  EXPECT_EQ(e.status, "finished");
  EXPECT_EQ(e.seed, std::optional<std::uint64_t>(11));
  EXPECT_TRUE(all_ended(*report));

  // Grounds: one per row, progress and pools as stored.
  const Rows grounds = env.query(
      "SELECT g.id, g.label, g.tier, g.status, g.tournaments_done, g.tournaments, g.evaluations, "
      "coalesce(sp.name, 'NULL'), coalesce(pp.name, 'NULL') FROM grounds g "
      "LEFT JOIN pools sp ON sp.id = g.source_pool_id LEFT JOIN pools pp ON pp.id = g.promotion_pool_id "
      "ORDER BY g.ground_index, g.replica");
  ASSERT_EQ(e.grounds.size(), grounds.size());
  ASSERT_EQ(grounds.size(), 3u);
  for (std::size_t i = 0; i < grounds.size(); ++i) {
    const GroundStatusRow& g = e.grounds[i];
    SCOPED_TRACE(g.label);
    EXPECT_EQ(std::to_string(*g.id), grounds[i][0]);
    EXPECT_EQ(g.label, grounds[i][1]);
    EXPECT_EQ(std::to_string(*g.tier), grounds[i][2]);
    EXPECT_EQ(g.state, grounds[i][3]);
    EXPECT_EQ(g.state, "finished");
    EXPECT_EQ(std::to_string(g.tournaments_done), grounds[i][4]);
    EXPECT_EQ(std::to_string(g.tournaments_total), grounds[i][5]);
    EXPECT_EQ(g.tournaments_done, g.tournaments_total);
    EXPECT_EQ(std::to_string(*g.evaluations), grounds[i][6]);
    EXPECT_EQ(g.source_pool.value_or("NULL"), grounds[i][7]);
    EXPECT_EQ(g.promotion_pool.value_or("NULL"), grounds[i][8]);
    ASSERT_TRUE(g.best.has_value());
    ASSERT_TRUE(g.mean.has_value());
    EXPECT_GE(*g.best, *g.mean);
    // best and mean are the ground's last tournament_stats row.
    const Rows last = env.query("SELECT best, mean FROM tournament_stats WHERE ground_id = " + grounds[i][0] +
                                " ORDER BY tournaments DESC LIMIT 1");
    ASSERT_EQ(last.size(), 1u);
    EXPECT_EQ(fmt(*g.best), last[0][0]);
    EXPECT_EQ(fmt(*g.mean), last[0][1]);
  }
  EXPECT_EQ(e.grounds[0].label, "walk#0");
  EXPECT_EQ(e.grounds[0].name, "walk");
  EXPECT_EQ(e.grounds[1].replica, 1);
  EXPECT_EQ(e.grounds[2].vision, (std::optional<VisionList>({VisionNeuron::kSvd, VisionNeuron::kSvaz})));

  // Promotions: every row, with the individuals row id as the individual.
  const Rows promotions = env.query(
      "SELECT i.id, g.label, p.name, pr.rank, pr.fitness FROM promotions pr "
      "JOIN grounds g ON g.id = pr.ground_id JOIN pools p ON p.id = pr.pool_id "
      "JOIN individuals i ON i.ground_id = pr.ground_id AND i.individual = pr.individual "
      "ORDER BY p.pool_index, g.ground_index, g.replica, pr.rank");
  ASSERT_EQ(e.promotions.size(), promotions.size());
  EXPECT_EQ(promotions.size(), 4u);  // best 2 of each walk replica
  for (std::size_t i = 0; i < promotions.size(); ++i) {
    const PromotionStatus& p = e.promotions[i];
    EXPECT_EQ(std::to_string(p.individual), promotions[i][0]);
    EXPECT_EQ(p.from_ground, promotions[i][1]);
    EXPECT_EQ(p.pool, promotions[i][2]);
    EXPECT_EQ(std::to_string(p.rank), promotions[i][3]);
    EXPECT_EQ(fmt(p.fitness), promotions[i][4]);
  }

  // The pool's members are exactly its promotions.
  ASSERT_EQ(e.pools.size(), 1u);
  EXPECT_EQ(e.pools[0].name, "walkers");
  ASSERT_EQ(e.pools[0].members.size(), promotions.size());
  for (std::size_t i = 0; i < promotions.size(); ++i) {
    EXPECT_EQ(std::to_string(e.pools[0].members[i].individual), promotions[i][0]);
    EXPECT_EQ(e.pools[0].members[i].ground, promotions[i][1]);
  }

  // The Tier-2 ground names the promoted individual it was seeded from.
  const Rows seed = env.query(
      "SELECT i.id, sg.label, p.name FROM grounds g JOIN promotions pr ON pr.id = g.seed_promotion_id "
      "JOIN grounds sg ON sg.id = pr.ground_id JOIN pools p ON p.id = pr.pool_id "
      "JOIN individuals i ON i.ground_id = pr.ground_id AND i.individual = pr.individual WHERE g.tier = 2");
  ASSERT_EQ(seed.size(), 1u);
  const GroundStatusRow& follow = e.grounds[2];
  ASSERT_TRUE(follow.seed_individual.has_value());
  EXPECT_EQ(std::to_string(follow.seed_individual->individual), seed[0][0]);
  EXPECT_EQ(follow.seed_individual->ground, seed[0][1]);
  EXPECT_EQ(follow.seed_individual->pool, seed[0][2]);
  EXPECT_FALSE(e.grounds[0].seed_individual.has_value());

  // Workers: the backend's name; liveness unknown from a database.
  ASSERT_EQ(report->workers.size(), 1u);
  EXPECT_EQ(report->workers[0].name, "fake");
  EXPECT_FALSE(report->workers[0].alive.has_value());
  const Rows evaluations = env.query("SELECT evaluations FROM workers WHERE name = 'fake'");
  ASSERT_EQ(evaluations.size(), 1u);
  EXPECT_EQ(std::to_string(report->workers[0].evaluations), evaluations[0][0]);
}

TEST(StatusModel, JsonHasTheDocumentedKeys) {
  Env env;
  Runner runner(*env.store, env.backend);
  env.submit(runner);
  ASSERT_TRUE(runner.run().is_ok());
  auto report = status_from_store(*env.store);
  ASSERT_TRUE(report.ok()) << report.status().message();
  const nlohmann::json j = status_json(*report);
  EXPECT_EQ(j["source"], "database");
  EXPECT_EQ(j["database"], env.path);
  ASSERT_EQ(j["experiments"].size(), 1u);
  const nlohmann::json& e = j["experiments"][0];
  for (const char* k : {"id", "name", "status", "seed", "grounds", "pools", "promotions"}) EXPECT_TRUE(e.contains(k)) << k;
  for (const nlohmann::json& g : e["grounds"]) {
    for (const char* k : {"id", "name", "label", "replica", "tier", "task", "vision", "state", "tournaments_done",
                          "tournaments_total", "evaluations", "best", "mean", "seed_individual", "source_pool",
                          "promotion_pool"}) {
      EXPECT_TRUE(g.contains(k)) << k;
    }
  }
  EXPECT_TRUE(e["grounds"][0]["seed_individual"].is_null());
  EXPECT_EQ(e["grounds"][0]["promotion_pool"], "walkers");
  EXPECT_TRUE(e["grounds"][0]["source_pool"].is_null());
  const nlohmann::json& seed = e["grounds"][2]["seed_individual"];
  ASSERT_TRUE(seed.is_object());
  EXPECT_TRUE(seed["individual"].is_number_integer());
  EXPECT_EQ(seed["pool"], "walkers");
  EXPECT_EQ(e["pools"][0]["members"].size(), e["promotions"].size());
  for (const char* k : {"individual", "from_ground", "pool", "rank", "fitness"}) {
    EXPECT_TRUE(e["promotions"][0].contains(k)) << k;
  }
  ASSERT_EQ(j["workers"].size(), 1u);
  for (const char* k : {"name", "alive", "busy", "evaluations", "evaluations_per_s", "last_seen"}) {
    EXPECT_TRUE(j["workers"][0].contains(k)) << k;
  }
  EXPECT_TRUE(j["workers"][0]["alive"].is_null());
}

TEST(StatusModel, AnUnfinishedExperimentShowsWaitingGroundsAndNoSeed) {
  Env env;
  Runner runner(*env.store, env.backend);
  env.submit(runner);
  // Only a few steps: the walk grounds are running, the Tier-2 ground waits.
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(runner.poll().ok());
  auto report = status_from_store(*env.store);
  ASSERT_TRUE(report.ok()) << report.status().message();
  const ExperimentStatus& e = report->experiments.at(0);
  EXPECT_EQ(e.status, "running");
  EXPECT_FALSE(all_ended(*report));
  EXPECT_EQ(e.grounds.at(2).state, "waiting");
  EXPECT_EQ(e.grounds.at(2).tournaments_done, 0);
  EXPECT_FALSE(e.grounds.at(2).seed_individual.has_value());
  EXPECT_FALSE(e.grounds.at(2).best.has_value());
  EXPECT_TRUE(e.promotions.empty());
  EXPECT_TRUE(e.pools.at(0).members.empty());
  EXPECT_TRUE(status_json(*report)["experiments"][0]["grounds"][2]["best"].is_null());
}

TEST(StatusModel, AnUnknownExperimentIdIsNotFound) {
  Env env;
  Runner runner(*env.store, env.backend);
  const std::int64_t id = env.submit(runner);
  auto one = status_from_store(*env.store, id);
  ASSERT_TRUE(one.ok()) << one.status().message();
  EXPECT_EQ(one->experiments.size(), 1u);
  auto missing = status_from_store(*env.store, id + 7);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), Status::Code::kNotFound);
  EXPECT_NE(missing.status().message().find(std::to_string(id + 7)), std::string::npos) << missing.status().message();
}

TEST(StatusModel, SecondsBetweenStoreTimestamps) {
  EXPECT_EQ(seconds_between("2026-12-13T11:19:24.500Z", "2026-12-13T11:20:25.750Z"), std::optional<double>(61.25));
  EXPECT_EQ(seconds_between("2026-12-31T23:59:59.000Z", "2027-01-01T00:00:01.000Z"), std::optional<double>(2.0));
  EXPECT_FALSE(seconds_between("yesterday", "2026-12-13T11:19:24.806Z").has_value());
  EXPECT_FALSE(seconds_between("2026-13-13T11:19:24.806Z", "2026-12-13T11:19:24.806Z").has_value());
}

// The fake evaluator as a backend that says it runs the benchmark
// stand-in mode (as RuntimeBackend does under --bench-stand-in).
class StandInBackend : public InProcessBackend {
 public:
  using InProcessBackend::InProcessBackend;
  EvaluationMode evaluation() const override { return EvaluationMode::kStandIn; }
};

TEST(StatusModel, AStandInExperimentSaysSoInTheModelJsonTextDigestNotesFigureAndDashboard) {
  Env env;
  StandInBackend stand_in{env.eval, "bench"};
  Runner runner(*env.store, stand_in);
  const std::int64_t id = env.submit(runner);
  ASSERT_TRUE(runner.run().is_ok());
  EXPECT_EQ(env.query("SELECT evaluation FROM experiments"), (Rows{{"stand_in"}}));

  auto report = status_from_store(*env.store);
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_EQ(report->experiments.at(0).evaluation, EvaluationMode::kStandIn);
  EXPECT_EQ(status_json(*report)["experiments"][0]["evaluation"], "stand_in");
  const std::string text = status_text(*report);
  EXPECT_NE(text.find("\": finished, seed 11, evaluation stand_in\n  " + std::string(kStandInNote) + "\n"),
            std::string::npos)
      << text;

  auto notes = digest_notes(*env.store, std::nullopt);
  ASSERT_TRUE(notes.ok()) << notes.status().message();
  EXPECT_EQ(*notes, std::vector<std::string>{"experiment " + std::to_string(id) + " \"status-test\": " +
                                             std::string(kStandInNote)});
  auto one = digest_notes(*env.store, id);
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(one->size(), 1u);
  EXPECT_EQ(digest_notes(*env.store, id + 1).status().code(), Status::Code::kNotFound);

  auto figure = load_fitness_figure(*env.store, std::nullopt, PlotGrouping::kAuto);
  ASSERT_TRUE(figure.ok()) << figure.status().message();
  EXPECT_EQ(figure->evaluation, EvaluationMode::kStandIn);
  EXPECT_EQ(figure->note, kStandInNote);

  auto dashboard = dashboard_status_json(*env.store, std::nullopt);
  ASSERT_TRUE(dashboard.ok()) << dashboard.status().message();
  EXPECT_EQ((*dashboard)["experiments"][0]["evaluation"], "stand_in");
  EXPECT_EQ((*dashboard)["experiments"][0]["note"], std::string(kStandInNote));
}

TEST(StatusModel, APhysicsExperimentHasNoStandInNoteAnywhere) {
  Env env;
  Runner runner(*env.store, env.backend);
  env.submit(runner);
  ASSERT_TRUE(runner.run().is_ok());
  EXPECT_EQ(env.query("SELECT evaluation FROM experiments"), (Rows{{"physics"}}));
  auto report = status_from_store(*env.store);
  ASSERT_TRUE(report.ok()) << report.status().message();
  EXPECT_EQ(report->experiments.at(0).evaluation, EvaluationMode::kPhysics);
  EXPECT_EQ(status_json(*report)["experiments"][0]["evaluation"], "physics");
  const std::string text = status_text(*report);
  EXPECT_NE(text.find(", evaluation physics\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("STAND-IN"), std::string::npos) << text;
  auto notes = digest_notes(*env.store, std::nullopt);
  ASSERT_TRUE(notes.ok());
  EXPECT_TRUE(notes->empty());
  auto figure = load_fitness_figure(*env.store, std::nullopt, PlotGrouping::kAuto);
  ASSERT_TRUE(figure.ok()) << figure.status().message();
  EXPECT_EQ(figure->evaluation, EvaluationMode::kPhysics);
  EXPECT_TRUE(figure->note.empty());
  auto dashboard = dashboard_status_json(*env.store, std::nullopt);
  ASSERT_TRUE(dashboard.ok());
  EXPECT_TRUE((*dashboard)["experiments"][0]["note"].is_null());
}

TEST(StatusModel, AnExperimentIsContinuedOnlyInItsOwnEvaluationMode) {
  Env env;
  std::int64_t id = 0;
  {
    Runner physics(*env.store, env.backend);
    id = env.submit(physics);
    ASSERT_TRUE(physics.poll().ok());  // a step or so: the experiment stays running
  }
  StandInBackend stand_in{env.eval, "bench"};
  Runner other(*env.store, stand_in);
  const Status s = other.attach(id);
  ASSERT_FALSE(s.is_ok());
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(s.message(), "experiment " + std::to_string(id) +
                             " (status-test) is evaluated in physics mode and this coordinator evaluates in "
                             "stand_in mode; an experiment is only continued in its own mode (--bench-stand-in)");
  EXPECT_FALSE(other.has_work());
  Runner same(*env.store, env.backend);
  EXPECT_TRUE(same.attach(id).is_ok());
}

}  // namespace
}  // namespace mg::coordinator
