// The SQLite store: schema and version checks, one writer, commits that
// read back exactly, rollback of a failed write, corrupt rows named by
// table and row id, and a digest of the scientific content only.
#include <sqlite3.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coordinator/evolution/ground.h"
#include "coordinator/store/schema.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "tests/support/test_dir.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::coordinator {
namespace {

constexpr const char* kTopology = R"(
[experiment]
name = "store"
seed = 9

[[pools]]
name = "p"

[[grounds]]
name = "walk"
tier = 1
task = "walk"
population = 9
tournaments = 6
eval_seconds = 1
promotion = { pool = "p", best = 2 }
)";

// Runs raw SQL on a database file (to age or damage it on purpose).
void raw_sql(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err != nullptr ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

// The first column of the first row of a query, as text ("" for no row).
std::string raw_text(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << sql;
  std::string text;
  if (stmt != nullptr && sqlite3_step(stmt) == SQLITE_ROW) {
    const unsigned char* value = sqlite3_column_text(stmt, 0);
    if (value != nullptr) text = reinterpret_cast<const char*>(value);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return text;
}

Topology topology() {
  auto t = parse_topology(kTopology, "store.toml");
  EXPECT_TRUE(t.ok()) << t.status().message();
  return std::move(t).value();
}

std::unique_ptr<Store> open_rw(const std::string& path) {
  auto s = Store::open(path, Store::Mode::kReadWrite, Store::Sync::kNormal);
  EXPECT_TRUE(s.ok()) << s.status().message();
  return s.ok() ? std::move(s).value() : nullptr;
}

// An experiment with its ground started and `steps` steps committed.
struct Fixture {
  mg::testing::TestDir dir;
  std::string path = dir.file("s.db");
  std::unique_ptr<Store> store = open_rw(path);
  Topology topo = topology();
  std::int64_t experiment = 0;
  std::int64_t ground_id = 0;
  std::optional<Ground> ground;

  void setup(int steps) {
    auto id = store->create_experiment(topo);
    ASSERT_TRUE(id.ok()) << id.status().message();
    experiment = *id;
    auto rows = store->grounds(experiment);
    ASSERT_TRUE(rows.ok());
    ASSERT_EQ(rows->size(), 1u);
    ground_id = rows->front().id;
    const auto inst = expand_instances(topo).front();
    auto g = Ground::create(instance_spec(topo, inst));
    ASSERT_TRUE(g.ok());
    ground.emplace(std::move(g).value());
    ASSERT_TRUE(store->start_ground({ground_id, &ground->state(), std::nullopt, {}}).is_ok());
    for (int i = 0; i < steps; ++i) ASSERT_TRUE(step(i + 1, {"w1"}).is_ok());
  }

  Status step(std::int64_t number, std::vector<std::string> workers) {
    testing::FakeEvaluator eval;
    const RoundPlan plan = ground->plan();
    auto results = eval.evaluate(plan.batch);
    auto out = ground->apply(plan, *results);
    MG_RETURN_IF_ERROR(out);
    auto made = step_record(ground_id, number, *ground, plan, *results, *out);
    MG_RETURN_IF_ERROR(made);
    StepRecord r = std::move(made).value();
    r.workers = std::move(workers);
    return store->commit_step(r);
  }

  std::int64_t rows(const char* table) {
    auto n = store->count_rows(table);
    EXPECT_TRUE(n.ok());
    return n.ok() ? *n : -1;
  }
};

TEST(Store, CreatesTheSchemaAndReopensIt) {
  mg::testing::TestDir dir;
  const std::string path = dir.file("a.db");
  {
    auto s = open_rw(path);
    ASSERT_NE(s, nullptr);
    auto n = s->count_rows("experiments");
    ASSERT_TRUE(n.ok());
    EXPECT_EQ(*n, 0);
  }
  auto again = Store::open(path, Store::Mode::kReadOnly);
  ASSERT_TRUE(again.ok()) << again.status().message();
  auto experiments = (*again)->experiments();
  ASSERT_TRUE(experiments.ok());
  EXPECT_TRUE(experiments->empty());
}

TEST(Store, StampsANewFileWithTheSchemaVersionOfThisBuild) {
  mg::testing::TestDir dir;
  const std::string path = dir.file("new.db");
  { ASSERT_NE(open_rw(path), nullptr); }
  EXPECT_EQ(raw_text(path, "PRAGMA application_id"), std::to_string(kApplicationId));
  EXPECT_EQ(raw_text(path, "PRAGMA user_version"), std::to_string(kSchemaVersion));
  EXPECT_EQ(raw_text(path, "SELECT value FROM meta WHERE key = 'schema_version'"), std::to_string(kSchemaVersion));
  EXPECT_EQ(raw_text(path, "SELECT value FROM meta WHERE key = 'application'"), "morphogrid");
}

TEST(Store, RefusesAnotherSchemaVersion) {
  mg::testing::TestDir dir;
  const std::string path = dir.file("old.db");
  { ASSERT_NE(open_rw(path), nullptr); }
  const std::string other = std::to_string(kSchemaVersion + 1);
  raw_sql(path, "UPDATE meta SET value = '" + other + "' WHERE key = 'schema_version'");
  for (auto mode : {Store::Mode::kReadWrite, Store::Mode::kReadOnly}) {
    auto s = Store::open(path, mode);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.status().code(), Status::Code::kInvalidArgument);
    EXPECT_NE(s.status().message().find("schema version " + other + "; this build of morphogrid reads version " +
                                        std::to_string(kSchemaVersion)),
              std::string::npos)
        << s.status().message();
  }
}

TEST(Store, RefusesFilesThatAreNotMorphogridDatabases) {
  mg::testing::TestDir dir;
  const std::string text = dir.file("text.db");
  std::ofstream(text) << "this is not a database, it is a long enough line of text to fill a header\n";
  auto a = Store::open(text, Store::Mode::kReadWrite);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), Status::Code::kInvalidArgument) << a.status().message();

  const std::string other = dir.file("other.db");
  raw_sql(other, "CREATE TABLE t (x)");
  auto b = Store::open(other, Store::Mode::kReadWrite);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("not a morphogrid database"), std::string::npos) << b.status().message();
}

