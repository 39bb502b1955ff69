// docs/python.md, run as the page gives it: its marked blocks (the type
// generation with idlc, the DDS reader mg_cluster.py, the database reader
// mg_db.py) are taken from the page, the readers run in the venv of
// deploy/local/tools.sh ($MG_PYTHON_VENV, default build/python-venv)
// against a live coordinator and worker, secured with DDS Security (the
// readers use an observer identity), on the loopback DDS configuration
// (domain 163) and their database, and what they print is compared with
// `morphogrid status --json` (cluster and database) and with plain SQL.
// Without the venv the test is skipped, naming the command that makes it,
// unless MG_REQUIRE_PYTHON_DDS=1 (CI): then it fails.
#include <signal.h>
#include <sqlite3.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/python/recipe.h"
#include "tests/integration/runtime/child_process.h"
#include "tests/integration/security/pki.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

namespace fs = std::filesystem;

constexpr int kDomain = 163;  // this folder's DDS domain id
constexpr double kTimeout = 90.0;

std::string venv_dir() {
  const char* env = std::getenv("MG_PYTHON_VENV");
  return env != nullptr && *env != '\0' ? env : MG_PYTHON_VENV;
}

bool python_required() {
  const char* env = std::getenv("MG_REQUIRE_PYTHON_DDS");
  return env != nullptr && std::string(env) == "1";
}

// Skips the test without the venv's python3 (fails it under MG_REQUIRE_PYTHON_DDS=1).
#define MG_REQUIRE_PYTHON_VENV(python)                                                              \
  const std::string python = venv_dir() + "/bin/python3";                                          \
  if (!fs::exists(python)) {                                                                        \
    const std::string why = python + " is missing: run deploy/local/tools.sh (deploy/local/test.sh does)"; \
    if (python_required()) FAIL() << why << " (MG_REQUIRE_PYTHON_DDS=1)";                           \
    GTEST_SKIP() << why;                                                                            \
  }

struct Ran {
  int status = -1;
  std::string out, err;
};

// `argv` in `cwd` with `env` added, to its end (ended with its group at the deadline).
Ran run(const std::vector<std::string>& argv, const std::string& cwd, const EnvAdditions& env = {}) {
  ProcessOptions o;
  o.argv = argv;
  o.cwd = cwd;
  o.env = env;
  Process p(o);
  EXPECT_TRUE(p.started()) << argv[0] << ": " << p.start_error();
  const Process::Finished f = p.finish(kTimeout);
  EXPECT_FALSE(f.timed_out) << argv[0] << " timed out";
  return {f.timed_out ? -1 : f.status, p.out(), p.err()};
}

// The page's recipes written into `dir`, laid out as in the repository
// (proto/ and build/python-venv as links), then generate.sh run there:
// the Python types in dir/build/python-types.
void lay_out_recipes(const std::string& dir) {
  const Recipes recipes = extract_recipes(read_file(source_dir() + "/docs/python.md"));
  ASSERT_EQ(recipes.error, "") << "docs/python.md";
  for (const char* name : {"generate.sh", "mg_cluster.py", "mg_db.py"}) {
    ASSERT_EQ(recipes.files.count(name), 1u) << "docs/python.md has no block marked <!-- recipe: " << name << " -->";
  }
  for (const auto& [name, text] : recipes.files) write_file(dir + "/" + name, text);
  fs::create_directory_symlink(source_dir() + "/proto", dir + "/proto");
  fs::create_directories(dir + "/build");
  fs::create_directory_symlink(fs::absolute(venv_dir()), dir + "/build/python-venv");
  const Ran gen = run({"/bin/bash", "-e", "-u", "-o", "pipefail", "generate.sh"}, dir);
  ASSERT_EQ(gen.status, 0) << gen.out << gen.err;
  ASSERT_TRUE(fs::exists(dir + "/build/python-types/mg/idl/_ground.py")) << gen.out << gen.err;
  ASSERT_TRUE(fs::exists(dir + "/build/python-types/mg/idl/_worker.py")) << gen.out << gen.err;
}

