// `morphogrid run` and `morphogrid digest` as separate processes on
// experiments/smoke.toml: a coordinator killed with SIGKILL at several
// moments (one of them inside a commit's transaction) and restarted each
// time ends with the digest of an undisturbed run, and PRAGMA
// integrity_check says ok after every kill; SIGINT stops cleanly; a bad
// topology leaves the database byte for byte unchanged; two experiments in
// one run have the digests they have alone.
#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "coordinator/store/schema.h"
#include "tests/integration/runtime/child_process.h"
#include "tests/integration/store/db_query.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

std::string smoke_path() { return std::string(MG_SOURCE_DIR) + "/experiments/smoke.toml"; }

// Runs a command to its end; returns the exit status.
int run_to_end(const std::vector<std::string>& args, std::string* out = nullptr, std::string* err = nullptr,
               const EnvAdditions& env = {}) {
  CliOptions options;
  options.env = env;
  const CliResult r = run_cli(args, options);
  if (out != nullptr) *out = r.out;
  if (err != nullptr) *err = r.err;
  EXPECT_FALSE(r.timed_out) << args.front() << " did not finish";
  return r.status;
}

std::string digest_of(const std::string& db, const std::string& experiment = "") {
  std::vector<std::string> args = {"digest", "--db", db};
  if (!experiment.empty()) {
    args.push_back("--experiment");
    args.push_back(experiment);
  }
  std::string out, err;
  EXPECT_EQ(run_to_end(args, &out, &err), 0) << err;
  EXPECT_TRUE(std::regex_match(out, std::regex("[0-9a-f]{32}\n"))) << "digest printed: " << out;
  return out.substr(0, 32);
}

// The digest of an undisturbed smoke run, computed once per test process.
const std::string& undisturbed_digest() {
  static const std::string digest = [] {
    const TestDir dir("undisturbed");
    const std::string db = dir.file("undisturbed.db");
    std::string out, err;
    EXPECT_EQ(run_to_end({"run", smoke_path(), "--db", db}, &out, &err), 0) << err;
    EXPECT_NE(out.find("experiment 1 \"smoke\": finished"), std::string::npos) << out;
    EXPECT_EQ(integrity_check(db), "ok");
    return digest_of(db);
  }();
  return digest;
}

std::int64_t rounds(const std::string& db) { return query_int(db, "SELECT count(*) FROM rounds").value_or(0); }

TEST(RunCli, SmokeRunsAreReproducible) {
  const TestDir dir;
  const std::string db = dir.file("again.db");
  std::string out;
  ASSERT_EQ(run_to_end({"run", smoke_path(), "--db", db, "--quiet"}, &out), 0);
  EXPECT_EQ(digest_of(db), undisturbed_digest());
  EXPECT_EQ(digest_of(db, "1"), undisturbed_digest());
  EXPECT_NE(out.find("digest " + undisturbed_digest()), std::string::npos) << out;
  // Run again: nothing to do, same digest.
  ASSERT_EQ(run_to_end({"run", smoke_path(), "--db", db}, &out), 0);
  EXPECT_NE(out.find("already ended: experiment 1"), std::string::npos) << out;
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM experiments"), 1);
  EXPECT_EQ(digest_of(db), undisturbed_digest());
}