// Check::kVerify at open: a file cut short, a page overwritten, a genome
// or GA state of another format, and a user_version that disagrees with
// meta are refused in either mode, naming the file; kTrust opens them.
TEST(Store, OpenRefusesADamagedFileNamingItAndTheDamage) {
  Fixture f;
  f.setup(3);
  f.store.reset();
  raw_sql(f.path, "PRAGMA wal_checkpoint(TRUNCATE)");
  const std::uint64_t size = std::filesystem::file_size(f.path);
  struct Case {
    std::string name;
    std::function<void(const std::string&)> damage;
    Status::Code code;
    std::string phrase;
  };
  const std::vector<Case> cases = {
      {"mid-page", [](const std::string& p) { std::filesystem::resize_file(p, std::filesystem::file_size(p) - 100); },
       Status::Code::kCorruption, "cut short (truncated)"},
      {"page-boundary", [size](const std::string& p) { std::filesystem::resize_file(p, size - 4096); },
       Status::Code::kCorruption, "cut short (truncated)"},
      {"genome", [](const std::string& p) {
         raw_sql(p, "UPDATE individuals SET genome = CAST(substr(genome, 1, 3) || x'07' || substr(genome, 5) AS BLOB) "
                    "WHERE id = 4");
       }, Status::Code::kCorruption, "individuals row 4: genome: "},
      {"state", [](const std::string& p) { raw_sql(p, "UPDATE ground_states SET state = x'4d47475302'"); },
       Status::Code::kCorruption, "ground_states row "},
      {"user_version", [](const std::string& p) { raw_sql(p, "PRAGMA user_version = 99"); },
       Status::Code::kInvalidArgument, "PRAGMA user_version is 99"},
  };
  for (const Case& c : cases) {
    const std::string path = f.dir.file(c.name + ".db");
    std::filesystem::copy_file(f.path, path);
    c.damage(path);
    for (auto mode : {Store::Mode::kReadOnly, Store::Mode::kReadWrite}) {
      auto s = Store::open(path, mode);
      ASSERT_FALSE(s.ok()) << c.name;
      EXPECT_EQ(s.status().code(), c.code) << c.name << ": " << s.status().message();
      EXPECT_EQ(s.status().message().rfind(path + ": ", 0), 0u) << s.status().message();
      EXPECT_NE(s.status().message().find(c.phrase), std::string::npos) << s.status().message();
    }
    if (c.code == Status::Code::kCorruption && c.name != "mid-page" && c.name != "page-boundary") {
      EXPECT_TRUE(Store::open(path, Store::Mode::kReadOnly, Store::Sync::kFull, Store::Check::kTrust).ok()) << c.name;
    }
  }
  EXPECT_TRUE(Store::open(f.path, Store::Mode::kReadOnly).ok()) << "the undamaged file";
}

TEST(Store, ReadOnlyOpenOfAMissingFileCreatesNothing) {
  mg::testing::TestDir dir;
  const std::string path = dir.file("missing.db");
  auto s = Store::open(path, Store::Mode::kReadOnly);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), Status::Code::kNotFound);
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Store, HasOneWriterAtATime) {
  mg::testing::TestDir dir;
  const std::string path = dir.file("w.db");
  auto first = open_rw(path);
  ASSERT_NE(first, nullptr);
  auto second = Store::open(path, Store::Mode::kReadWrite);
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.status().message().find("one writer"), std::string::npos);
  auto reader = Store::open(path, Store::Mode::kReadOnly);
  EXPECT_TRUE(reader.ok()) << reader.status().message();
  first.reset();
  EXPECT_TRUE(Store::open(path, Store::Mode::kReadWrite).ok());
}

