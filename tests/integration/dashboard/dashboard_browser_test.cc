// The dashboard page in headless Chromium (WebDriver, tests/support/chromium.h)
// against a real `morphogrid coordinator --http 127.0.0.1:0 --serve` with
// one `morphogrid worker` on the loopback DDS configuration (domain 171):
// once the two-tier experiment has finished, the page loads without
// console errors, draws one graph node per ground name and pool and a
// curve with points for each name; then the page opened with ?replay=ID plays that
// individual's replay (its frame advances). Every check waits for the
// page's own markers (data-drawn, data-replay-frame-changes), never for a
// time. Screenshots dashboard.png (the finished experiment) and
// dashboard-replay.png are kept as test artifacts.
#include <httplib.h>
#include <signal.h>

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/runtime/child_process.h"
#include "tests/support/chromium.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

using nlohmann::json;

constexpr int kDomain = 171;

// tests/data/two_tier.toml: two Tier-1 walking replicas promote into a
// pool; a Tier-2 light ground starts from it.
std::string topology_text() {
  return fill_test_data("two_tier.toml",
                        {{"name", "dashboard-test"},
                         {"seed", "77"},
                         {"walk", "replicas = 2\npopulation = 12\ntournaments = 24\nround_size = 2\neval_seconds = 2.0\n"
                                  "source = \"random\""},
                         {"more_grounds", ""},
                         {"vision", "\"svd\", \"sva\""},
                         {"follow", "population = 12\ntournaments = 24\nround_size = 2\neval_seconds = 2.0"},
                         {"light", "start_distance = 5.0, sensing_radius = 10.0"}});
}

// How long the experiment may take: a fault (a lost worker, a hung
// coordinator) reaches this, a loaded machine does not.
constexpr double kExperimentDeadlineS = 420.0;

// /api/status once the (only) experiment has ended; its "status" says how.
json status_when_ended(httplib::Client& client) {
  json status;
  wait_for(
      [&] {
        auto r = client.Get("/api/status");
        if (!r || r->status != 200) return false;
        status = json::parse(r->body, nullptr, false);
        if (status.is_discarded() || status["experiments"].empty()) return false;
        const std::string state = status["experiments"][0].value("status", "");
        return state != "waiting" && state != "running";
      },
      kExperimentDeadlineS);
  return status;
}

std::string errors_of(const std::string& dom) {
  const std::size_t at = dom.find("id=\"mg-errors\"");
  if (at == std::string::npos) return "(no #mg-errors)";
  const std::size_t open = dom.find('>', at);
  const std::size_t close = dom.find("</pre>", open);
  return dom.substr(open + 1, close - open - 1);
}

// The page drawn for the finished experiment `e`: graph, curves, pools.
// The graph has a node per ground name (the two walking replicas are one
// group, the Tier-2 ground a box of its own) and per pool.
void expect_finished_dashboard(const std::string& dom, const json& e, std::int64_t replay_id) {
  EXPECT_EQ(attr_values(dom, "data-ready"), std::vector<long>{1}) << dom;
  EXPECT_EQ(attr_values(dom, "data-errors"), std::vector<long>{0}) << errors_of(dom);
  EXPECT_NE(dom.find("class=\"mg-badge mg-state-finished\">finished<"), std::string::npos)
      << "the page shows the experiment finished";
  EXPECT_EQ(attr_values(dom, "data-grounds"), std::vector<long>{static_cast<long>(e["grounds"].size())});
  EXPECT_EQ(attr_values(dom, "data-groups"), std::vector<long>{2});
  EXPECT_EQ(attr_values(dom, "data-pools"), std::vector<long>{1});
  EXPECT_EQ(attr_values(dom, "data-nodes"), std::vector<long>{2 + static_cast<long>(e["pools"].size())});
  EXPECT_NE(dom.find("data-kind=\"group\" data-state=\"finished\" data-name=\"walk\" data-instances=\"2\""),
            std::string::npos);
  // walk group -> pool, pool -> Tier-2 ground.
  EXPECT_EQ(attr_values(dom, "data-edges"), std::vector<long>{2});
  const std::vector<long> points = attr_values(dom, "data-curve-points");
  ASSERT_EQ(points.size(), 2u) << "one chart per ground name";
  EXPECT_GT(points[0], 1) << "the walking group has finished, so its summary curve has points";
  EXPECT_GT(points[1], 1) << "the Tier-2 ground's own curve";
  EXPECT_NE(dom.find("data-individual=\"" + std::to_string(replay_id) + "\""), std::string::npos)
      << "the promoted individual is listed for replay";
}

