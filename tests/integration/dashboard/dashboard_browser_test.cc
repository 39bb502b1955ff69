// The dashboard page in headless Chromium (tests/support/chromium.h)
// against a real `morphogrid coordinator --http 127.0.0.1:0 --serve` with
// one `morphogrid worker` on the loopback DDS configuration (domain 171):
// once the experiment has data, the page loads without console errors,
// draws one graph node per ground and pool and a curve with points; then
// the page opened with ?replay=ID plays that individual's replay (its
// frame advances). Screenshots dashboard.png and dashboard-replay.png are
// kept as test artifacts.
#include <httplib.h>
#include <signal.h>

#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/runtime/child_process.h"
#include "tests/support/chromium.h"

namespace mg::testing {
namespace {

using nlohmann::json;

constexpr int kDomain = 171;

// Two Tier-1 walking replicas promote into a pool; a Tier-2 light ground
// starts from it. Long enough that the page usually meets it running.
constexpr const char* kTopology = R"([experiment]
name = "dashboard-test"
seed = 77

[[pools]]
name = "walkers"

[[grounds]]
name = "walk"
tier = 1
task = "walk"
replicas = 2
population = 12
tournaments = 24
round_size = 2
eval_seconds = 2.0
source = "random"
promotion = { pool = "walkers", best = 2 }

[[grounds]]
name = "follow"
tier = 2
task = "light"
source = { pool = "walkers" }
vision = ["svd", "sva"]
population = 12
tournaments = 220
round_size = 2
eval_seconds = 2.0
light = { start_distance = 5.0, sensing_radius = 10.0 }
)";

// The URL the coordinator printed ("dashboard: http://127.0.0.1:PORT/").
std::string dashboard_url(Child& coordinator) {
  std::string url;
  wait_for(
      [&] {
        const auto lines = lines_with(coordinator.err(), "dashboard: http://");
        if (lines.empty()) return false;
        url = lines.front().substr(lines.front().find("http://"));
        while (!url.empty() && (url.back() == '\n' || url.back() == '\r' || url.back() == ' ')) url.pop_back();
        return true;
      },
      60.0);
  return url;
}

int port_of(const std::string& url) {
  std::smatch m;
  const std::regex re(R"(:(\d+)/?$)");
  return std::regex_search(url, m, re) ? std::stoi(m[1]) : 0;
}

// Every value of `attr` in the DOM, in document order.
std::vector<long> attr_values(const std::string& dom, const std::string& attr) {
  std::vector<long> out;
  const std::regex re(attr + "=\"(-?\\d+)\"");
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), re); it != std::sregex_iterator(); ++it) {
    out.push_back(std::stol((*it)[1]));
  }
  return out;
}

std::string errors_of(const std::string& dom) {
  const std::size_t at = dom.find("id=\"mg-errors\"");
  if (at == std::string::npos) return "(no #mg-errors)";
  const std::size_t open = dom.find('>', at);
  const std::size_t close = dom.find("</pre>", open);
  return dom.substr(open + 1, close - open - 1);
}