TEST(Store, CommittedStepsReadBackExactly) {
  Fixture f;
  f.setup(3);
  auto stored = f.store->ground_state(f.ground_id);
  ASSERT_TRUE(stored.ok()) << stored.status().message();
  ASSERT_TRUE(stored->has_value());
  EXPECT_EQ((*stored)->step, 3);
  EXPECT_EQ((*stored)->state, f.ground->state());
  auto rows = f.store->grounds(f.experiment);
  ASSERT_TRUE(rows.ok());
  EXPECT_EQ(rows->front().status, GroundStage::kRunning);
  EXPECT_EQ(rows->front().steps, 3);
  EXPECT_EQ(rows->front().tournaments_done, f.ground->state().tournaments);
  EXPECT_EQ(f.rows("rounds"), 3);
  EXPECT_EQ(f.rows("evaluations"), rows->front().evaluations);
  // Every individual ever made has a row: the initial population and each birth.
  EXPECT_EQ(f.rows("individuals"), static_cast<std::int64_t>(f.ground->state().next_id - 1));
  EXPECT_EQ(f.rows("tournaments"), f.ground->state().tournaments);
  for (const Individual& ind : f.ground->state().population) {
    auto g = f.store->genome(f.ground_id, ind.id);
    ASSERT_TRUE(g.ok());
    EXPECT_EQ(*g, ind.genome);
  }
  EXPECT_EQ(f.rows("workers"), 1);
}

// A query's single value by plain SQL (NULL reads as "NULL").
std::string sql_value(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sql;
  std::string v = "(no row)";
  if (sqlite3_step(st) == SQLITE_ROW) {
    const auto* text = sqlite3_column_text(st, 0);
    v = text != nullptr ? reinterpret_cast<const char*>(text) : "NULL";
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}

TEST(Store, StepSnapshotsHoldIdsNotGenomes) {
  Fixture f;
  f.setup(2);
  const std::string where = " FROM ground_states WHERE ground_id = " + std::to_string(f.ground_id);
  // 47 bytes of counters, 26 per slot: the genomes are in `individuals` only.
  EXPECT_EQ(sql_value(f.path, "SELECT length(state)" + where),
            std::to_string(47 + 26 * f.ground->state().population.size()));
  EXPECT_EQ(sql_value(f.path, "SELECT state_digest" + where), "NULL");
  while (!f.ground->finished()) {
    const std::int64_t next = f.ground->state().census_passes + f.ground->state().rounds + 1;
    ASSERT_TRUE(f.step(next, {"w"}).is_ok());
  }
  // The finishing step records the final population's digest.
  EXPECT_EQ(sql_value(f.path, "SELECT state_digest" + where), population_digest(f.ground->state()).hex());
  auto stored = f.store->ground_state(f.ground_id);
  ASSERT_TRUE(stored.ok()) << stored.status().message();
  EXPECT_EQ((*stored)->state, f.ground->state());
}

TEST(Store, EvaluationRowsKeepTheSimulationDigestAsHex) {
  Fixture f;
  f.setup(0);
  testing::FakeEvaluator eval;
  const RoundPlan plan = f.ground->plan();
  auto results = eval.evaluate(plan.batch);
  ASSERT_TRUE(results.ok());
  for (std::size_t i = 0; i < results->size(); ++i) {
    (*results)[i].state_digest = {0x0123456789abcdefULL * (i + 1), ~std::uint64_t{0} - i};
  }
  auto out = f.ground->apply(plan, *results);
  ASSERT_TRUE(out.ok());
  auto made = step_record(f.ground_id, 1, *f.ground, plan, *results, *out);
  ASSERT_TRUE(made.ok()) << made.status().message();
  StepRecord r = std::move(made).value();
  ASSERT_TRUE(f.store->commit_step(r).is_ok());
  for (std::size_t i = 0; i < results->size(); ++i) {
    EXPECT_EQ(sql_value(f.path, "SELECT sim_digest FROM evaluations WHERE step = 1 AND item = " + std::to_string(i)),
              (*results)[i].state_digest.hex());
  }
}

// The best valid evaluation as plain SQL over `evaluations` defines it.
std::string sql_best(const std::string& path, std::int64_t ground_id) {
  return sql_value(path, "SELECT printf('%d %.17g %d', individual, fitness, step) FROM evaluations WHERE ground_id = " +
                             std::to_string(ground_id) + " AND valid = 1 ORDER BY fitness DESC, step, item LIMIT 1");
}

TEST(Store, BestEvaluationIsTheEarliestOfTheFittestValidOnes) {
  Fixture f;
  f.setup(0);
  auto best_text = [&] {
    auto b = f.store->best_evaluation(f.ground_id);
    EXPECT_TRUE(b.ok());
    if (!b.ok() || !b->has_value()) return std::string("none");
    char buf[96];
    std::snprintf(buf, sizeof buf, "%llu %.17g %lld", static_cast<unsigned long long>((*b)->individual), (*b)->fitness,
                  static_cast<long long>((*b)->step));
    return std::string(buf);
  };
  // Per step: the fitness of every result, and which are invalid or not finite.
  auto commit = [&](std::int64_t number, double fitness, int fitter_item, bool invalid_above) {
    testing::FakeEvaluator eval;
    const RoundPlan plan = f.ground->plan();
    auto results = eval.evaluate(plan.batch);
    ASSERT_TRUE(results.ok());
    for (std::size_t i = 0; i < results->size(); ++i) {
      proto::EvalResult& res = (*results)[i];
      res.valid = true;
      res.fitness = static_cast<int>(i) == fitter_item ? fitness + 1.0 : fitness;
    }
    if (invalid_above) {
      (*results)[0].valid = false;
      (*results)[0].fitness = 100.0;
      (*results)[1].fitness = std::numeric_limits<double>::infinity();
    }
    auto out = f.ground->apply(plan, *results);
    ASSERT_TRUE(out.ok());
    auto made = step_record(f.ground_id, number, *f.ground, plan, *results, *out);
    ASSERT_TRUE(made.ok()) << made.status().message();
    StepRecord r = std::move(made).value();
    ASSERT_TRUE(f.store->commit_step(r).is_ok());
  };
  EXPECT_EQ(best_text(), "none");
  commit(1, 1.0, -1, false);  // all equal: item 0 of step 1
  EXPECT_EQ(best_text(), sql_best(f.path, f.ground_id));
  commit(2, 1.0, -1, true);   // equal again (and an invalid 100, an infinite one): still step 1
  EXPECT_EQ(best_text(), sql_best(f.path, f.ground_id));
  EXPECT_EQ(f.store->best_evaluation(f.ground_id)->value().step, 1);
  commit(3, 1.0, 2, false);   // item 2 (the last of a round of one tournament) fitter: step 3
  EXPECT_EQ(best_text(), sql_best(f.path, f.ground_id));
  EXPECT_EQ(f.store->best_evaluation(f.ground_id)->value().step, 3);
  EXPECT_DOUBLE_EQ(f.store->best_evaluation(f.ground_id)->value().fitness, 2.0);
}

TEST(Store, AStateWhoseIndividualIsMissingIsCorrupt) {
  Fixture f;
  f.setup(2);
  const Individual& member = f.ground->state().population[4];
  f.store.reset();
  raw_sql(f.path, "UPDATE individuals SET genome = x'4d4747' WHERE ground_id = " + std::to_string(f.ground_id) +
                      " AND individual = " + std::to_string(member.id));
  auto s = Store::open(f.path, Store::Mode::kReadOnly, Store::Sync::kFull, Store::Check::kTrust);
  ASSERT_TRUE(s.ok());
  auto bad_genome = (*s)->ground_state(f.ground_id);
  ASSERT_FALSE(bad_genome.ok());
  EXPECT_EQ(bad_genome.status().code(), Status::Code::kCorruption);
  EXPECT_NE(bad_genome.status().message().find("genome: "), std::string::npos) << bad_genome.status().message();
  raw_sql(f.path, "PRAGMA foreign_keys = OFF; DELETE FROM individuals WHERE ground_id = " +
                      std::to_string(f.ground_id) + " AND individual = " + std::to_string(member.id));
  auto missing = (*s)->ground_state(f.ground_id);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().message(), f.path + ": ground_states row " + std::to_string(f.ground_id) +
                                            ": state: slot 4 holds individual " + std::to_string(member.id) +
                                            ", which individuals lacks");
}

