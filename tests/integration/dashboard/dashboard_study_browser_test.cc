// The dashboard page in headless Chromium (tests/support/chromium.h) at the
// vision study's scale: a Dashboard in this process on the study-scale
// database (study_db.h: 620 ground instances in 9 ground names, the Tier-2
// settings under way). The page draws one node per ground name and pool
// (not one per instance) and one chart per name, without console errors;
// clicking a setting opens its 115 replicas with the best one's curve;
// clicking another replica loads its curve (as many points as the store
// has); its best individual's link plays the replay (re-simulated by the
// replay library, as `morphogrid coordinator` wires it). Every wait is
// for the page's own markers. The render times the page records are
// printed; screenshots dashboard-study.png, dashboard-study-group.png and
// dashboard-study-replay.png are kept as test artifacts.
#include <httplib.h>

#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "coordinator/dashboard/dashboard.h"
#include "coordinator/store/store.h"
#include "replay/replay.h"
#include "tests/integration/dashboard/study_db.h"
#include "tests/support/chromium.h"
#include "tests/support/test_dir.h"

namespace mg::testing {
namespace {

using nlohmann::json;

std::size_t occurrences(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

std::unique_ptr<coordinator::Dashboard> start_dashboard(const std::string& db) {
  coordinator::DashboardSources sources;
  sources.db_path = db;
  sources.replay_json = [db](std::int64_t id) -> Result<std::string> {
    auto store = coordinator::Store::open(db, coordinator::Store::Mode::kReadOnly);
    if (!store.ok()) return store.status();
    return replay::replay_trajectory_json(**store, id, replay::ReplayOptions{});
  };
  auto d = coordinator::Dashboard::start("127.0.0.1", 0, std::move(sources));
  EXPECT_TRUE(d.ok()) << d.status().to_string();
  return d.ok() ? std::move(d).value() : nullptr;
}

// dashboard-study<what>.png; the slow form's (study_tournaments() != 4)
// are dashboard-study-t<N><what>.png.
std::string screenshot_path(const std::string& what) {
  const int t = study_tournaments();
  return artifact_path("dashboard-study" + (t == 4 ? std::string() : "-t" + std::to_string(t)) + what + ".png");
}

void expect_no_console_errors(Browser& browser, const std::string& when) {
  for (const std::string& m : console_errors(browser.console())) ADD_FAILURE() << "console error (" << when << "): " << m;
}

// Clicks the first element matching `selector` with a click event as a
// user's (it bubbles and can be cancelled, so a link's handler keeps the
// page from navigating).
void click(Browser& browser, const std::string& selector) {
  const json clicked = browser.eval("(function () { var e = document.querySelector(" + json(selector).dump() +
                                    "); if (!e) return false; e.dispatchEvent(new MouseEvent('click', "
                                    "{bubbles: true, cancelable: true, view: window})); return true; })()");
  ASSERT_EQ(clicked, true) << "nothing matches " << selector;
}

// The overview: 9 group nodes and 2 pools, 8 edges, one chart per name.
void expect_grouped_overview(const std::string& dom) {
  EXPECT_EQ(attr_values(dom, "data-errors"), std::vector<long>{0});
  EXPECT_EQ(attr_values(dom, "data-grounds"), std::vector<long>{620});
  EXPECT_EQ(attr_values(dom, "data-groups"), std::vector<long>{9});
  EXPECT_EQ(attr_values(dom, "data-pools"), std::vector<long>{2});
  EXPECT_EQ(attr_values(dom, "data-nodes"), std::vector<long>{11}) << "one node per ground name and pool";
  EXPECT_EQ(occurrences(dom, "class=\"mg-node"), 11u);
  EXPECT_EQ(occurrences(dom, "data-kind=\"group\""), 8u);
  EXPECT_EQ(occurrences(dom, "data-kind=\"ground\""), 1u) << "never-promotes has one instance";
  // walk, jump -> seeds; seeds -> 4 settings; never-promotes -> nobody -> follow-e.
  EXPECT_EQ(attr_values(dom, "data-edges"), std::vector<long>{8});
  EXPECT_NE(dom.find("×115"), std::string::npos);
  const std::vector<long> points = attr_values(dom, "data-curve-points");
  ASSERT_EQ(points.size(), 9u) << "one chart per ground name";
  for (std::size_t i = 0; i + 1 < points.size(); ++i) EXPECT_GT(points[i], 0) << "chart " << i;
  EXPECT_EQ(points.back(), 0) << "the failed setting never evaluated anything";
}

TEST(DashboardStudyBrowser, DrawsGroupsOpensOneAndShowsAReplicasCurveAndReplay) {
  MG_REQUIRE_BROWSER();
  const TestDir tmp("dashboard-study-browser");
  const std::string db = tmp.file("study.db");
  const StudyDb study = make_study_db(db, /*tier2_finished=*/100, study_tournaments());
  ASSERT_GT(study.experiment, 0);
  auto dashboard = start_dashboard(db);
  ASSERT_NE(dashboard, nullptr);
  const std::string url = "http://127.0.0.1:" + std::to_string(dashboard->port()) + "/";

  Browser browser;
  browser.open(url);
  const std::string dom = browser.dom_when("Number(document.body.dataset.drawn) >= 1");
  browser.screenshot(screenshot_path(""));
  expect_no_console_errors(browser, "overview");
  expect_grouped_overview(dom);
  std::cout << "first complete draw " << attr_values(dom, "data-first-draw-ms").at(0)
            << " ms after navigation; that refresh " << attr_values(dom, "data-draw-ms").at(0) << " ms\n";

  click(browser, "g.mg-node[data-name=\"follow-a-svd-sva\"]");
  const std::string group = browser.dom_when(
      "document.getElementById('mg-group').dataset.replicas === '115' && !!document.getElementById('mg-replica-chart')"
      " && Number(document.getElementById('mg-replica-chart').dataset.curvePoints) > 0");
  browser.screenshot(screenshot_path("-group"));
  expect_no_console_errors(browser, "group");
  EXPECT_EQ(occurrences(group, "class=\"mg-replica-row"), 115u);
  EXPECT_NE(group.find("data-group=\"follow-a-svd-sva\""), std::string::npos);
  EXPECT_EQ(browser.eval("new URLSearchParams(location.search).get('group')"), "follow-a-svd-sva");
  std::cout << "group of 115 replicas drawn " << attr_values(group, "data-open-ms").at(0) << " ms after the click\n";

  // Another replica: its curve has the store's points.
  httplib::Client client("127.0.0.1", dashboard->port());
  auto r = client.Get(("/api/group?experiment=" + std::to_string(study.experiment) + "&name=follow-a-svd-sva").c_str());
  ASSERT_TRUE(r && r->status == 200);
  const json replica = json::parse(r->body)["replicas"][17];
  const std::string id = std::to_string(replica["id"].get<std::int64_t>());
  auto store = coordinator::Store::open(db, coordinator::Store::Mode::kReadOnly);
  ASSERT_TRUE(store.ok());
  const std::size_t stored = (*store)->fitness_curve(replica["id"].get<std::int64_t>())->size();
  ASSERT_GT(stored, 0u);
  click(browser, "tr.mg-replica-row[data-ground=\"" + id + "\"]");
  browser.wait_until("document.getElementById('mg-replica-chart').dataset.ground === '" + id +
                     "' && document.getElementById('mg-replica-chart').dataset.curvePoints === '" +
                     std::to_string(stored) + "'");
  EXPECT_EQ(browser.eval("document.querySelector('tr.mg-selected').dataset.ground"), id);

  // Its best individual's replay plays.
  click(browser, "tr.mg-replica-row[data-ground=\"" + id + "\"] a.mg-individual");
  const std::string replay = browser.dom_when(
      "Number(document.body.dataset.replayFrameChanges) >= 2 || Number(document.body.dataset.errors) > 0");
  browser.screenshot(screenshot_path("-replay"));
  expect_no_console_errors(browser, "replay");
  EXPECT_EQ(attr_values(replay, "data-errors"), std::vector<long>{0});
  EXPECT_NE(replay.find("data-replay-state=\"playing\""), std::string::npos);
  EXPECT_NE(replay.find("data-individual=\"" + std::to_string(replica["best_individual"].get<std::int64_t>())),
            std::string::npos)
      << "the page stays as it was (the link does not navigate)";
  EXPECT_EQ(occurrences(replay, "class=\"mg-replica-row"), 115u);
}

}  // namespace
}  // namespace mg::testing