TEST(RunCli, SigkillAtManyMomentsThenRestartGivesTheUndisturbedDigest) {
  const std::string expected = undisturbed_digest();
  const TestDir dir;
  const std::string db = dir.file("killed.db");
  const std::vector<std::string> run = {"run", smoke_path(), "--db", db, "--quiet"};
  const std::int64_t total = 41;  // commits of a whole smoke run (checked below)

  // Each moment: how to start the run, and when it has reached the moment.
  struct Moment {
    std::string what;
    std::vector<std::pair<std::string, std::string>> env;
    std::function<bool(const Child&)> reached;
    int paused_commit = 0;  // killed inside this commit: the ones before it survive, it does not
  };
  auto after_rounds = [&](std::int64_t n) {
    return [&db, n](const Child&) { return rounds(db) >= n; };
  };
  auto paused = [](const Child& p) { return p.err().find("paused inside commit") != std::string::npos; };
  const std::vector<Moment> moments = {
      {"at once, before the schema or anything else is written", {}, [](const Child&) { return true; }},
      {"after the 3rd round commit", {}, after_rounds(3)},
      {"inside the transaction of a commit (2nd of this process)", {{"MG_TEST_PAUSE_IN_COMMIT", "2"}}, paused, 2},
      {"after 15 round commits", {}, after_rounds(15)},
      {"while the Tier-2 ground has just started",
       {},
       [&db](const Child&) {
         return query_int(db, "SELECT count(*) FROM grounds WHERE tier = 2 AND status = 'running'").value_or(0) > 0;
       }},
      {"inside the transaction of a Tier-2 commit", {{"MG_TEST_PAUSE_IN_COMMIT", "3"}}, paused, 3},
      // Six, not fewer: the last steps of a smoke run take milliseconds, and
      // a kill sent after the final commit (while the figures are drawn)
      // finds nothing left to interrupt.
      {"six round commits before the end", {}, after_rounds(total - 6)},
  };
  std::int64_t before = 0;
  for (std::size_t i = 0; i < moments.size(); ++i) {
    const Moment& m = moments[i];
    Child p(run, dir.path(), "kill" + std::to_string(i), m.env);
    ASSERT_TRUE(p.started());
    ASSERT_TRUE(wait_for([&] { return m.reached(p) || p.wait(0.0).has_value(); }, 60.0)) << m.what;
    ASSERT_FALSE(p.wait(0.0).has_value()) << m.what << ": the run ended before the kill\n" << p.err();
    // While a commit is paused, a reader sees what was committed before it.
    const std::int64_t committed = m.paused_commit > 0 ? rounds(db) : 0;
    p.signal(SIGKILL);
    ASSERT_EQ(p.wait(10.0), 128 + SIGKILL) << m.what;
    const std::int64_t after = rounds(db);
    std::printf("killed %s: %lld round commits in the database\n", m.what.c_str(), static_cast<long long>(after));
    EXPECT_GE(after, before) << m.what;
    if (m.paused_commit > 0) {
      // The commits before the paused one survive (each holds a round at
      // least; the writer may put several in one), the paused one does not.
      EXPECT_GE(after, before + m.paused_commit - 1) << m.what;
      EXPECT_EQ(after, committed) << m.what;
    }
    before = after;
    if (std::filesystem::exists(db)) {
      EXPECT_EQ(integrity_check(db), "ok") << m.what;
    }
  }
  EXPECT_LT(before, total);
  std::string out, err;
  ASSERT_EQ(run_to_end(run, &out, &err), 0) << err;
  EXPECT_EQ(rounds(db), total);
  EXPECT_EQ(integrity_check(db), "ok");
  EXPECT_EQ(digest_of(db), expected);
  // Every step was committed once, whatever was lost in the kills.
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM (SELECT ground_id, step FROM rounds GROUP BY ground_id, step)"),
            total);
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM experiments"), 1);
}

TEST(RunCli, SigintStopsAfterACommitAndTheRunResumes) {
  const TestDir dir;
  const std::string db = dir.file("int.db");
  const std::vector<std::string> run = {"run", smoke_path(), "--db", db};
  {
    Child p(run, dir.path(), "interrupted");
    ASSERT_TRUE(wait_for([&] { return rounds(db) >= 4 || p.wait(0.0).has_value(); }, 60.0));
    p.signal(SIGINT);
    ASSERT_EQ(p.wait(30.0), 130) << p.err();
    EXPECT_NE(p.out().find("stopped by SIGINT after the latest commit"), std::string::npos) << p.out();
    EXPECT_EQ(query_int(db, "SELECT count(*) FROM experiments WHERE status = 'running'"), 1);
  }
  EXPECT_EQ(integrity_check(db), "ok");
  std::string out;
  ASSERT_EQ(run_to_end(run, &out), 0);
  EXPECT_NE(out.find("resuming experiment 1"), std::string::npos) << out;
  EXPECT_EQ(digest_of(db), undisturbed_digest());
}