TEST(Store, AFailedWriteLeavesTheDatabaseUnchanged) {
  Fixture f;
  f.setup(1);
  const auto before = f.store->digest();
  ASSERT_TRUE(before.ok());
  const std::int64_t evaluations = f.rows("evaluations");
  // Step 5 does not follow step 1: refused, and nothing of it is written.
  const Status s = f.step(5, {"w1"});
  EXPECT_FALSE(s.is_ok());
  EXPECT_EQ(f.rows("evaluations"), evaluations);
  EXPECT_EQ(f.rows("rounds"), 1);
  EXPECT_EQ(f.store->digest()->hex(), before->hex());
}

TEST(Store, CallsTheCommitHookInsideTheTransaction) {
  Fixture f;
  f.setup(0);
  std::int64_t rounds_seen_by_a_reader = -1;
  f.store->set_commit_hook([&](std::string_view what) {
    if (what != "commit_step") return;
    auto reader = Store::open(f.path, Store::Mode::kReadOnly);
    ASSERT_TRUE(reader.ok());
    rounds_seen_by_a_reader = *(*reader)->count_rows("rounds");
  });
  ASSERT_TRUE(f.step(1, {"w"}).is_ok());
  EXPECT_EQ(rounds_seen_by_a_reader, 0);  // not committed yet when the hook ran
  EXPECT_EQ(f.rows("rounds"), 1);
}

