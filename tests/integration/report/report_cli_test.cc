// `morphogrid report` end to end on a miniature vision study
// (report_study.toml, run once per test process with `morphogrid run
// --workers 0`): four Tier-2 settings (two paired, one unpaired, one whose
// runs fail because its pool stays empty) and a Tier-1 light baseline.
// After the run one replica of a paired setting is marked cancelled in the
// database, `morphogrid assess` evaluates every finished light run's final
// best on 3 held-out placements, one run's assessment is deleted again (so
// some comparisons use the assessment means and the others the final
// best), and two more are written with Store::write_assessment to exercise
// the choice among several. The tests check the table, that the
// JSON's statistics are the library's on the per-run values it lists, the
// pairs, Holm, the paired analysis, failed-run counts, the page, byte
// determinism and the errors.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "analysis/bootstrap.h"
#include "analysis/rank_tests.h"
#include "analysis/statistics.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "tests/integration/store/db_query.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/support/xml_check.h"

namespace mg::testing {
namespace {

namespace fs = std::filesystem;
using coordinator::AssessmentRow;
using coordinator::Store;
using Json = nlohmann::json;

constexpr double kInf = std::numeric_limits<double>::infinity();

// A copy of `base` on other placements: `placements` values around
// `centre`, with its own seed (the store stamps the time of writing).
AssessmentRow variant(const AssessmentRow& base, double centre, int placements, std::uint64_t seed) {
  AssessmentRow a = base;
  a.placements = placements;
  a.valid = placements;
  a.seed = seed;
  a.by_placement.clear();
  std::vector<double> f;
  for (int i = 0; i < placements; ++i) {
    f.push_back(centre * (0.6 + 0.1 * i));
    a.by_placement.push_back({i, seed + static_cast<std::uint64_t>(i), true, f.back(), "none"});
  }
  a.mean = *analysis::mean(f);
  a.sd = *analysis::sample_sd(f);
  const auto ci = *analysis::mean_confidence_interval(f, 0.95);
  a.ci_low = ci.lower;
  a.ci_high = ci.upper;
  return a;
}

// Beside `assess`'s rows, two more for the runs of follow-svd-sva: #0 gets
// one on fewer placements, later (never chosen), #1 one on as many, later
// (chosen).
void write_more_assessments(const std::string& db) {
  auto store = Store::open(db, Store::Mode::kReadWrite, Store::Sync::kNormal);
  ASSERT_TRUE(store.ok()) << store.status().message();
  auto grounds = (*store)->grounds(1);
  auto rows = (*store)->assessments(1);
  ASSERT_TRUE(grounds.ok() && rows.ok());
  const auto row_of_ground = [&](const std::string& label) -> const AssessmentRow* {
    for (const auto& g : *grounds) {
      if (g.label != label) continue;
      for (const auto& r : *rows) {
        if (r.ground_id == g.id) return &r;
      }
    }
    return nullptr;
  };
  const AssessmentRow* first = row_of_ground("follow-svd-sva#0");
  const AssessmentRow* second = row_of_ground("follow-svd-sva#1");
  ASSERT_TRUE(first != nullptr && second != nullptr) << "assess left out follow-svd-sva";
  ASSERT_TRUE((*store)->write_assessment(variant(*first, 99.0, 2, 8)).is_ok());
  ASSERT_TRUE((*store)->write_assessment(variant(*second, 0.5, 3, 9)).is_ok());
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

// The whitespace-separated cells of the first line that starts with "  <name> ".
std::vector<std::string> row_of(const std::string& text, const std::string& name) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("  " + name + " ", 0) != 0) continue;
    std::istringstream cells(line);
    std::vector<std::string> out;
    for (std::string c; cells >> c;) out.push_back(c);
    return out;
  }
  return {};
}

class ReportCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TestDir("report-study");
    db_ = new std::string(tmp_->file("study.db"));
    const std::string topology = source_dir() + "/tests/integration/report/report_study.toml";
    const CliResult r = run_cli({"run", topology, "--db", *db_, "--quiet", "--no-figures", "--workers", "0"});
    // follow-svaz fails by design, so the experiment ends failed (exit 1).
    run_ok_ = r.status == 1 &&
              query_int(*db_, "SELECT count(*) FROM grounds WHERE status = 'failed' AND name = 'follow-svaz'") == 2 &&
              query_int(*db_, "SELECT count(*) FROM grounds WHERE status = 'finished'") == 17;
    run_log_ = new std::string(r.err + r.out);
    if (!run_ok_) return;
    exec_sql(*db_, "UPDATE grounds SET status = 'cancelled' WHERE label = 'follow-sva-svaz#3'");
    // Every finished light run's final best, on 3 held-out placements.
    const CliResult a = run_cli({"assess", "--db", *db_, "--placements", "3", "--procs", "1"});
    *run_log_ += a.err + a.out;
    run_ok_ = a.status == 0 && count(a.out, "held-out mean") == 13;
    if (!run_ok_) return;
    // follow-svd#2 stays unassessed, so follow-svd's comparisons use the final best.
    exec_sql(*db_,
             "DELETE FROM assessment_placements WHERE assessment_id IN (SELECT a.id FROM assessments a JOIN grounds g "
             "ON g.id = a.ground_id WHERE g.label = 'follow-svd#2'); DELETE FROM assessments WHERE ground_id = "
             "(SELECT id FROM grounds WHERE label = 'follow-svd#2')");
    write_more_assessments(*db_);
    // Later than assess's row whatever the clock did (the store stamps the time of writing).
    exec_sql(*db_, "UPDATE assessments SET assessed_at = '2099-01-01T00:00:00.000Z' WHERE seed IN (8, 9)");
  }
  static void TearDownTestSuite() {
    delete db_;
    delete run_log_;
    delete tmp_;
  }
  void SetUp() override { ASSERT_TRUE(run_ok_) << "morphogrid run did not end as planned:\n" << *run_log_; }

  static Json report_json(std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"report", "--db", *db_, "--json", "--resamples", "2000"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return Json::parse(r.out);
  }

  static TestDir* tmp_;
  static std::string* db_;
  static std::string* run_log_;
  static bool run_ok_;
};
TestDir* ReportCli::tmp_ = nullptr;
std::string* ReportCli::db_ = nullptr;
std::string* ReportCli::run_log_ = nullptr;
bool ReportCli::run_ok_ = false;