// docs/deploy.md "Backing up while it runs": sqlite3's online backup of the
// database, taken while the coordinator is inside a commit's transaction,
// holds exactly what was committed before it (what the run, killed there,
// leaves), passes the integrity check, and a run resumed from it ends with
// the undisturbed digest, as does the original.
TEST(RunCli, AnOnlineBackupTakenMidCommitResumesToTheUndisturbedDigest) {
  const TestDir dir;
  const std::string db = dir.file("live.db");
  const std::string backup = dir.file("backup.db");
  const std::vector<std::string> run = {"run", smoke_path(), "--db", db, "--quiet"};
  {
    Child p(run, dir.path(), "paused", {{"MG_TEST_PAUSE_IN_COMMIT", "5"}});
    ASSERT_TRUE(p.started());
    ASSERT_TRUE(wait_for([&] { return p.err().find("paused inside commit") != std::string::npos || p.wait(0.0).has_value(); },
                         60.0));
    ASSERT_FALSE(p.wait(0.0).has_value()) << "the run ended before its 5th commit\n" << p.err();
    ProcessOptions backup_command;
    backup_command.argv = {"/usr/bin/sqlite3", db, ".backup '" + backup + "'"};
    Process sqlite(backup_command);
    ASSERT_TRUE(sqlite.started()) << sqlite.start_error();
    ASSERT_EQ(sqlite.wait(30.0), 0) << sqlite.err();
    p.signal(SIGKILL);
    ASSERT_EQ(p.wait(10.0), 128 + SIGKILL);
  }
  EXPECT_EQ(integrity_check(backup), "ok");
  EXPECT_EQ(integrity_check(db), "ok");  // also recovers the killed writer's WAL
  // The backup holds what was committed when it was taken, which is what
  // the killed run left: at least 4 rounds (the writer may put several in
  // one transaction), not the commit in progress.
  EXPECT_GE(rounds(backup), 4);
  EXPECT_EQ(rounds(backup), rounds(db));
  EXPECT_EQ(digest_of(backup), digest_of(db));
  for (const std::string& file : {backup, db}) {
    std::string out, err;
    ASSERT_EQ(run_to_end({"run", smoke_path(), "--db", file}, &out, &err), 0) << err;
    EXPECT_NE(out.find("resuming experiment 1"), std::string::npos) << out;
    EXPECT_EQ(digest_of(file), undisturbed_digest()) << file;
  }
}

TEST(RunCli, ABadTopologyIsReportedWithItsPositionAndChangesNothing) {
  const TestDir dir;
  const std::string db = dir.file("keep.db");
  ASSERT_EQ(run_to_end({"run", smoke_path(), "--db", db, "--quiet"}), 0);
  const std::string bytes = read_file(db);
  ASSERT_FALSE(bytes.empty());

  std::string smoke = read_file(smoke_path());
  const std::map<std::string, std::pair<std::string, std::string>> cases = {
      {"type", {"population = 12\ntournaments = 24\ntournament_size", "population = \"ten\"\ntournaments = 24\ntournament_size"}},
      {"unknown", {"round_size = 2\neval_seconds = 2.0\nsource", "round_sise = 2\neval_seconds = 2.0\nsource"}},
      {"range", {"replicas = 2", "replicas = 0"}},
      {"unfilled", {"[[pools]]\nname = \"walkers\"\n", "[[pools]]\nname = \"walkers\"\n\n[[pools]]\nname = \"spare\"\n"}},
      {"nosource", {"source = { pool = \"walkers\" }\n", ""}},
      {"cycle", {"light = {", "promotion = { pool = \"walkers\", best = 1 }\nlight = {"}},
  };
  std::map<std::string, std::string> messages;
  for (const auto& [name, edit] : cases) {
    std::string text = smoke;
    const auto at = text.find(edit.first);
    ASSERT_NE(at, std::string::npos) << name;
    text.replace(at, edit.first.size(), edit.second);
    const std::string file = dir.file(name + ".toml");
    write_file(file, text);
    std::string out, err;
    EXPECT_EQ(run_to_end({"run", file, "--db", db}, &out, &err), 2) << name;
    messages[name] = err;
    EXPECT_EQ(err.rfind(file + ":", 0), 0u) << name << ": " << err;
    // A new database is not even created.
    EXPECT_EQ(run_to_end({"run", file, "--db", dir.file("new.db")}), 2);
    EXPECT_FALSE(std::filesystem::exists(dir.file("new.db")));
  }
  const std::string p = dir.file("");
  EXPECT_EQ(messages["type"], p + "type.toml:20:14: grounds[0].population: must be an integer, got a string\n");
  EXPECT_EQ(messages["unknown"].substr(0, (p + "unknown.toml:23:1: grounds[0].round_sise: unknown key").size()),
            p + "unknown.toml:23:1: grounds[0].round_sise: unknown key");
  EXPECT_EQ(messages["range"], p + "range.toml:19:12: grounds[0].replicas: must be in [1, 10000], got 0\n");
  EXPECT_EQ(messages["unfilled"], p + "unfilled.toml:16:8: pools[1].name: no ground promotes into pool \"spare\"\n");
  EXPECT_EQ(messages["nosource"], p + "nosource.toml:28:1: grounds[1].source: a tier-2 ground needs a source pool: "
                                      "source = { pool = \"name\" }\n");
  EXPECT_EQ(messages["cycle"], p + "cycle.toml:32:19: grounds[1].source.pool: cycle: follow -> pool walkers -> follow\n");
  EXPECT_EQ(read_file(db), bytes);
}