TEST(Store, CorruptRowsAreNamedByTableAndRowId) {
  Fixture f;
  f.setup(1);
  f.store.reset();
  raw_sql(f.path, "UPDATE ground_states SET state = x'00112233' WHERE ground_id = " + std::to_string(f.ground_id));
  raw_sql(f.path, "UPDATE individuals SET genome = x'4d4747' WHERE id = 2");
  // Opened without the checks at open (which refuse such a file), so the
  // reads meet the rows.
  auto s = Store::open(f.path, Store::Mode::kReadOnly, Store::Sync::kFull, Store::Check::kTrust);
  ASSERT_TRUE(s.ok());
  auto state = (*s)->ground_state(f.ground_id);
  ASSERT_FALSE(state.ok());
  EXPECT_EQ(state.status().code(), Status::Code::kCorruption);
  EXPECT_EQ(state.status().message().rfind(f.path + ": ground_states row " + std::to_string(f.ground_id) + ": state: ",
                                           0),
            0u)
      << state.status().message();
  auto genome = (*s)->genome(f.ground_id, 2);
  ASSERT_FALSE(genome.ok());
  EXPECT_EQ(genome.status().message().rfind(f.path + ": individuals row 2: genome: ", 0), 0u)
      << genome.status().message();
  raw_sql(f.path, "PRAGMA ignore_check_constraints = 1; UPDATE grounds SET status = 'lost'");
  auto grounds = (*s)->grounds(f.experiment);
  ASSERT_FALSE(grounds.ok());
  EXPECT_EQ(grounds.status().message(),
            f.path + ": grounds row " + std::to_string(f.ground_id) + ": status: unknown value \"lost\"");
}

TEST(Store, DigestCoversScienceNotMetadata) {
  Fixture f;
  f.setup(2);
  const std::string before = f.store->digest()->hex();
  EXPECT_EQ(before, f.store->experiment_digest(f.experiment)->hex());  // one experiment: the same
  f.store.reset();
  raw_sql(f.path,
          "UPDATE rounds SET committed_at = '1999-01-01', worker = 'elsewhere';"
          "UPDATE workers SET name = 'other', first_seen = 'x', last_seen = 'y';"
          "UPDATE grounds SET started_at = 'z';"
          "UPDATE experiments SET created_at = 'q', topology_file = 'moved.toml';"
          "UPDATE evaluations SET sim_steps = 0, sim_digest = '', detail = 'x'");
  auto s = Store::open(f.path, Store::Mode::kReadOnly);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ((*s)->digest()->hex(), before);
  s->reset();
  raw_sql(f.path, "UPDATE evaluations SET fitness = fitness + 1e-12 WHERE id = 3");
  auto t = Store::open(f.path, Store::Mode::kReadOnly);
  EXPECT_NE((*t)->digest()->hex(), before);
  t->reset();
  raw_sql(f.path, "UPDATE evaluations SET fitness = fitness - 1e-12 WHERE id = 3");
  raw_sql(f.path, "UPDATE individuals SET genome = genome || x'00' WHERE id = 1");
  // A genome with a byte more is refused at open (Check::kVerify); the
  // digest, read without that check, still sees the change.
  auto u = Store::open(f.path, Store::Mode::kReadOnly, Store::Sync::kFull, Store::Check::kTrust);
  EXPECT_NE((*u)->digest()->hex(), before);
}

// An assessment reads back exactly, a second one of the same (ground,
// individual, placements, seed) replaces the first, and none changes the
// digest.
TEST(Store, AssessmentsReadBackReplaceTheirLikeAndStayOutOfTheDigest) {
  Fixture f;
  f.setup(1);
  const std::string before = f.store->digest()->hex();
  AssessmentRow a;
  a.ground_id = f.ground_id;
  a.individual = 3;
  a.placements = 2;
  a.seed = 0xfedcba9876543210ULL;  // above 2^63: stored by bit pattern
  a.valid = 1;
  a.mean = 0.25;
  a.level = 0.9;
  a.tournament_fitness = 0.5;
  a.by_placement = {{0, 11, true, 0.25, "none"}, {1, 0x8000000000000001ULL, false, 0.0, "joint_explosion"}};
  ASSERT_TRUE(f.store->write_assessment(a).is_ok());
  auto got = f.store->assessments(f.experiment);
  ASSERT_TRUE(got.ok()) << got.status().message();
  ASSERT_EQ(got->size(), 1u);
  const AssessmentRow& r = got->front();
  EXPECT_EQ(r.ground_id, a.ground_id);
  EXPECT_EQ(r.individual, 3u);
  EXPECT_EQ(r.seed, a.seed);
  EXPECT_EQ(r.valid, 1);
  EXPECT_EQ(r.mean, std::optional<double>(0.25));
  EXPECT_FALSE(r.sd.has_value());
  EXPECT_FALSE(r.ci_low.has_value());
  EXPECT_EQ(r.level, 0.9);
  EXPECT_EQ(r.tournament_fitness, std::optional<double>(0.5));
  ASSERT_EQ(r.by_placement.size(), 2u);
  EXPECT_EQ(r.by_placement[1].env_seed, 0x8000000000000001ULL);
  EXPECT_FALSE(r.by_placement[1].valid);
  EXPECT_EQ(r.by_placement[1].failure, "joint_explosion");
  EXPECT_FALSE(r.assessed_at.empty());

  a.mean = 0.5;
  a.by_placement.pop_back();
  ASSERT_TRUE(f.store->write_assessment(a).is_ok());
  a.seed = 1;  // another seed: a second assessment
  ASSERT_TRUE(f.store->write_assessment(a).is_ok());
  got = f.store->assessments(f.experiment);
  ASSERT_EQ(got->size(), 2u);
  EXPECT_EQ(got->at(1).mean, std::optional<double>(0.5));
  EXPECT_EQ(got->at(1).by_placement.size(), 1u);
  EXPECT_EQ(f.rows("assessment_placements"), 2);
  EXPECT_EQ(f.store->digest()->hex(), before);
  EXPECT_TRUE(f.store->assessments(f.experiment + 1)->empty());
}

