// The headless Chromium harness on pages written by the test: DOM after
// virtual time, console errors told from plain messages, screenshots.
#include "tests/support/chromium.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace mg::testing {
namespace {

std::string write_page(const std::string& name, const std::string& html) {
  const std::string path = artifact_path(name);
  std::ofstream(path) << html;
  return path;
}

TEST(ChromiumHarness, ReadsDomAfterVirtualTimeAndReportsErrors) {
  if (!find_chromium()) GTEST_SKIP() << "chromium is not on PATH";
  const std::string page = write_page("chromium_harness_errors.html", R"(<!doctype html>
<html><body><div id="x">start</div><script>
console.log("plain message");
setTimeout(function () {
  document.getElementById("x").dataset.later = "yes";
  console.error("deliberate console error");
  notDefinedAnywhere();
}, 800);
</script></body></html>)");
  const BrowserRun run = run_chromium(file_url(page), 2000);
  ASSERT_TRUE(run.ok) << run.log;
  EXPECT_NE(run.dom.find("data-later=\"yes\""), std::string::npos) << run.dom;
  ASSERT_EQ(run.console_errors.size(), 2u) << run.log;
  EXPECT_NE(run.console_errors[0].find("deliberate console error"), std::string::npos);
  EXPECT_NE(run.console_errors[1].find("Uncaught ReferenceError"), std::string::npos);
  bool saw_plain = false;
  for (const std::string& m : run.console_messages) saw_plain |= m.find("plain message") != std::string::npos;
  EXPECT_TRUE(saw_plain);
}

TEST(ChromiumHarness, CleanPageHasNoErrorsAndWritesScreenshot) {
  if (!find_chromium()) GTEST_SKIP() << "chromium is not on PATH";
  const std::string page = write_page("chromium_harness_clean.html", R"(<!doctype html>
<html><body style="background:#2a6"><canvas id="c" width="200" height="100"></canvas><script>
var gl = document.getElementById("c").getContext("webgl");
document.body.dataset.webgl = gl ? "yes" : "no";
</script></body></html>)");
  const std::string png = artifact_path("chromium_harness_clean.png");
  const BrowserRun run = run_chromium(file_url(page), 500, png);
  ASSERT_TRUE(run.ok) << run.log;
  EXPECT_TRUE(run.console_errors.empty()) << run.console_errors.front();
  EXPECT_NE(run.dom.find("data-webgl=\"yes\""), std::string::npos) << run.dom;
  ASSERT_TRUE(std::filesystem::exists(png));
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

TEST(ChromiumHarness, ArtifactPathHonoursEnvironment) {
  const char* original = std::getenv("MG_ARTIFACT_DIR");
  const std::string saved = original != nullptr ? original : "";
  const std::string dir = (std::filesystem::temp_directory_path() / "mg-artifact-env-test").string();
  setenv("MG_ARTIFACT_DIR", dir.c_str(), 1);
  const std::string path = artifact_path("x.png");
  unsetenv("MG_ARTIFACT_DIR");
  const std::string fallback = artifact_path("y.png");
  if (original != nullptr) setenv("MG_ARTIFACT_DIR", saved.c_str(), 1);
  EXPECT_EQ(path, dir + "/x.png");
  EXPECT_TRUE(std::filesystem::is_directory(dir));
  std::filesystem::remove_all(dir);
  EXPECT_EQ(fallback, std::string(MG_BINARY_DIR) + "/test-artifacts/y.png");
}

}  // namespace
}  // namespace mg::testing
