// The dashboard's grouped view at the vision study's scale (study_db.h:
// 620 ground instances in 9 ground names, stopped while the Tier-2
// settings run): /api/groups counts each name's replicas by state as the
// database does and stays small; /api/group lists a group's replicas as
// /api/status has them; /api/group-curve is the median and range of the
// replicas' stored curves; errors for bad names. The payload sizes and
// times are printed (and kept as test properties) for docs/dashboard.md.
#include <httplib.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "coordinator/dashboard/dashboard.h"
#include "coordinator/store/store.h"
#include "tests/integration/dashboard/study_db.h"
#include "tests/integration/store/db_query.h"
#include "tests/support/test_dir.h"

namespace mg::testing {
namespace {

using nlohmann::json;

// The study's ground names, in the topology's order, with their replicas.
const std::vector<std::pair<std::string, int>> kGroups = {
    {"walk", 21},          {"jump", 20},   {"follow-a-svd-sva", 115}, {"follow-b-sva-svaz", 115},
    {"follow-c-svd-svaz", 115}, {"follow-d-svd-sva-svaz", 115}, {"direct", 115}, {"never-promotes", 1},
    {"follow-e-svaz", 3}};

class DashboardStudy : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TestDir("dashboard-study");
    const auto start = std::chrono::steady_clock::now();
    study_ = make_study_db(db(), /*tier2_finished=*/100, study_tournaments());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "study-scale database: " << study_.instances << " instances, " << study_.tier2_finished
              << " Tier-2 finished, made in " << seconds << " s\n";
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string db() { return dir_->file("study.db"); }

  void SetUp() override {
    ASSERT_GT(study_.experiment, 0) << "the study-scale database was not made";
    coordinator::DashboardSources sources;
    sources.db_path = db();
    auto d = coordinator::Dashboard::start("127.0.0.1", 0, std::move(sources));
    ASSERT_TRUE(d.ok()) << d.status().to_string();
    dashboard_ = std::move(d).value();
    client_ = std::make_unique<httplib::Client>("127.0.0.1", dashboard_->port());
  }

  // GET `path`, expecting 200 and JSON; `bytes` gets the body's size.
  json get(const std::string& path, std::size_t* bytes = nullptr) {
    auto r = client_->Get(path.c_str());
    EXPECT_TRUE(r) << path;
    if (!r) return json();
    EXPECT_EQ(r->status, 200) << path << ": " << r->body.substr(0, 300);
    if (bytes) *bytes = r->body.size();
    return json::parse(r->body, nullptr, false);
  }

  std::string group_query(const std::string& what, const std::string& name) const {
    return "/api/" + what + "?experiment=" + std::to_string(study_.experiment) + "&name=" + name;
  }