TEST(Store, DigestOfAnUnknownExperimentIsNotFound) {
  Fixture f;
  f.setup(0);
  auto d = f.store->experiment_digest(42);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), Status::Code::kNotFound);
}

TEST(Store, FinishingCommitsPromotionsWithTheLastStep) {
  Fixture f;
  f.setup(0);
  auto pools = f.store->pools(f.experiment);
  ASSERT_TRUE(pools.ok());
  std::int64_t step = 0;
  while (!f.ground->finished()) {
    testing::FakeEvaluator eval;
    const RoundPlan plan = f.ground->plan();
    auto results = eval.evaluate(plan.batch);
    auto out = f.ground->apply(plan, *results);
    ASSERT_TRUE(out.ok());
    auto made = step_record(f.ground_id, ++step, *f.ground, plan, *results, *out);
    ASSERT_TRUE(made.ok()) << made.status().message();
    StepRecord r = std::move(made).value();
    if (r.finished) r.promotions = {{pools->front().id, f.ground->state().population[0].id, 0, 1.5}};
    ASSERT_TRUE(f.store->commit_step(r).is_ok());
  }
  auto rows = f.store->grounds(f.experiment);
  EXPECT_EQ(rows->front().status, GroundStage::kFinished);
  auto promotions = f.store->promotions(f.experiment);
  ASSERT_TRUE(promotions.ok());
  ASSERT_EQ(promotions->size(), 1u);
  EXPECT_EQ(promotions->front().individual, f.ground->state().population[0].id);
  EXPECT_DOUBLE_EQ(promotions->front().fitness, 1.5);
  auto ref = f.store->individual_ref(f.ground_id, promotions->front().individual);
  ASSERT_TRUE(ref.ok());
  EXPECT_EQ(promotions->front().individual_id, ref->id);
  // A finished ground takes no more steps.
  EXPECT_FALSE(f.store->start_ground({f.ground_id, &f.ground->state(), std::nullopt, f.ground->encoded_population()}).is_ok());
}

// Several grounds start in one transaction, all or none; the genomes the
// ground has already encoded are stored as encoding them here would.
TEST(Store, StartGroundsTogetherAllOrNone) {
  mg::testing::TestDir dir;
  const std::string path = dir.file("s.db");
  auto store = open_rw(path);
  std::string text = kTopology;
  text.replace(text.find("population = 9"), 14, "population = 9\nreplicas = 3");
  auto topo = parse_topology(text, "store.toml");
  ASSERT_TRUE(topo.ok()) << topo.status().message();
  auto id = store->create_experiment(*topo);
  ASSERT_TRUE(id.ok());
  auto rows = store->grounds(*id);
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 3u);
  std::vector<Ground> grounds;
  for (const GroundInstance& inst : expand_instances(*topo)) {
    auto g = Ground::create(instance_spec(*topo, inst));
    ASSERT_TRUE(g.ok());
    grounds.push_back(std::move(g).value());
  }
  // Ground 0 started alone first: starting 1 and 0 together fails, and 1 stays waiting.
  ASSERT_TRUE(store->start_ground({(*rows)[0].id, &grounds[0].state(), std::nullopt, {}}).is_ok());
  const std::vector<GroundStart> clash = {
      {(*rows)[1].id, &grounds[1].state(), std::nullopt, grounds[1].encoded_population()},
      {(*rows)[0].id, &grounds[0].state(), std::nullopt, grounds[0].encoded_population()}};
  EXPECT_FALSE(store->start_grounds(clash).is_ok());
  auto after = store->grounds(*id);
  ASSERT_TRUE(after.ok());
  EXPECT_EQ((*after)[1].status, GroundStage::kWaiting);
  EXPECT_EQ(sql_value(path, "SELECT count(*) FROM individuals WHERE ground_id = " + std::to_string((*rows)[1].id)), "0");
  // 1 and 2 together.
  const std::vector<GroundStart> both = {
      {(*rows)[1].id, &grounds[1].state(), std::nullopt, grounds[1].encoded_population()},
      {(*rows)[2].id, &grounds[2].state(), std::nullopt, grounds[2].encoded_population()}};
  ASSERT_TRUE(store->start_grounds(both).is_ok());
  after = store->grounds(*id);
  ASSERT_TRUE(after.ok());
  for (const GroundRow& r : *after) EXPECT_EQ(r.status, GroundStage::kRunning);
  for (std::size_t g = 0; g < 3; ++g) {
    for (int slot = 0; slot < 9; ++slot) {
      const Individual& ind = grounds[g].state().population[static_cast<std::size_t>(slot)];
      auto stored = store->genome((*rows)[g].id, ind.id);
      ASSERT_TRUE(stored.ok()) << stored.status().message();
      EXPECT_EQ(*stored, ind.genome) << "ground " << g << " slot " << slot;
      EXPECT_EQ(sql_value(path, "SELECT hex(genome) FROM individuals WHERE ground_id = " +
                                    std::to_string((*rows)[g].id) + " AND individual = " + std::to_string(ind.id)),
                testing::encoded_hex(ind.genome));
    }
  }
}

