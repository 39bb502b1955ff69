// `morphogrid export` and `morphogrid replay` as child processes: the
// export -> eval round trip gives the stored fitness, replay writes every
// format, --light off, bad input exits 2, and the database is never
// changed.
#include <sqlite3.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/replay/replay_db.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"

namespace mg::testing {
namespace {

using coordinator::Store;

BestIndividual best_of(std::int64_t ground) {
  auto store = Store::open(replay_db().path, Store::Mode::kReadOnly);
  EXPECT_TRUE(store.ok());
  return store.ok() ? best_individual(**store, ground) : BestIndividual{};
}

// Exports `best` into `dir` (its JSON in `json`) and returns the eval
// arguments that repeat its stored evaluation on `task`; empty if the
// export failed.
std::vector<std::string> exported_eval(const BestIndividual& best, const std::string& task, double eval_seconds,
                                       const TestDir& dir, std::string& json) {
  const CliResult ex = run_cli({"export", "--db", replay_db().path, "--individual", std::to_string(best.id)});
  EXPECT_EQ(ex.status, 0) << ex.err;
  if (ex.status != 0) return {};
  json = ex.out;
  const std::string file = dir.file("genome.json");
  write_file(file, ex.out);
  std::ostringstream seconds;
  seconds << eval_seconds;
  return {"eval", file, "--task", task, "--eval-seconds", seconds.str(), "--seed", std::to_string(best.seed), "--json"};
}

// `args` followed by `more`.
std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

std::string joined(const std::vector<std::string>& args) {
  std::string out;
  for (const std::string& a : args) out += (out.empty() ? "" : " ") + a;
  return out;
}

TEST(ExportCli, GenomeRoundTripsThroughEvalToTheStoredFitness) {
  const BestIndividual best = best_of(replay_db().walk_ground);
  ASSERT_GT(best.id, 0);
  const TestDir dir;
  std::string exported;
  const std::vector<std::string> eval = exported_eval(best, "walk", kWalkEvalSeconds, dir, exported);
  ASSERT_FALSE(eval.empty());
  const CliResult ev = run_cli(eval);
  ASSERT_EQ(ev.status, 0) << ev.err;
  const nlohmann::json r = nlohmann::json::parse(ev.out);
  EXPECT_EQ(r["valid"], true);
  EXPECT_EQ(r["fitness"].get<double>(), best.fitness);  // bit for bit
  // --compact is the same genome on one line.
  const CliResult compact =
      run_cli({"export", "--compact", "--db", replay_db().path, "--individual", std::to_string(best.id)});
  ASSERT_EQ(compact.status, 0);
  EXPECT_EQ(nlohmann::json::parse(compact.out), nlohmann::json::parse(exported));
  EXPECT_EQ(std::count(compact.out.begin(), compact.out.end(), '\n'), 1);
}

// A light ground's creature needs the ground's light to score what it
// scored: eval's --light-* options are that table's keys.
TEST(ExportCli, LightGenomeRoundTripsThroughEvalWithTheGroundsLight) {
  const BestIndividual best = best_of(replay_db().light_ground);
  ASSERT_GT(best.id, 0);
  const TestDir dir;
  std::string exported;
  const std::vector<std::string> base = exported_eval(best, "light", kLightEvalSeconds, dir, exported);
  ASSERT_FALSE(base.empty());
  // replay_db.cc: light = { start_distance = 3.0, sensing_radius = 10.0, relocation_period = 1.0 }
  const CliResult same = run_cli(with(base, {"--light-start-distance", "3", "--light-sensing-radius", "10",
                                              "--light-relocation-period", "1"}));
  ASSERT_EQ(same.status, 0) << same.err;
  const nlohmann::json r = nlohmann::json::parse(same.out);
  EXPECT_EQ(r["fitness"].get<double>(), best.fitness);  // bit for bit
  EXPECT_EQ(r["light"]["start_distance"].get<double>(), 3.0);
  EXPECT_EQ(r["light"]["relocation_period"].get<double>(), 1.0);
  // The default light (10 m away, never moving) is another environment.
  const CliResult other = run_cli(base);
  ASSERT_EQ(other.status, 0) << other.err;
  EXPECT_NE(nlohmann::json::parse(other.out)["fitness"].get<double>(), best.fitness);
  // A value the topology would refuse exits 2 and names the option.
  const CliResult bad = run_cli(with(base, {"--light-sensing-radius", "0.5"}));
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--light-sensing-radius"), std::string::npos) << bad.err;
}

TEST(ReplayCli, WritesEveryFormat) {
  const BestIndividual best = best_of(replay_db().light_ground);
  const TestDir tmp;
  const std::string& dir = tmp.path();
  for (const char* ext : {"svg", "png", "json", "html"}) {
    const std::string out = dir + "/r." + ext;
    const CliResult r =
        run_cli({"replay", "--db", replay_db().path, "--individual", std::to_string(best.id), "--out", out});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("wrote " + out), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("seed " + std::to_string(best.seed)), std::string::npos) << r.out;
    EXPECT_GT(std::filesystem::file_size(out), 1000u);
  }
  const nlohmann::json j = nlohmann::json::parse(read_file(dir + "/r.json"));
  EXPECT_EQ(j["fitness"].get<double>(), best.fitness);
  EXPECT_EQ(j["stored_fitness"].get<double>(), best.fitness);
  EXPECT_TRUE(j["light"].is_object());
  EXPECT_EQ(read_file(dir + "/r.png").substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
}

TEST(ReplayCli, LightOffAndSeed) {
  const BestIndividual best = best_of(replay_db().light_ground);
  const TestDir tmp;
  const std::string& dir = tmp.path();
  const CliResult r = run_cli({"replay", "--db", replay_db().path, "--individual", std::to_string(best.id), "--light",
                               "off", "--seed", "12345", "--out", dir + "/off.json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(read_file(dir + "/off.json"));
  EXPECT_TRUE(j["light"].is_null());
  EXPECT_EQ(j["light_off"], true);
  EXPECT_EQ(j["seed"], 12345);
  EXPECT_EQ(j["seed_source"], "option");
  EXPECT_EQ(j["fitness_task"], "walk");
}

TEST(ReplayCli, BadInputExitsTwoWithAClearMessage) {
  const std::string db = replay_db().path;
  const TestDir tmp;
  const std::string& dir = tmp.path();
  const std::string id = std::to_string(best_of(replay_db().walk_ground).id);
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  write_file(dir + "/text.db", "this is not a database\n");
  // A copy of the database that claims another schema version (99).
  std::filesystem::copy_file(db, dir + "/v2.db");
  {
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open((dir + "/v2.db").c_str(), &h), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(h, "PRAGMA user_version = 99; UPDATE meta SET value = '99' WHERE key = 'schema_version';",
                           nullptr, nullptr, nullptr),
              SQLITE_OK);
    sqlite3_close(h);
  }
  const std::vector<Case> cases = {
      {{"replay", "--db", db, "--individual", "999999", "--out", dir + "/x.svg"}, "999999"},
      {{"replay", "--db", db, "--individual", "0", "--out", dir + "/x.svg"}, "no individual"},
      {{"replay", "--db", db, "--individual", "-4", "--out", dir + "/x.svg"}, "no individual"},
      {{"replay", "--db", db, "--individual", "abc", "--out", dir + "/x.svg"}, "individual"},
      {{"replay", "--db", dir + "/missing.db", "--individual", id, "--out", dir + "/x.svg"}, "no such database"},
      {{"replay", "--db", dir + "/text.db", "--individual", id, "--out", dir + "/x.svg"}, "text.db"},
      {{"replay", "--db", dir + "/v2.db", "--individual", id, "--out", dir + "/x.svg"}, "version"},
      {{"replay", "--db", db, "--individual", id, "--out", dir + "/x.gif"}, "extension"},
      {{"replay", "--db", db, "--individual", id, "--light", "dim", "--out", dir + "/x.svg"}, "--light"},
      {{"replay", "--db", db, "--individual", id, "--frame-interval", "0", "--out", dir + "/x.svg"},
       "frame_interval"},
      {{"replay", "--db", db, "--individual", id}, "--out"},
      {{"export", "--db", db, "--individual", "999999"}, "999999"},
      {{"export", "--db", dir + "/missing.db", "--individual", id}, "no such database"},
      {{"export", "--db", dir + "/v2.db", "--individual", id}, "version"},
      {{"export", "--db", db}, "--individual"},
  };
  for (const Case& c : cases) {
    const CliResult r = run_cli(c.args);
    EXPECT_EQ(r.status, 2) << joined(c.args) << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << joined(c.args) << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << joined(c.args) << "\n" << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.svg"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.gif"));
}

TEST(ReplayCli, NeverChangesTheDatabase) {
  // A private copy, so that nothing else touches it meanwhile.
  const TestDir tmp;
  const std::string& dir = tmp.path();
  const std::string db = dir + "/copy.db";
  std::filesystem::copy_file(replay_db().path, db);
  const std::string before = read_file(db);
  const auto mtime = std::filesystem::last_write_time(db);
  const std::string id = std::to_string(best_of(replay_db().light_ground).id);
  EXPECT_EQ(run_cli({"export", "--db", db, "--individual", id}).status, 0);
  EXPECT_EQ(run_cli({"replay", "--db", db, "--individual", id, "--out", dir + "/r.svg"}).status, 0);
  EXPECT_EQ(run_cli({"replay", "--db", db, "--individual", "999999", "--out", dir + "/r.svg"}).status, 2);
  EXPECT_EQ(read_file(db), before);
  EXPECT_EQ(std::filesystem::last_write_time(db), mtime);
  // SQLite's WAL readers may leave an empty -wal (and the -shm index) beside it; never content.
  if (std::filesystem::exists(db + "-wal")) {
    EXPECT_EQ(std::filesystem::file_size(db + "-wal"), 0u);
  }
  EXPECT_FALSE(std::filesystem::exists(db + "-journal"));
}

TEST(ReplayCli, HelpNamesEveryOption) {
  const CliResult r = run_cli({"replay", "--help"});
  EXPECT_EQ(r.status, 0);
  for (const char* opt : {"--db", "--individual", "--out", "--light", "--seed", "--frame-interval"}) {
    EXPECT_NE(r.out.find(opt), std::string::npos) << opt;
  }
  const CliResult e = run_cli({"export", "--help"});
  EXPECT_EQ(e.status, 0);
  EXPECT_NE(e.out.find("--compact"), std::string::npos);
}

}  // namespace
}  // namespace mg::testing