TEST_F(ReportCli, TableNamesEveryGroupWithItsCounts) {
  const CliResult r = run_cli({"report", "--db", *db_, "--resamples", "2000"});
  ASSERT_EQ(r.status, 0) << r.err;
  // group kind tier vision paired runs finished failed unfinished assessed
  const std::map<std::string, std::vector<std::string>> expected = {
      {"follow-svd-sva", {"setting", "2", "sva,svd", "yes", "4", "4", "0", "0", "4"}},
      {"follow-sva-svaz", {"setting", "2", "sva,svaz", "yes", "4", "3", "1", "0", "3"}},
      {"follow-svd", {"setting", "2", "svd", "no", "3", "3", "0", "0", "2"}},
      {"follow-svaz", {"setting", "2", "svaz", "no", "2", "0", "2", "0", "0"}},
      {"light-direct", {"baseline", "1", "none", "-", "3", "3", "0", "0", "3"}},
  };
  for (const auto& [name, cells] : expected) {
    std::vector<std::string> row = row_of(r.out, name);
    ASSERT_FALSE(row.empty()) << name << " missing:\n" << r.out;
    row.erase(row.begin());
    EXPECT_EQ(row, cells) << name;
  }
  EXPECT_TRUE(row_of(r.out, "walk").empty()) << "a walking ground is not a group";
  EXPECT_TRUE(row_of(r.out, "never-promotes").empty());
  EXPECT_NE(r.out.find("settings compared: 6 comparisons"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("settings against baselines: 4 comparisons"), std::string::npos);
  std::istringstream in(r.out);
  for (std::string line; std::getline(in, line);) EXPECT_LE(line.size(), 100u) << line;
}

// A run's value of a measure from the JSON's per-run entries (the rule
// docs/cli.md states): empty for a loss or an unfinished run.
std::optional<double> value_of(const Json& run, const std::string& measure) {
  if (run["state"] != "finished") return std::nullopt;
  const Json& v = measure == "assessment_mean" ? (run["assessment"].is_null() ? Json() : run["assessment"]["mean"])
                                               : run[measure];
  if (v.is_null()) return std::nullopt;
  return v.get<double>();
}

const Json& group_named(const Json& report, const std::string& name) {
  for (const Json& g : report["groups"]) {
    if (g["name"] == name) return g;
  }
  throw std::runtime_error("no group " + name);
}

void expect_interval(const Json& j, const Result<analysis::BootstrapInterval>& b, const std::string& what) {
  ASSERT_TRUE(b.ok()) << what;
  EXPECT_EQ(j["estimate"].get<double>(), b->estimate) << what;
  EXPECT_EQ(j["lower"].get<double>(), b->lower) << what;
  EXPECT_EQ(j["upper"].get<double>(), b->upper) << what;
}

void check_comparison(const Json& report, const Json& c) {
  const std::string what = c["a"].get<std::string>() + " vs " + c["b"].get<std::string>();
  const std::string measure = c["measure"];
  // The samples are the per-run values, losses as -inf.
  std::vector<double> xs[2];
  int losses[2] = {0, 0};
  for (int side = 0; side < 2; ++side) {
    for (const Json& run : group_named(report, c[side == 0 ? "a" : "b"])["runs"]) {
      if (run["state"] == "waiting" || run["state"] == "running") continue;
      if (auto v = value_of(run, measure)) {
        xs[side].push_back(*v);
      } else {
        ++losses[side];
      }
    }
    const Json& sample = c[side == 0 ? "x" : "y"];
    EXPECT_EQ(sample["values"].get<std::vector<double>>(), xs[side]) << what;
    EXPECT_EQ(sample["losses"].get<int>(), losses[side]) << what;
  }
  std::vector<double> x = xs[0], y = xs[1];
  x.insert(x.end(), losses[0], -kInf);
  y.insert(y.end(), losses[1], -kInf);
  const auto u = analysis::mann_whitney_u(x, y);
  ASSERT_TRUE(u.ok());
  EXPECT_EQ(c["mann_whitney"]["u1"].get<double>(), u->u1) << what;
  EXPECT_EQ(c["mann_whitney"]["p"].get<double>(), u->p_value) << what;
  EXPECT_EQ(c["mann_whitney"]["method"], std::string(analysis::p_value_method_name(u->method))) << what;
  EXPECT_EQ(c["a12"]["value"].get<double>(), *analysis::vargha_delaney_a12(x, y)) << what;
  EXPECT_EQ(c["a12"]["magnitude"],
            std::string(analysis::effect_magnitude_name(*analysis::a12_magnitude(*analysis::vargha_delaney_a12(x, y)))));
  analysis::BootstrapOptions b;
  b.resamples = 2000;
  b.seed = report["options"]["seed"].get<std::uint64_t>();
  expect_interval(c["a12"]["interval"], analysis::bootstrap_a12(x, y, b), what + " A12");
  if (xs[0].size() >= 2 && xs[1].size() >= 2) {
    expect_interval(c["mean_difference"], analysis::bootstrap_mean_difference(xs[0], xs[1], b), what + " means");
  } else {
    EXPECT_TRUE(c["mean_difference"].is_null()) << what;
  }
}

TEST_F(ReportCli, JsonStatisticsAreTheLibrarysOnTheListedRunValues) {
  const Json j = report_json();
  ASSERT_EQ(j["experiment"]["seed"], j["options"]["seed"]) << "the bootstrap seed defaults to the experiment's";
  for (const Json& c : j["setting_comparisons"]) check_comparison(j, c);
  for (const Json& c : j["baseline_comparisons"]) check_comparison(j, c);
  // Group summaries: describe() over the finished runs' values.
  for (const Json& g : j["groups"]) {
    for (const std::string measure : {"final_best", "final_mean", "assessment_mean"}) {
      std::vector<double> v;
      for (const Json& run : g["runs"]) {
        if (auto x = value_of(run, measure)) v.push_back(*x);
      }
      const Json& s = g[measure == "assessment_mean" ? "assessment" : measure];
      if (v.empty()) {
        EXPECT_TRUE(s.is_null());
        continue;
      }
      const auto d = analysis::describe(v, 0.95);
      ASSERT_TRUE(d.ok());
      EXPECT_EQ(s["n"].get<std::size_t>(), d->n);
      EXPECT_EQ(s["mean"].get<double>(), d->mean) << g["name"] << " " << measure;
      EXPECT_EQ(s["median"].get<double>(), d->median);
      if (d->mean_ci) {
        EXPECT_EQ(s["ci"]["upper"].get<double>(), d->mean_ci->upper);
      }
    }
  }
}

TEST_F(ReportCli, EveryPairOfSettingsIsComparedAndHolmAdjustsAcrossThem) {
  const Json j = report_json();
  ASSERT_EQ(j["setting_comparisons"].size(), 6u);  // four settings
  ASSERT_EQ(j["baseline_comparisons"].size(), 4u);  // four settings x one baseline
  for (const char* family : {"setting_comparisons", "baseline_comparisons"}) {
    std::vector<double> p, holm;
    for (const Json& c : j[family]) {
      p.push_back(c["mann_whitney"]["p"]);
      holm.push_back(c["mann_whitney"]["p_holm"]);
    }
    EXPECT_EQ(holm, *analysis::holm_adjust(p)) << family;
  }
  // Measures: assessment means only where every finished run of both is assessed.
  std::map<std::string, std::string> measure;
  for (const Json& c : j["setting_comparisons"]) measure[c["a"].get<std::string>() + "|" + c["b"].get<std::string>()] = c["measure"];
  EXPECT_EQ(measure["follow-svd-sva|follow-sva-svaz"], "assessment_mean");
  EXPECT_EQ(measure["follow-svd-sva|follow-svd"], "final_best");
  EXPECT_EQ(measure["follow-svd-sva|follow-svaz"], "final_best");
}

TEST_F(ReportCli, PairedAnalysisAppearsExactlyForThePairedPair) {
  const Json j = report_json();
  int paired = 0;
  for (const Json& c : j["setting_comparisons"]) {
    const bool expect = c["a"] == "follow-svd-sva" && c["b"] == "follow-sva-svaz";
    ASSERT_EQ(!c["paired"].is_null(), expect) << c["a"] << " vs " << c["b"];
    if (!expect) continue;
    ++paired;
    const Json& p = c["paired"];
    EXPECT_EQ(p["dropped"], 1);  // follow-sva-svaz#3 was cancelled
    EXPECT_EQ(p["replicas"].get<std::vector<int>>(), (std::vector<int>{0, 1, 2}));
    const auto x = p["x"].get<std::vector<double>>();
    const auto y = p["y"].get<std::vector<double>>();
    const auto w = analysis::wilcoxon_signed_rank(x, y);
    ASSERT_TRUE(w.ok());
    EXPECT_EQ(p["wilcoxon"]["p"].get<double>(), w->p_value);
    EXPECT_EQ(p["wilcoxon"]["w_plus"].get<double>(), w->w_plus);
    EXPECT_EQ(p["rank_biserial"].get<double>(), w->rank_biserial);
    EXPECT_EQ(p["wilcoxon"]["p_holm"].get<double>(), w->p_value);  // a family of one
    analysis::BootstrapOptions b;
    b.resamples = 2000;
    b.seed = j["options"]["seed"].get<std::uint64_t>();
    expect_interval(p["mean_difference"], analysis::bootstrap_paired_mean_difference(x, y, b), "paired");
    // And the unpaired analysis of the same pair is there too.
    EXPECT_FALSE(c["mann_whitney"].is_null());
  }
  EXPECT_EQ(paired, 1);
}

TEST_F(ReportCli, FailedRunsAreCountedAsLosses) {
  const Json j = report_json();
  EXPECT_EQ(group_named(j, "follow-svaz")["counts"]["failed"], 2);
  EXPECT_EQ(group_named(j, "follow-sva-svaz")["counts"]["failed"], 1);
  for (const Json& c : j["setting_comparisons"]) {
    if (c["b"] == "follow-svaz") {
      EXPECT_EQ(c["y"]["losses"], 2);
      EXPECT_EQ(c["y"]["values"].size(), 0u);
      // Every real run beats a failed one; two failed runs tie.
      const double va = static_cast<double>(c["x"]["values"].size());
      const double la = c["x"]["losses"].get<double>();
      EXPECT_EQ(c["a12"]["value"].get<double>(), (va * 2.0 + la * 2.0 * 0.5) / ((va + la) * 2.0)) << c["a"];
    }
    if (c["a"] == "follow-sva-svaz" || c["b"] == "follow-sva-svaz") {
      EXPECT_EQ(c[c["a"] == "follow-sva-svaz" ? "x" : "y"]["losses"], 1);
    }
  }
}

TEST_F(ReportCli, AssessmentOfARunIsTheOneWithMostPlacementsThenTheLatest) {
  const Json j = report_json();
  const Json& runs = group_named(j, "follow-svd-sva")["runs"];
  EXPECT_EQ(runs[0]["assessment"]["placements"], 3);
  EXPECT_NE(runs[0]["assessment"]["seed"], 8);
  EXPECT_EQ(runs[0]["assessment"]["candidates"], 2);
  EXPECT_EQ(runs[1]["assessment"]["seed"], 9);
  EXPECT_EQ(runs[1]["assessment"]["assessed_at"].get<std::string>(), "2099-01-01T00:00:00.000Z");
  EXPECT_TRUE(group_named(j, "follow-svd")["runs"][2]["assessment"].is_null());
}

TEST_F(ReportCli, HtmlPageIsWellFormedWithBothFigures) {
  const std::string page = tmp_->file("report.html");
  const CliResult r = run_cli({"report", "--db", *db_, "--html", page, "--resamples", "2000"});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string html = read_file(page);
  const std::string doctype = "<!DOCTYPE html>\n";
  ASSERT_EQ(html.rfind(doctype, 0), 0u);
  EXPECT_EQ(xml_wellformedness_error(html.substr(doctype.size())), "");
  EXPECT_EQ(count(html, "http://"), count(html, "http://www.w3.org/"));  // namespaces only: nothing is fetched
  EXPECT_EQ(count(html, "https://"), 0);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  // The fitness figure of `plot --by vision`: one panel per vision setting with runs.
  EXPECT_NE(html.find("id=\"fitness-figure\""), std::string::npos);
  EXPECT_EQ(count(html, "<g class=\"panel\""), 4);
  EXPECT_NE(html.find("<title>signed distance + alpha \u00b7 4 runs</title>"), std::string::npos);
  // Byte for byte the figure `plot --by vision` writes (less its XML declaration).
  const std::string svg_file = tmp_->file("fitness.svg");
  ASSERT_EQ(run_cli({"plot", "--db", *db_, "--by", "vision", "--out", svg_file}).status, 0);
  const std::string svg = read_file(svg_file);
  ASSERT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(html.find(svg.substr(svg.find("?>") + 2)), std::string::npos);
  // The assessment figure: a column per group.
  EXPECT_NE(html.find("id=\"assessment-plot\""), std::string::npos);
  EXPECT_EQ(count(html, "<g class=\"assessment-column\">"), 5);
  EXPECT_NE(html.find("<title>follow-svd \u00b7 2 runs</title>"), std::string::npos);
  for (const char* name : {"follow-svd-sva", "follow-sva-svaz", "follow-svaz", "light-direct"}) {
    EXPECT_NE(html.find(std::string("<td>") + name + "</td>"), std::string::npos) << name;
  }
}

TEST_F(ReportCli, SameDatabaseAndOptionsGiveTheSameBytes) {
  const std::string a = tmp_->file("a.html"), b = tmp_->file("b.html");
  const std::string db_before = read_file(*db_);
  ASSERT_FALSE(db_before.empty());
  const CliResult t1 = run_cli({"report", "--db", *db_, "--resamples", "2000", "--html", a});
  const CliResult t2 = run_cli({"report", "--db", *db_, "--resamples", "2000", "--html", b});
  ASSERT_EQ(t1.status, 0) << t1.err;
  EXPECT_EQ(t1.out.substr(0, t1.out.rfind("page ")), t2.out.substr(0, t2.out.rfind("page ")));
  EXPECT_EQ(read_file(a), read_file(b));
  const CliResult j1 = run_cli({"report", "--db", *db_, "--json", "--seed", "5", "--level", "0.9"});
  const CliResult j2 = run_cli({"report", "--db", *db_, "--json", "--seed", "5", "--level", "0.9"});
  ASSERT_EQ(j1.status, 0) << j1.err;
  EXPECT_EQ(j1.out, j2.out);
  const Json j = Json::parse(j1.out);
  EXPECT_EQ(j["options"]["seed"], 5);
  EXPECT_EQ(j["options"]["level"], 0.9);
  EXPECT_EQ(j["options"]["resamples"], 10000);
  EXPECT_EQ(read_file(*db_), db_before) << "report changed the database";
}

TEST_F(ReportCli, BadInputExitsTwoNamingTheProblem) {
  const auto expect_bad = [](const std::vector<std::string>& args, const std::string& says) {
    const CliResult r = run_cli(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  };
  expect_bad({"report", "--db", *db_, "--experiment", "9"}, "--experiment 9: no such experiment");
  expect_bad({"report", "--db", *db_, "--level", "1.5"}, "--level");
  expect_bad({"report", "--db", *db_, "--resamples", "0"}, "--resamples");
  expect_bad({"report", "--db", *db_, "--seed", "x1"}, "--seed");
  expect_bad({"report", "--db", *db_, "--seed", "99999999999999999999"}, "--seed");
  expect_bad({"report", "--db", tmp_->file("missing.db")}, "no such database file");
  expect_bad({"report", "--db", *db_, "--groups", "follow-svaz,walk"},
             "--groups: no light-following ground named \"walk\"");
  const CliResult one = run_cli({"report", "--db", *db_, "--json", "--resamples", "100", "--groups", "follow-svaz"});
  ASSERT_EQ(one.status, 0) << one.err;
  ASSERT_EQ(Json::parse(one.out)["groups"].size(), 1u);
  EXPECT_EQ(Json::parse(one.out)["groups"][0]["name"], "follow-svaz");
  // A second experiment, without light grounds, in a copy.
  const std::string copy = tmp_->file("two.db");
  fs::copy_file(*db_, copy, fs::copy_options::overwrite_existing);
  {
    auto store = Store::open(copy, Store::Mode::kReadWrite, Store::Sync::kNormal);
    ASSERT_TRUE(store.ok()) << store.status().message();
    auto topology = coordinator::parse_topology(
        "[experiment]\nname = \"walk-only\"\nseed = 1\n\n[[grounds]]\nname = \"walk\"\ntier = 1\ntask = \"walk\"\n"
        "population = 4\ntournaments = 0\neval_seconds = 0.5\n",
        "walk-only.toml");
    ASSERT_TRUE(topology.ok()) << topology.status().message();
    ASSERT_TRUE((*store)->create_experiment(*topology).ok());
  }
  expect_bad({"report", "--db", copy}, "choose one with --experiment");
  expect_bad({"report", "--db", copy, "--experiment", "2"}, "no light-following grounds");
  EXPECT_EQ(run_cli({"report", "--db", copy, "--experiment", "1", "--resamples", "100"}).status, 0);
}

}  // namespace
}  // namespace mg::testing