// The max of a column by plain SQL, to check the store's reads against.
double sql_max_fitness(const std::string& path, std::int64_t ground_id) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  const std::string sql = "SELECT max(fitness) FROM evaluations WHERE valid = 1 AND ground_id = " +
                          std::to_string(ground_id);
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK);
  EXPECT_EQ(sqlite3_step(st), SQLITE_ROW);
  const double v = sqlite3_column_double(st, 0);
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}

TEST(Store, ReadsGroundSettingsCurvesWorkersAndTheBestEvaluation) {
  Fixture f;
  f.setup(3);
  auto rows = f.store->grounds(f.experiment);
  ASSERT_TRUE(rows.ok());
  const GroundRow& g = rows->front();
  EXPECT_EQ(g.name, "walk");
  EXPECT_EQ(g.task, "walk");
  EXPECT_TRUE(g.vision.empty());
  EXPECT_EQ(g.tournaments_total, 6);
  auto pools = f.store->pools(f.experiment);
  ASSERT_TRUE(pools.ok());
  ASSERT_TRUE(g.promotion_pool_id.has_value());
  EXPECT_EQ(*g.promotion_pool_id, pools->front().id);
  EXPECT_FALSE(g.source_pool_id.has_value());

  auto curve = f.store->fitness_curve(f.ground_id);
  ASSERT_TRUE(curve.ok()) << curve.status().message();
  ASSERT_EQ(static_cast<std::int64_t>(curve->size()), f.rows("tournament_stats"));
  ASSERT_FALSE(curve->empty());
  for (std::size_t i = 1; i < curve->size(); ++i) EXPECT_LT((*curve)[i - 1].tournaments, (*curve)[i].tournaments);
  EXPECT_EQ(curve->back().tournaments, f.ground->state().tournaments);
  auto summary = f.store->summary(f.experiment);
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(curve->back().best, summary->front().best);
  EXPECT_EQ(curve->back().mean, summary->front().mean);
  auto unknown_curve = f.store->fitness_curve(f.ground_id + 100);
  ASSERT_TRUE(unknown_curve.ok());
  EXPECT_TRUE(unknown_curve->empty());

  auto workers = f.store->workers();
  ASSERT_TRUE(workers.ok());
  ASSERT_EQ(workers->size(), 1u);
  EXPECT_EQ(workers->front().name, "w1");
  EXPECT_EQ(workers->front().batches, 3);
  EXPECT_EQ(workers->front().evaluations, g.evaluations);

  auto best = f.store->best_evaluation(f.ground_id);
  ASSERT_TRUE(best.ok());
  ASSERT_TRUE(best->has_value());
  EXPECT_DOUBLE_EQ((*best)->fitness, sql_max_fitness(f.path, f.ground_id));
  auto has = f.store->has_individual(f.ground_id, (*best)->individual);
  ASSERT_TRUE(has.ok());
  EXPECT_TRUE(*has);
  auto ref = f.store->individual_ref(f.ground_id, (*best)->individual);
  ASSERT_TRUE(ref.ok()) << ref.status().message();
  auto back = f.store->individual_by_id(ref->id);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->ground_id, f.ground_id);
  EXPECT_EQ(back->number, (*best)->individual);
  EXPECT_EQ(f.store->individual_by_id(ref->id + 100000).status().code(), Status::Code::kNotFound);
  EXPECT_EQ(f.store->individual_ref(f.ground_id, 1u << 30).status().code(), Status::Code::kNotFound);
  auto missing = f.store->has_individual(f.ground_id, 1u << 30);
  ASSERT_TRUE(missing.ok());
  EXPECT_FALSE(*missing);
  auto none = f.store->best_evaluation(f.ground_id + 100);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
}

// The text of one column of one row, "" for NULL.
std::string sql_text(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK);
  EXPECT_EQ(sqlite3_step(st), SQLITE_ROW);
  const unsigned char* t = sqlite3_column_text(st, 0);
  std::string v = t != nullptr ? reinterpret_cast<const char*>(t) : "";
  sqlite3_finalize(st);
  sqlite3_close(db);
  return v;
}