TEST(RunCli, TwoExperimentsInOneRunHaveTheirSoloDigests) {
  const TestDir dir;
  const std::string other_path = dir.file("other.toml");
  write_file(other_path, replace_once(replace_once(read_file(smoke_path()), "name = \"smoke\"", "name = \"other\""),
                                      "seed = 20240601", "seed = 99"));
  ASSERT_EQ(run_to_end({"run", other_path, "--db", dir.file("other-alone.db"), "--quiet"}), 0);
  const std::string other_alone = digest_of(dir.file("other-alone.db"));

  const std::string both = dir.file("both.db");
  std::string out;
  ASSERT_EQ(run_to_end({"run", smoke_path(), other_path, "--db", both}, &out), 0);
  EXPECT_NE(out.find("experiment 1 \"smoke\": finished"), std::string::npos) << out;
  EXPECT_NE(out.find("experiment 2 \"other\": finished"), std::string::npos) << out;
  EXPECT_EQ(digest_of(both, "1"), undisturbed_digest());
  EXPECT_EQ(digest_of(both, "2"), other_alone);
  EXPECT_NE(digest_of(both), undisturbed_digest());
  // Interleaved: the second experiment's first commit comes before the first one's last.
  EXPECT_LT(query_int(both, "SELECT min(r.id) FROM rounds r JOIN grounds g ON g.id = r.ground_id WHERE g.experiment_id = 2"),
            query_int(both, "SELECT max(r.id) FROM rounds r JOIN grounds g ON g.id = r.ground_id WHERE g.experiment_id = 1"));
}

TEST(RunCli, RefusesADatabaseOfAnotherSchemaVersion) {
  const TestDir dir;
  const std::string db = dir.file("v.db");
  ASSERT_EQ(run_to_end({"run", smoke_path(), "--db", db, "--quiet"}), 0);
  const std::string current = std::to_string(coordinator::kSchemaVersion);
  // As a file of the previous version (which did not record the evaluation mode) says.
  const std::string other = std::to_string(coordinator::kSchemaVersion - 1);
  exec_sql(db, "UPDATE meta SET value = '" + other + "' WHERE key = 'schema_version'");
  std::string err;
  EXPECT_EQ(run_to_end({"run", smoke_path(), "--db", db}, nullptr, &err), 2);
  EXPECT_NE(err.find("database schema version " + other + "; this build of morphogrid reads version " + current),
            std::string::npos)
      << err;
  EXPECT_EQ(run_to_end({"digest", "--db", db}, nullptr, &err), 2);
  EXPECT_EQ(run_to_end({"digest", "--db", dir.file("missing.db")}, nullptr, &err), 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing.db")));
  exec_sql(db, "UPDATE meta SET value = '" + current + "' WHERE key = 'schema_version'");
  EXPECT_EQ(run_to_end({"digest", "--db", db, "--experiment", "7"}, nullptr, &err), 2);
  EXPECT_NE(err.find("no experiment with id 7"), std::string::npos) << err;
}

}  // namespace
}  // namespace mg::testing