TEST(DashboardBrowser, GraphCurvesAndReplayOfAFinishedExperiment) {
  MG_REQUIRE_BROWSER();
  const TestDir tmp("dashboard");
  const std::string& dir = tmp.path();
  const std::string topology = dir + "/dashboard.toml";
  std::ofstream(topology) << topology_text();

  Child worker({"worker", "--domain", std::to_string(kDomain), "--name", "w1", "--procs", "1"}, dir, "worker");
  Child coordinator({"coordinator", "--db", dir + "/run.db", topology, "--domain", std::to_string(kDomain),
                     "--sync", "normal", "--serve", "--http", "127.0.0.1:0"},
                    dir, "coordinator");
  const std::string url = dashboard_url(coordinator);
  ASSERT_FALSE(url.empty()) << coordinator.err();
  const int port = port_of(url);
  ASSERT_GT(port, 0) << url;

  httplib::Client client("127.0.0.1", port);
  const json status = status_when_ended(client);
  ASSERT_FALSE(status.is_discarded() || status["experiments"].empty()) << coordinator.err();
  const json& e = status["experiments"][0];
  ASSERT_EQ(e.value("status", ""), "finished") << e.dump() << "\n" << coordinator.err();
  ASSERT_FALSE(e["promotions"].empty()) << e.dump();
  const std::int64_t replay_id = e["promotions"][0]["individual"].get<std::int64_t>();
  EXPECT_EQ(e["grounds"].size() + e["pools"].size(), 4u);

  Browser browser;
  browser.open(url);
  // The first complete draw comes after the experiment finished, so it is the final state.
  const std::string dom = browser.dom_when("Number(document.body.dataset.drawn) >= 1");
  browser.screenshot(artifact_path("dashboard.png"));
  for (const std::string& m : console_errors(browser.console())) ADD_FAILURE() << "console error: " << m;
  expect_finished_dashboard(dom, e, replay_id);
  // A coordinator's page shows its refused messages: none in a clean run.
  EXPECT_NE(dom.find("data-rejected=\"0\""), std::string::npos) << "no rejected-messages block";

  browser.open(url + "?replay=" + std::to_string(replay_id));
  // The shown frame changes as the replay plays (the page counts the
  // changes; the frame itself loops, 0 included). An error ends the wait early.
  const std::string replay = browser.dom_when(
      "Number(document.body.dataset.replayFrameChanges) >= 2 || Number(document.body.dataset.errors) > 0");
  browser.screenshot(artifact_path("dashboard-replay.png"));
  for (const std::string& m : console_errors(browser.console())) ADD_FAILURE() << "console error (replay): " << m;
  EXPECT_EQ(attr_values(replay, "data-errors"), std::vector<long>{0}) << errors_of(replay);
  EXPECT_NE(replay.find("data-replay-state=\"playing\""), std::string::npos) << replay;
  ASSERT_EQ(attr_values(replay, "data-replay-frame").size(), 1u) << replay;
  const std::vector<long> changes = attr_values(replay, "data-replay-frame-changes");
  ASSERT_EQ(changes.size(), 1u) << replay;
  EXPECT_GE(changes[0], 2) << "the replay does not play";

  coordinator.signal(SIGTERM);
  const auto exit_status = coordinator.wait(60.0);
  EXPECT_TRUE(exit_status == std::optional<int>(0) || exit_status == std::optional<int>(130)) << coordinator.err();
  worker.signal(SIGTERM);
  EXPECT_EQ(worker.wait(60.0), std::optional<int>(0)) << worker.err();
}

}  // namespace
}  // namespace mg::testing