TEST(Store, AStepEvaluatedBySeveralWorkersCountsEachOfThem) {
  Fixture f;
  f.setup(0);
  ASSERT_TRUE(f.step(1, {"w2", "w1", "w2"}).is_ok());
  EXPECT_EQ(sql_text(f.path, "SELECT worker FROM rounds WHERE step = 1"), "w1,w2");
  auto rows = f.store->grounds(f.experiment);
  ASSERT_TRUE(rows.ok());
  const std::int64_t evaluations = rows->front().evaluations;
  auto workers = f.store->workers();
  ASSERT_TRUE(workers.ok());
  ASSERT_EQ(workers->size(), 2u);
  EXPECT_EQ((*workers)[0].name, "w1");
  EXPECT_EQ((*workers)[1].name, "w2");
  EXPECT_EQ((*workers)[0].batches, 1);
  EXPECT_EQ((*workers)[1].batches, 1);
  EXPECT_EQ((*workers)[0].evaluations + (*workers)[1].evaluations, evaluations);
  EXPECT_EQ((*workers)[1].evaluations, evaluations / 2);
}

}  // namespace
TEST(Store, RefusesAStepWhoseWorkerNameHoldsASeparator) {
  Fixture f;
  f.setup(0);
  const Status s = f.step(1, {"w1", "a,b"});
  ASSERT_FALSE(s.is_ok());
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("rounds.worker[0]: 'a,b': ',' at byte 1"), std::string::npos) << s.message();
  EXPECT_EQ(f.rows("rounds"), 0);
  EXPECT_EQ(f.rows("workers"), 0);
  // Nothing of it was written: the same step commits with proper names.
  EXPECT_TRUE(f.step(1, {"w1"}).is_ok());
}

TEST(Store, AStepWithoutWorkersStoresNone) {
  Fixture f;
  f.setup(0);
  ASSERT_TRUE(f.step(1, {}).is_ok());
  EXPECT_EQ(sql_text(f.path, "SELECT coalesce(worker, 'NULL') FROM rounds WHERE step = 1"), "NULL");
  EXPECT_EQ(f.rows("workers"), 0);
}

TEST(Store, RecordsEachExperimentsEvaluationMode) {
  mg::testing::TestDir dir;
  const std::string path = dir.file("m.db");
  auto store = open_rw(path);
  ASSERT_NE(store, nullptr);
  const Topology topo = topology();
  auto physics = store->create_experiment(topo);
  auto stand_in = store->create_experiment(topo, EvaluationMode::kStandIn);
  ASSERT_TRUE(physics.ok() && stand_in.ok());
  EXPECT_EQ(sql_text(path, "SELECT group_concat(evaluation, ' ') FROM (SELECT evaluation FROM experiments ORDER BY id)"),
            "physics stand_in");
  auto rows = store->experiments();
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_EQ((*rows)[0].evaluation, EvaluationMode::kPhysics);
  EXPECT_EQ((*rows)[1].evaluation, EvaluationMode::kStandIn);
  EXPECT_EQ(store->experiment(*stand_in)->evaluation, EvaluationMode::kStandIn);
  // The column takes nothing else.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, "UPDATE experiments SET evaluation = 'magic'", nullptr, nullptr, &err), SQLITE_CONSTRAINT);
  EXPECT_NE(std::string(err != nullptr ? err : "").find("CHECK constraint failed"), std::string::npos);
  sqlite3_free(err);
  sqlite3_close(db);
  EXPECT_EQ(parse_evaluation_mode("physics"), EvaluationMode::kPhysics);
  EXPECT_EQ(parse_evaluation_mode(evaluation_mode_name(EvaluationMode::kStandIn)), EvaluationMode::kStandIn);
  EXPECT_FALSE(parse_evaluation_mode("stand-in").has_value());
}

TEST(WorkerList, EncodesSortedDistinctAndDecodesBack) {
  const std::vector<std::string> workers = {"b.host.2.ff", "a.host.1.00", "b.host.2.ff"};
  auto text = encode_worker_list(workers);
  ASSERT_TRUE(text.ok()) << text.status().message();
  EXPECT_EQ(*text, "a.host.1.00,b.host.2.ff");
  auto back = decode_worker_list(*text);
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(*back, (std::vector<std::string>{"a.host.1.00", "b.host.2.ff"}));
  auto one = decode_worker_list("local");
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(*one, std::vector<std::string>{"local"});
}

TEST(WorkerList, EncodeRefusesNoWorkersAndBadNames) {
  EXPECT_EQ(encode_worker_list({}).status().code(), Status::Code::kInvalidArgument);
  const std::vector<std::string> tab = {"ok", "t\tab"};
  auto bad = encode_worker_list(tab);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message().rfind("rounds.worker[1]: 't\\x09ab': control character \\x09 at byte 1", 0), 0u)
      << bad.status().message();
}

TEST(WorkerList, DecodeNamesTheBadItem) {
  for (const char* text : {"", "a,", "a,,b", "b,a", "a,a", "a,b c"}) {
    auto r = decode_worker_list(text);
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_EQ(r.status().code(), Status::Code::kCorruption) << text;
    EXPECT_EQ(r.status().message().rfind("rounds.worker[", 0), 0u) << r.status().message();
  }
  EXPECT_NE(decode_worker_list("b,a").status().message().find("rounds.worker[1]: 'a' is not after 'b'"),
            std::string::npos);
}

}  // namespace mg::coordinator
