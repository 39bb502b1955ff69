// The 3-D viewer in headless Chromium (WebDriver, tests/support/chromium.h):
// the standalone page plays with no errors (screenshot artifact
// replay.png), and MgReplay's API (mount paused, play, setSpeed, time,
// pause, destroy) does what it says. Each check waits for the page's own
// markers (data-replay-frame, data-done), never for a time.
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
  MG_REQUIRE_BROWSER();
  const replay::Trajectory t = light_trajectory();
  ASSERT_FALSE(t.frames.empty());
  const std::string page = artifact_path("replay.html");
  std::ofstream(page, std::ios::binary) << replay::replay_html(t);
  const std::string png = artifact_path("replay.png");
  std::filesystem::remove(png);
  Browser browser;
  browser.open(file_url(page));
  // Playing and past frame 0, or an error the page reported; the DOM is
  // read in the same script run (the replay loops, frame 0 comes again).
  const std::string dom = browser.dom_when(
      "Number(document.getElementById('replay').dataset.replayFrame) > 0 ||"
      " document.documentElement.dataset.replayErrors !== undefined");
  browser.screenshot(png);
  const std::vector<std::string> errors = console_errors(browser.console());
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_EQ(attribute(dom, "data-replay-errors"), "<absent>") << dom.substr(0, 2000);
  EXPECT_NE(dom.find("<div id=\"mg-errors\"></div>"), std::string::npos);
  EXPECT_EQ(attribute(dom, "data-replay-state"), "playing");
  EXPECT_EQ(attribute(dom, "data-replay-webgl"), "yes");
  const std::string frame = attribute(dom, "data-replay-frame");
  ASSERT_NE(frame, "<absent>");
  EXPECT_GT(std::stoi(frame), 0) << "the replay did not advance";
  EXPECT_LT(std::stoi(frame), static_cast<int>(t.frames.size()));
  EXPECT_NE(dom.find("mg-replay-play"), std::string::npos);
  EXPECT_NE(dom.find("mg-replay-speed"), std::string::npos);
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);  // a rendered scene, not a blank page
}

TEST(ReplayBrowser, ApiMountsPausedPlaysAtSpeedPausesAndDestroys) {
  MG_REQUIRE_BROWSER();
  const replay::Trajectory t = light_trajectory();
  ASSERT_FALSE(t.frames.empty());
  const std::string json = replay::trajectory_json(t);
  std::string page = "<!DOCTYPE html><html><body><div id=\"v\" style=\"width:640px;height:400px\"></div>\n<script>" +
                     std::string(*web::asset("three.min.js")) + "</script>\n<script>" +
                     std::string(*web::asset("replay_viewer.js")) + "</script>\n<script>\n";
  page += "var traj = " + json + ";\n";
  page += R"(
var box = document.getElementById('v'), out = document.body.dataset;
// A script error ends the checks; data-done then says which.
window.addEventListener('error', function (e) { out.done = 'error: ' + e.message; });
var viewer = MgReplay.mount(box, traj);
out.mounted = box.dataset.replayState + ':' + box.dataset.replayFrame;
setTimeout(function () {
  out.stillPaused = box.dataset.replayState + ':' + box.dataset.replayFrame + ':' + viewer.time();
  viewer.setSpeed(2);
  var start = performance.now();
  viewer.play();
  out.playing = box.dataset.replayState;
  setTimeout(function () {
    // At 2x the replay runs twice as fast as the page's clock. The timer
    // fires at 0.4 s or, on a loaded machine, later; past the end of the
    // replay (2 * elapsed > duration) time has looped, so the expected time
    // is taken modulo the duration, and the frame and the 0.5 s mark say
    // nothing then.
    var elapsed = (performance.now() - start) / 1000, got = viewer.time();
    var duration = traj.frames[traj.frames.length - 1].t, looped = 2 * elapsed > duration;
    var expected = (2 * elapsed) % duration, off = Math.abs(got - expected);
    off = Math.min(off, duration - off);
    out.advanced = String(off < 0.02 && (looped || (got > 0.5 && Number(box.dataset.replayFrame) > 0)));
    out.advancedDebug = got + ' vs ' + expected + ' after ' + elapsed + ' s';
    viewer.pause();
    var paused = viewer.time();
    setTimeout(function () {
      out.heldStill = String(viewer.time() === paused) + ':' + box.dataset.replayState;
      viewer.destroy();
      out.destroyed = String(box.children.length) + ':' + (box.dataset.replayState || 'none');
      out.done = '1';
    }, 300);
  }, 400);
}, 400);
</script></body></html>)";
  const std::string path = artifact_path("replay_api.html");
  std::ofstream(path, std::ios::binary) << page;
  Browser browser;
  browser.open(file_url(path));
  // data-done: "1" once the page's last check has run, or the script error that ended them.
  const std::string dom = browser.dom_when("document.body.dataset.done");
  EXPECT_EQ(attribute(dom, "data-done"), "1");
  const std::vector<std::string> errors = console_errors(browser.console());
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_EQ(attribute(dom, "data-mounted"), "paused:0");
  EXPECT_EQ(attribute(dom, "data-still-paused"), "paused:0:0");
  EXPECT_EQ(attribute(dom, "data-playing"), "playing");
  EXPECT_EQ(attribute(dom, "data-advanced"), "true") << attribute(dom, "data-advanced-debug");
  EXPECT_EQ(attribute(dom, "data-held-still"), "true:paused");
  EXPECT_EQ(attribute(dom, "data-destroyed"), "0:none");
}

}  // namespace
}  // namespace mg::testing