  static TestDir* dir_;
  static StudyDb study_;
  std::unique_ptr<coordinator::Dashboard> dashboard_;
  std::unique_ptr<httplib::Client> client_;
};

TestDir* DashboardStudy::dir_ = nullptr;
StudyDb DashboardStudy::study_;

TEST_F(DashboardStudy, GroupsCountEachNamesReplicasByStateAsTheDatabaseDoes) {
  const json doc = get("/api/groups");
  ASSERT_EQ(doc["experiments"].size(), 1u) << doc.dump().substr(0, 500);
  const json& e = doc["experiments"][0];
  EXPECT_EQ(e["status"], "running");
  EXPECT_EQ(e["grounds"], study_.instances);
  EXPECT_EQ(study_.instances, 620);
  ASSERT_EQ(e["groups"].size(), kGroups.size());
  int mixed = 0;
  for (std::size_t i = 0; i < kGroups.size(); ++i) {
    const json& g = e["groups"][i];
    const std::string& name = kGroups[i].first;
    ASSERT_EQ(g["name"], name);
    EXPECT_EQ(g["instances"], kGroups[i].second) << name;
    EXPECT_EQ(g["instances"], count_grounds(db(), study_.experiment, name, "")) << name;
    int states = 0;
    for (const char* state : {"waiting", "running", "finished", "failed", "cancelled"}) {
      EXPECT_EQ(g["states"][state], count_grounds(db(), study_.experiment, name, state)) << name << " " << state;
      states += g["states"][state].get<int>() > 0 ? 1 : 0;
    }
    if (states > 1) ++mixed;
    const std::string where = " FROM grounds WHERE experiment_id = " + std::to_string(study_.experiment) +
                              " AND name = '" + name + "'";
    EXPECT_EQ(g["tournaments_done"], query_int(db(), "SELECT sum(tournaments_done)" + where)) << name;
    EXPECT_EQ(g["tournaments_total"], query_int(db(), "SELECT sum(tournaments)" + where)) << name;
    EXPECT_EQ(g["evaluations"], query_int(db(), "SELECT sum(evaluations)" + where)) << name;
    // A group of one carries its ground; larger ones do not.
    EXPECT_EQ(g["ground"].is_object(), kGroups[i].second == 1) << name;
  }
  EXPECT_GE(mixed, 1) << "stopped mid-run, some setting has replicas both finished and running";
  EXPECT_EQ(e["groups"][8]["states"]["failed"], 3) << "the empty pool's setting fails";
  EXPECT_EQ(e["groups"][0]["promotions"], 21) << "each walk run promotes its best";
  EXPECT_EQ(e["groups"][2]["seeded"], e["groups"][2]["instances"]);
  ASSERT_EQ(e["pools"].size(), 2u);
  EXPECT_EQ(e["pools"][0]["members"].size(), 41u);
}

TEST_F(DashboardStudy, ExpandingAGroupListsItsReplicasWithTheirBestAndMedian) {
  const std::string name = "follow-a-svd-sva";
  const json doc = get(group_query("group", name));
  ASSERT_TRUE(doc.is_object());
  EXPECT_EQ(doc["name"], name);
  const json& replicas = doc["replicas"];
  ASSERT_EQ(replicas.size(), 115u);
  auto store = coordinator::Store::open(db(), coordinator::Store::Mode::kReadOnly);
  ASSERT_TRUE(store.ok()) << store.status().message();
  std::vector<double> bests;
  for (std::size_t r = 0; r < replicas.size(); ++r) {
    const json& g = replicas[r];
    EXPECT_EQ(g["label"], name + "#" + std::to_string(r));
    EXPECT_EQ(g["name"], name);
    const std::int64_t id = g["id"].get<std::int64_t>();
    EXPECT_EQ(query_int(db(), "SELECT count(*) FROM grounds WHERE id = " + std::to_string(id) + " AND status = '" +
                                  g["state"].get<std::string>() + "'"),
              1)
        << g.dump();
    if (g["best"].is_number()) bests.push_back(g["best"].get<double>());
    ASSERT_TRUE(g["best_individual"].is_number_integer()) << g.dump();
    auto ref = (*store)->individual_by_id(g["best_individual"].get<std::int64_t>());
    ASSERT_TRUE(ref.ok()) << ref.status().message();
    EXPECT_EQ(ref->ground_id, id);
  }
  ASSERT_FALSE(bests.empty());
  std::sort(bests.begin(), bests.end());
  const json& group = doc["group"];
  EXPECT_EQ(group["with_best"], bests.size());
  EXPECT_DOUBLE_EQ(group["best"].get<double>(), bests.back());
  const std::size_t n = bests.size();
  const double median = n % 2 ? bests[n / 2] : (bests[n / 2 - 1] + bests[n / 2]) / 2.0;
  EXPECT_DOUBLE_EQ(group["median"].get<double>(), median);
  // The same summary as in /api/groups.
  const json all = get("/api/groups");
  EXPECT_EQ(all["experiments"][0]["groups"][2], group);
}

// The median of a sorted, non-empty list.
double sorted_median(const std::vector<double>& v) {
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2.0;
}

TEST_F(DashboardStudy, GroupCurveIsTheMedianAndRangeOfTheReplicasStoredCurves) {
  const std::string name = "follow-b-sva-svaz";
  const json replicas = get(group_query("group", name))["replicas"];
  ASSERT_EQ(replicas.size(), 115u);
  auto store = coordinator::Store::open(db(), coordinator::Store::Mode::kReadOnly);
  ASSERT_TRUE(store.ok());
  // tournaments -> the replicas' best at that point, from the store.
  std::map<std::int64_t, std::vector<double>> best_at;
  std::map<std::int64_t, int> replicas_at;
  for (const json& g : replicas) {
    auto curve = (*store)->fitness_curve(g["id"].get<std::int64_t>());
    ASSERT_TRUE(curve.ok());
    for (const coordinator::CurvePoint& p : *curve) {
      ++replicas_at[p.tournaments];
      if (p.best) best_at[p.tournaments].push_back(*p.best);
    }
  }
  const json curve = get(group_query("group-curve", name));
  EXPECT_EQ(curve["instances"], 115);
  EXPECT_EQ(curve["tournaments_total"], study_tournaments());
  ASSERT_EQ(curve["points"].size(), replicas_at.size());
  for (const json& p : curve["points"]) {
    const std::int64_t t = p["tournaments"].get<std::int64_t>();
    EXPECT_EQ(p["replicas"], replicas_at[t]) << t;
    std::vector<double>& b = best_at[t];
    std::sort(b.begin(), b.end());
    ASSERT_EQ(p["valid"], b.size()) << t;
    if (b.empty()) continue;
    EXPECT_DOUBLE_EQ(p["best_min"].get<double>(), b.front()) << t;
    EXPECT_DOUBLE_EQ(p["best_max"].get<double>(), b.back()) << t;
    EXPECT_DOUBLE_EQ(p["best_median"].get<double>(), sorted_median(b)) << t;
  }
  // A replica's own curve is there too, as for any ground.
  const std::int64_t id = replicas[17]["id"].get<std::int64_t>();
  const json one = get("/api/curve?ground=" + std::to_string(id));
  EXPECT_EQ(one["label"], name + "#17");
  EXPECT_EQ(one["points"].size(), (*store)->fitness_curve(id)->size());
}

TEST_F(DashboardStudy, BadGroupQueriesAreJsonErrors) {
  struct Case {
    std::string path;
    int status;
    std::string needle;
  };
  const std::string e = std::to_string(study_.experiment);
  for (const Case& c : std::vector<Case>{
           {"/api/group?name=walk", 400, "experiment"},
           {"/api/group?experiment=" + e, 400, "name"},
           {"/api/group?experiment=" + e + "&name=", 400, "ground name"},
           {"/api/group?experiment=" + e + "&name=walk%231", 400, "walk#1"},
           {"/api/group?experiment=" + e + "&name=" + std::string(65, 'a'), 400, "64"},
           {"/api/group?experiment=" + e + "&name=walk&name=jump", 400, "more than once"},
           {"/api/group?experiment=" + e + "&name=no-such-ground", 404, "no-such-ground"},
           {"/api/group-curve?experiment=" + e + "&name=no-such-ground", 404, "no-such-ground"},
           {"/api/group?experiment=999&name=walk", 404, "999"},
           {"/api/groups?experiment=999", 404, "999"},
           {"/api/groups?experiment=x", 400, "x"}}) {
    auto r = client_->Get(c.path.c_str());
    ASSERT_TRUE(r) << c.path;
    EXPECT_EQ(r->status, c.status) << c.path << ": " << r->body;
    const json j = json::parse(r->body, nullptr, false);
    ASSERT_TRUE(j.is_object() && j.contains("error")) << c.path << ": " << r->body;
    EXPECT_NE(j["error"].get<std::string>().find(c.needle), std::string::npos) << c.path << ": " << r->body;
  }
}

// Median of 5 timed GETs of `path`, in ms.
double median_ms(httplib::Client& client, const std::string& path) {
  std::vector<double> ms;
  for (int i = 0; i < 5; ++i) {
    const auto start = std::chrono::steady_clock::now();
    auto r = client.Get(path.c_str());
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    EXPECT_TRUE(r && r->status == 200) << path;
  }
  std::sort(ms.begin(), ms.end());
  return ms[2];
}

TEST_F(DashboardStudy, WhatThePageReadsStaysSmallAtStudyScale) {
  std::size_t status = 0, groups = 0, group = 0, curve = 0;
  get("/api/status", &status);
  get("/api/groups", &groups);
  get(group_query("group", "direct"), &group);
  get(group_query("group-curve", "direct"), &curve);
  for (const auto& [what, bytes, path] :
       std::vector<std::tuple<std::string, std::size_t, std::string>>{
           {"status", status, "/api/status"},
           {"groups", groups, "/api/groups"},
           {"group", group, group_query("group", "direct")},
           {"group_curve", curve, group_query("group-curve", "direct")}}) {
    const double ms = median_ms(*client_, path);
    std::cout << path << ": " << bytes << " bytes, " << ms << " ms (median of 5)\n";
    RecordProperty(what + "_bytes", static_cast<int>(bytes));
  }
  // What the page polls every 2 s grows with the 9 names, not the 620
  // instances: a few hundred bytes a group (the pools' 41 members included).
  EXPECT_LT(groups, 24u * 1024u);
  EXPECT_LT(groups * 10, status) << "the grouped document is a small part of the full status";
  // One open group of 115 replicas.
  EXPECT_LT(group, 80u * 1024u);
}

}  // namespace
}  // namespace mg::testing