TEST(DashboardBrowser, GraphCurvesAndReplayOfARunningExperiment) {
  if (!find_chromium()) GTEST_SKIP() << "chromium is not on PATH";
  const TestDir tmp("dashboard");
  const std::string& dir = tmp.path();
  const std::string topology = dir + "/dashboard.toml";
  std::ofstream(topology) << kTopology;

  Child worker({"worker", "--domain", std::to_string(kDomain), "--name", "w1", "--procs", "1"}, dir, "worker");
  Child coordinator({"coordinator", "--db", dir + "/run.db", topology, "--domain", std::to_string(kDomain),
                     "--sync", "normal", "--serve", "--http", "127.0.0.1:0", "--timeout", "240"},
                    dir, "coordinator");
  const std::string url = dashboard_url(coordinator);
  ASSERT_FALSE(url.empty()) << coordinator.err();
  const int port = port_of(url);
  ASSERT_GT(port, 0) << url;

  // Wait for data: a promotion made (so a pool has members and an
  // individual to replay) and a curve with more than the census point.
  httplib::Client client("127.0.0.1", port);
  json status;
  std::int64_t replay_id = 0;
  const bool have_data = wait_for(
      [&] {
        auto r = client.Get("/api/status");
        if (!r || r->status != 200) return false;
        status = json::parse(r->body, nullptr, false);
        if (status.is_discarded() || status["experiments"].empty()) return false;
        const json& e = status["experiments"][0];
        if (e["promotions"].empty()) return false;
        replay_id = e["promotions"][0]["individual"].get<std::int64_t>();
        return true;
      },
      180.0);
  ASSERT_TRUE(have_data) << coordinator.err();
  const json& e = status["experiments"][0];
  const std::size_t nodes = e["grounds"].size() + e["pools"].size();
  EXPECT_EQ(nodes, 4u);

  const BrowserRun page = run_chromium(url, 1500, artifact_path("dashboard.png"));
  ASSERT_TRUE(page.ok) << page.log;
  for (const std::string& m : page.console_errors) ADD_FAILURE() << "console error: " << m;
  EXPECT_EQ(attr_values(page.dom, "data-ready"), std::vector<long>{1}) << page.dom;
  EXPECT_EQ(attr_values(page.dom, "data-errors"), std::vector<long>{0}) << errors_of(page.dom);
  EXPECT_EQ(attr_values(page.dom, "data-grounds"), std::vector<long>{3});
  EXPECT_EQ(attr_values(page.dom, "data-pools"), std::vector<long>{1});
  EXPECT_EQ(attr_values(page.dom, "data-nodes"), std::vector<long>{static_cast<long>(nodes)});
  // ground -> pool twice, pool -> Tier-2 ground once.
  EXPECT_EQ(attr_values(page.dom, "data-edges"), std::vector<long>{3});
  const std::vector<long> points = attr_values(page.dom, "data-curve-points");
  ASSERT_EQ(points.size(), 3u) << "one chart per ground";
  EXPECT_GT(points[0], 1) << "the first walking ground has finished, so its curve has points";
  EXPECT_NE(page.dom.find("data-individual=\"" + std::to_string(replay_id) + "\""), std::string::npos)
      << "the promoted individual is listed for replay";

  const std::string replay_url = url + "?replay=" + std::to_string(replay_id);
  const BrowserRun replay = run_chromium(replay_url, 1500, artifact_path("dashboard-replay.png"));
  ASSERT_TRUE(replay.ok) << replay.log;
  for (const std::string& m : replay.console_errors) ADD_FAILURE() << "console error (replay): " << m;
  EXPECT_EQ(attr_values(replay.dom, "data-errors"), std::vector<long>{0}) << errors_of(replay.dom);
  EXPECT_NE(replay.dom.find("data-replay-state=\"playing\""), std::string::npos) << replay.dom;
  ASSERT_EQ(attr_values(replay.dom, "data-replay-frame").size(), 1u) << replay.dom;
  // The shown frame changes as the replay plays (the page counts the
  // changes: under virtual time the frame at the end of the budget can be
  // anywhere in the loop, 0 included).
  const std::vector<long> changes = attr_values(replay.dom, "data-replay-frame-changes");
  ASSERT_EQ(changes.size(), 1u) << replay.dom;
  EXPECT_GE(changes[0], 2) << "the replay does not play";

  coordinator.signal(SIGTERM);
  const auto exit_status = coordinator.wait(60.0);
  EXPECT_TRUE(exit_status == std::optional<int>(0) || exit_status == std::optional<int>(130)) << coordinator.err();
  worker.signal(SIGTERM);
  EXPECT_EQ(worker.wait(60.0), std::optional<int>(0)) << worker.err();
}

}  // namespace
}  // namespace mg::testing