// A script's report; every line it printed must be of a known form.
Report report_of(const Ran& r) {
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  Report rep = parse_report(r.out);
  EXPECT_TRUE(rep.unparsed.empty()) << "lines of no known form:\n" << r.out;
  return rep;
}

// `morphogrid status --json ARGS...`: the whole object.
nlohmann::json status_json(const std::vector<std::string>& args) {
  std::vector<std::string> all = {"status", "--json"};
  all.insert(all.end(), args.begin(), args.end());
  const CliResult r = run_cli(all, loopback_cli(kTimeout));
  EXPECT_EQ(r.status, 0) << r.err;
  auto j = nlohmann::json::parse(r.out, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << r.out << r.err;
  return j.is_discarded() ? nlohmann::json::object() : j;
}

// The one experiment of a status object.
nlohmann::json only_experiment(const nlohmann::json& status) {
  const bool one = status.contains("experiments") && status["experiments"].size() == 1;
  EXPECT_TRUE(one) << status.dump(2);
  return one ? status["experiments"][0] : nlohmann::json::object();
}

// The script's grounds are status's: same labels, states, tournaments, best and mean.
void expect_grounds_as_status(const std::vector<GroundLine>& lines, const nlohmann::json& experiment) {
  ASSERT_EQ(lines.size(), 3u) << experiment.dump(2);  // walk#0, walk#1, follow
  ASSERT_EQ(lines.size(), experiment["grounds"].size()) << experiment.dump(2);
  std::map<std::string, nlohmann::json> by_label;
  for (const nlohmann::json& g : experiment["grounds"]) by_label[g["label"].get<std::string>()] = g;
  for (const GroundLine& l : lines) {
    SCOPED_TRACE(l.label);
    ASSERT_EQ(by_label.count(l.label), 1u);
    const nlohmann::json& g = by_label[l.label];
    EXPECT_EQ(l.experiment, experiment["id"].get<long long>());
    EXPECT_EQ(l.experiment_name, experiment["name"].get<std::string>());
    EXPECT_EQ(l.state, g["state"].get<std::string>());
    EXPECT_EQ(l.state, "finished");
    EXPECT_EQ(l.done, g["tournaments_done"].get<long long>());
    EXPECT_EQ(l.total, g["tournaments_total"].get<long long>());
    ASSERT_TRUE(l.best.has_value() && l.mean.has_value());
    ASSERT_TRUE(g["best"].is_number() && g["mean"].is_number()) << g.dump();
    EXPECT_DOUBLE_EQ(*l.best, g["best"].get<double>());
    EXPECT_DOUBLE_EQ(*l.mean, g["mean"].get<double>());
  }
}

using Promotion = std::tuple<std::string, std::string, long long, int, double>;  // pool, ground, id, rank, fitness

std::vector<Promotion> promotions_of(const std::vector<PromotionLine>& lines) {
  std::vector<Promotion> out;
  for (const PromotionLine& p : lines) out.emplace_back(p.pool, p.ground, p.individual, p.rank, p.fitness);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Promotion> promotions_of(const nlohmann::json& experiment) {
  std::vector<Promotion> out;
  for (const nlohmann::json& p : experiment["promotions"]) {
    out.emplace_back(p["pool"], p["from_ground"], p["individual"], p["rank"], p["fitness"]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The worker the script heard is the one status hears, with its count.
void expect_workers_as_status(const std::vector<WorkerLine>& lines, const nlohmann::json& status) {
  ASSERT_EQ(lines.size(), 1u);
  ASSERT_EQ(status["workers"].size(), 1u) << status.dump(2);
  const nlohmann::json& w = status["workers"][0];
  EXPECT_EQ(lines[0].name, "py-w1");
  EXPECT_EQ(lines[0].name, w["name"].get<std::string>());
  EXPECT_EQ(lines[0].id, w["id"].get<std::string>());
  EXPECT_EQ(lines[0].state, "serving");
  EXPECT_GT(lines[0].creatures, 0);
  EXPECT_EQ(lines[0].creatures, w["evaluations"].get<long long>());
}

// A ground's best valid evaluation, found in `evaluations` (not in
// ground_best, which mg_db.py reads): {individual id, fitness}.
std::pair<long long, double> best_evaluation(const std::string& db_path, const std::string& label) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  const char* sql =
      "SELECT i.id, ev.fitness FROM evaluations ev JOIN grounds g ON g.id = ev.ground_id "
      "JOIN individuals i ON i.ground_id = ev.ground_id AND i.individual = ev.individual "
      "WHERE g.label = ?1 AND ev.valid = 1 ORDER BY ev.fitness DESC, ev.step, ev.item LIMIT 1";
  EXPECT_EQ(sqlite3_prepare_v2(db, sql, -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_bind_text(st, 1, label.c_str(), -1, SQLITE_TRANSIENT);
  std::pair<long long, double> best{-1, 0.0};
  if (sqlite3_step(st) == SQLITE_ROW) best = {sqlite3_column_int64(st, 0), sqlite3_column_double(st, 1)};
  sqlite3_finalize(st);
  sqlite3_close(db);
  return best;
}

void expect_best_ever_as_sql(const std::vector<GroundLine>& lines, const std::string& db) {
  for (const GroundLine& l : lines) {
    SCOPED_TRACE(l.label);
    const auto [id, fitness] = best_evaluation(db, l.label);
    ASSERT_GT(id, 0);
    ASSERT_TRUE(l.best_ever_individual.has_value() && l.best_ever.has_value());
    EXPECT_EQ(*l.best_ever_individual, id);
    EXPECT_DOUBLE_EQ(*l.best_ever, fitness);
    EXPECT_GE(*l.best_ever, *l.best);  // the best ever is at least the best of the population now
  }
}

TEST(PythonRecipe, ReadsTheLiveClusterAndTheDatabaseAsStatusDoes) {
  MG_REQUIRE_PYTHON_VENV(python);
  const TestDir tmp("python");
  const std::string& dir = tmp.path();
  const std::string db = dir + "/study.db";
  lay_out_recipes(dir);
  if (HasFatalFailure()) return;

  // A secured cluster, as clusters run (docs/security.md): the recipe
  // reads it with an observer's identity.
  TestPki pki(dir, "pki");
  const std::string observer = pki.identity("observer", "obs");
  const std::string domain = std::to_string(kDomain);
  Child worker({"worker", "--domain", domain, "--name", "py-w1", "--procs", "2", "--security",
                pki.identity("worker", "py-w1")},
               dir, "worker");
  Child coordinator({"coordinator", "--serve", "--db", db, source_dir() + "/experiments/smoke.toml", "--domain",
                     domain, "--sync", "normal", "--security", pki.identity("coordinator", "coord")},
                    dir, "coordinator");
  const auto finished = [&] { return !lines_with(coordinator.err(), "[smoke] experiment finished").empty(); };
  // A coordinator that exits (it should not, with --serve) ends the wait too.
  wait_for([&] { return finished() || !coordinator.running(); }, kTimeout);
  ASSERT_TRUE(finished()) << coordinator.err() << worker.err();

  // The cluster, as mg_cluster.py hears it and as status does.
  const EnvAdditions env = {{"CYCLONEDDS_URI", loopback_config_uri()}, {"PYTHONPATH", dir + "/build/python-types"}};
  const Report live =
      report_of(run({python, "mg_cluster.py", "--domain", domain, "--wait", "3", "--security", observer}, dir, env));
  const nlohmann::json cluster = status_json({"--domain", domain, "--wait", "3", "--security", observer});
  expect_grounds_as_status(live.grounds, only_experiment(cluster));
  ASSERT_FALSE(live.promotions.empty());
  EXPECT_EQ(promotions_of(live.promotions), promotions_of(only_experiment(cluster)));
  expect_workers_as_status(live.workers, cluster);
  // The Python participants came and went: morphogrid's processes are still there.
  EXPECT_TRUE(coordinator.running()) << coordinator.err();
  EXPECT_TRUE(worker.running()) << worker.err();

  // The database, as mg_db.py reads it while the coordinator has it open,
  // as status reads it, and as plain SQL finds it.
  const Report stored = report_of(run({python, "mg_db.py", db}, dir));
  const nlohmann::json from_db = only_experiment(status_json({"--db", db}));
  expect_grounds_as_status(stored.grounds, from_db);
  expect_best_ever_as_sql(stored.grounds, db);
  EXPECT_EQ(promotions_of(stored.promotions), promotions_of(from_db));
  EXPECT_EQ(stored.promotions.size(), 4u);  // two from each walking replica
  // The cluster's latest promotion of the pool is one of the stored ones.
  for (const Promotion& p : promotions_of(live.promotions)) {
    const auto all = promotions_of(stored.promotions);
    EXPECT_TRUE(std::find(all.begin(), all.end(), p) != all.end()) << std::get<1>(p) << " #" << std::get<2>(p);
  }

  // Every experiment has ended: a coordinator stopped then exits 0.
  coordinator.signal(SIGTERM);
  EXPECT_EQ(coordinator.wait(kTimeout), std::optional<int>(0)) << coordinator.err();
  worker.signal(SIGTERM);
  EXPECT_EQ(worker.wait(kTimeout), std::optional<int>(0)) << worker.err();
}

TEST(PythonRecipe, MarkedBlocksAreExtractedAndABrokenMarkerIsNamed) {
  const Recipes ok = extract_recipes("text\n<!-- recipe: a.py -->\n```python\nprint(1)\n\nx = 2\n```\nmore\n");
  EXPECT_EQ(ok.error, "");
  ASSERT_EQ(ok.files.size(), 1u);
  EXPECT_EQ(ok.files.at("a.py"), "print(1)\n\nx = 2\n");
  const Recipes no_fence = extract_recipes("a\n<!-- recipe: a.py -->\n\n```python\nx\n```\n");
  EXPECT_EQ(no_fence.error, "line 3: recipe a.py: no ``` fence on the line after its marker");
  const Recipes open = extract_recipes("<!-- recipe: a.sh -->\n```sh\nls\n");
  EXPECT_EQ(open.error, "line 3: recipe a.sh: its block has no closing ```");
  const Recipes twice = extract_recipes("<!-- recipe: a -->\n```\n```\n<!-- recipe: a -->\n```\n```\n");
  EXPECT_EQ(twice.error, "line 4: recipe a is marked twice");
}

TEST(PythonRecipe, ReportLinesOfTheScriptsAreParsed) {
  const Report r = parse_report(
      "ground 1 [smoke] walk#0: finished, 24/24 tournaments, best 0.5 mean 0.25\n"
      "ground 2 [x y] follow: running, 3/9 tournaments, no valid individual, best ever none\n"
      "ground 1 [smoke] walk#1: finished, 24/24 tournaments, best 1.5 mean 1e-05, best ever individual 7 fitness 2.0\n"
      "promotion 1 pool walkers from walk#1: individual 78 rank 1 fitness 0.125\n"
      "worker w1 (w1.vm.1.ab): serving, 2 processes, 267 creatures evaluated\n"
      "something else\n");
  ASSERT_EQ(r.grounds.size(), 3u);
  EXPECT_EQ(r.grounds[0].label, "walk#0");
  EXPECT_EQ(*r.grounds[0].best, 0.5);
  EXPECT_FALSE(r.grounds[0].best_ever_individual.has_value());
  EXPECT_EQ(r.grounds[1].experiment_name, "x y");
  EXPECT_FALSE(r.grounds[1].best.has_value());
  EXPECT_EQ(r.grounds[1].done, 3);
  EXPECT_EQ(*r.grounds[2].mean, 1e-05);
  EXPECT_EQ(*r.grounds[2].best_ever_individual, 7);
  ASSERT_EQ(r.promotions.size(), 1u);
  EXPECT_EQ(r.promotions[0].individual, 78);
  EXPECT_EQ(r.promotions[0].rank, 1);
  ASSERT_EQ(r.workers.size(), 1u);
  EXPECT_EQ(r.workers[0].creatures, 267);
  EXPECT_EQ(r.unparsed, std::vector<std::string>{"something else"});
}

}  // namespace
}  // namespace mg::testing
