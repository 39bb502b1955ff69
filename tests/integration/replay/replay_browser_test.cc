// The 3-D viewer in headless Chromium: the standalone page plays with no
// errors (screenshot artifact replay.png), and MgReplay's API (mount
// paused, play, setSpeed, time, pause, destroy) does what it says.
#include <filesystem>
#include <fstream>
#include <regex>

#include <gtest/gtest.h>

#include "replay/replay.h"
#include "replay/replay_html.h"
#include "tests/integration/replay/replay_db.h"
#include "tests/support/chromium.h"
#include "web/assets.h"

namespace mg::testing {
namespace {

using coordinator::Store;

replay::Trajectory light_trajectory() {
  auto store = Store::open(replay_db().path, Store::Mode::kReadOnly);
  EXPECT_TRUE(store.ok());
  if (!store.ok()) return {};
  auto t = replay::replay_individual(**store, best_individual(**store, replay_db().light_ground).id, {});
  EXPECT_TRUE(t.ok());
  return t.ok() ? *t : replay::Trajectory{};
}

std::string attribute(const std::string& dom, const std::string& name) {
  const std::regex re(name + "=\"([^\"]*)\"");
  std::smatch m;
  return std::regex_search(dom, m, re) ? m[1].str() : std::string("<absent>");
}

TEST(ReplayBrowser, StandalonePagePlaysWithoutErrors) {
  if (!find_chromium()) GTEST_SKIP() << "chromium is not on PATH";
  const replay::Trajectory t = light_trajectory();
  ASSERT_FALSE(t.frames.empty());
  const std::string page = artifact_path("replay.html");
  std::ofstream(page, std::ios::binary) << replay::replay_html(t);
  const std::string png = artifact_path("replay.png");
  // 4 s of virtual time: on a loaded machine, loading three.js and the
  // first frames took all of 1.5 s once (the replay was still at frame 0).
  const BrowserRun run = run_chromium(file_url(page), 4000, png);
  ASSERT_TRUE(run.ok) << run.log;
  EXPECT_TRUE(run.console_errors.empty()) << run.console_errors.front();
  EXPECT_EQ(attribute(run.dom, "data-replay-errors"), "<absent>") << run.dom.substr(0, 2000);
  EXPECT_NE(run.dom.find("<div id=\"mg-errors\"></div>"), std::string::npos);
  EXPECT_EQ(attribute(run.dom, "data-replay-state"), "playing");
  EXPECT_EQ(attribute(run.dom, "data-replay-webgl"), "yes");
  const std::string frame = attribute(run.dom, "data-replay-frame");
  ASSERT_NE(frame, "<absent>");
  // Part of the virtual time goes to loading three.js; what is left plays at 1x (the replay loops).
  EXPECT_GT(std::stoi(frame), 0) << "the replay did not advance";
  EXPECT_LT(std::stoi(frame), static_cast<int>(t.frames.size()));
  EXPECT_NE(run.dom.find("mg-replay-play"), std::string::npos);
  EXPECT_NE(run.dom.find("mg-replay-speed"), std::string::npos);
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);  // a rendered scene, not a blank page
}

TEST(ReplayBrowser, ApiMountsPausedPlaysAtSpeedPausesAndDestroys) {
  if (!find_chromium()) GTEST_SKIP() << "chromium is not on PATH";
  const replay::Trajectory t = light_trajectory();
  ASSERT_FALSE(t.frames.empty());
  const std::string json = replay::trajectory_json(t);
  std::string page = "<!DOCTYPE html><html><body><div id=\"v\" style=\"width:640px;height:400px\"></div>\n<script>" +
                     std::string(*web::asset("three.min.js")) + "</script>\n<script>" +
                     std::string(*web::asset("replay_viewer.js")) + "</script>\n<script>\n";
  page += "var traj = " + json + ";\n";
  page += R"(
var box = document.getElementById('v'), out = document.body.dataset;
var viewer = MgReplay.mount(box, traj);
out.mounted = box.dataset.replayState + ':' + box.dataset.replayFrame;
setTimeout(function () {
  out.stillPaused = box.dataset.replayState + ':' + box.dataset.replayFrame + ':' + viewer.time();
  viewer.setSpeed(2);
  var start = performance.now();
  viewer.play();
  out.playing = box.dataset.replayState;
  setTimeout(function () {
    // At 2x the replay runs twice as fast as the page's clock (no wrap: 2 * 0.4 s < 2 s).
    var expected = 2 * (performance.now() - start) / 1000, got = viewer.time();
    out.advanced = String(got > 0.5 && Math.abs(got - expected) < 0.02 && Number(box.dataset.replayFrame) > 0);
    out.advancedDebug = got + ' vs ' + expected;
    viewer.pause();
    var paused = viewer.time();
    setTimeout(function () {
      out.heldStill = String(viewer.time() === paused) + ':' + box.dataset.replayState;
      viewer.destroy();
      out.destroyed = String(box.children.length) + ':' + (box.dataset.replayState || 'none');
    }, 300);
  }, 400);
}, 400);
</script></body></html>)";
  const std::string path = artifact_path("replay_api.html");
  std::ofstream(path, std::ios::binary) << page;
  const BrowserRun run = run_chromium(file_url(path), 2500);
  ASSERT_TRUE(run.ok) << run.log;
  EXPECT_TRUE(run.console_errors.empty()) << run.console_errors.front();
  EXPECT_EQ(attribute(run.dom, "data-mounted"), "paused:0");
  EXPECT_EQ(attribute(run.dom, "data-still-paused"), "paused:0:0");
  EXPECT_EQ(attribute(run.dom, "data-playing"), "playing");
  EXPECT_EQ(attribute(run.dom, "data-advanced"), "true") << attribute(run.dom, "data-advanced-debug");
  EXPECT_EQ(attribute(run.dom, "data-held-still"), "true:paused");
  EXPECT_EQ(attribute(run.dom, "data-destroyed"), "0:none");
}

}  // namespace
}  // namespace mg::testing
