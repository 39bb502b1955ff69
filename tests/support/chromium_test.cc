// The WebDriver harness (chromium.h) on pages written by the test: waits
// for a page's own marker, console errors told from plain messages, a
// screenshot of the window's size, a wait that reaches its deadline, no
// process left behind; and the lookups the skip-or-fail rule rests on.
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

// Sets an environment variable for the scope, restoring it afterwards.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) saved_ = std::string(old);
    if (value != nullptr) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (saved_) {
      setenv(name_, saved_->c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> saved_;
};

std::uint32_t big_endian_u32(const std::string& bytes, std::size_t at) {
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(bytes[at + i]);
  return v;
}

TEST(ChromiumHarness, WaitsForThePagesMarkerAndTellsErrorsFromMessages) {
  MG_REQUIRE_BROWSER();
  const std::string page = write_page("chromium_harness_errors.html", R"(<!doctype html>
<html><body><div id="x">start</div><script>
console.log("plain message");
console.warn("a warning");
setTimeout(function () {
  console.error("deliberate console error");
  document.getElementById("x").dataset.later = "yes";
  notDefinedAnywhere();
}, 800);
</script></body></html>)");
  Browser browser;
  browser.open(file_url(page));
  const std::string dom = browser.dom_when("document.getElementById('x').dataset.later === 'yes'");
  EXPECT_NE(dom.find("data-later=\"yes\""), std::string::npos) << dom;
  EXPECT_EQ(browser.eval("1 + 2"), 3);
  EXPECT_EQ(browser.eval("document.getElementById('x').textContent"), "start");

  const std::vector<ConsoleMessage> messages = browser.console();
  const std::vector<std::string> errors = console_errors(messages);
  ASSERT_EQ(errors.size(), 2u) << browser.log();
  EXPECT_NE(errors[0].find("deliberate console error"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("Uncaught ReferenceError"), std::string::npos) << errors[1];
  bool saw_plain = false, saw_warning = false;
  for (const ConsoleMessage& m : messages) {
    saw_plain |= m.text.find("plain message") != std::string::npos && m.level == "INFO";
    saw_warning |= m.text.find("a warning") != std::string::npos && m.level == "WARNING";
  }
  EXPECT_TRUE(saw_plain);
  EXPECT_TRUE(saw_warning);
  EXPECT_TRUE(browser.console().empty()) << "console() returns each message once";
}

TEST(ChromiumHarness, CleanPageHasNoErrorsAndScreenshotIsTheWindow) {
  MG_REQUIRE_BROWSER();
  const std::string page = write_page("chromium_harness_clean.html", R"(<!doctype html>
<html><body style="background:#2a6"><canvas id="c" width="200" height="100"></canvas><script>
var gl = document.getElementById("c").getContext("webgl");
document.body.dataset.webgl = gl ? "yes" : "no";
</script></body></html>)");
  const std::string png = artifact_path("chromium_harness_clean.png");
  std::filesystem::remove(png);
  Browser browser;
  browser.open(file_url(page));
  EXPECT_EQ(browser.wait_until("document.body.dataset.webgl"), "yes") << "software WebGL";
  browser.screenshot(png);
  EXPECT_TRUE(console_errors(browser.console()).empty());
  std::ifstream in(png, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  // IHDR: width and height of the 1280x800 window.
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(big_endian_u32(bytes, 16), 1280u);
  EXPECT_EQ(big_endian_u32(bytes, 20), 800u);
}

TEST(ChromiumHarness, WaitThatNeverHoldsThrowsNamingItAndTheProgress) {
  MG_REQUIRE_BROWSER();
  Browser browser;
  browser.open("data:text/html,<body data-step=\"stuck\"></body>");
  try {
    browser.wait_until("document.body.dataset.step === 'done'", "document.body.dataset.step",
                       std::chrono::milliseconds(300));
    ADD_FAILURE() << "no BrowserError";
  } catch (const BrowserError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("document.body.dataset.step === 'done'"), std::string::npos) << what;
    EXPECT_NE(what.find("\"stuck\""), std::string::npos) << what;
  }
  EXPECT_THROW(browser.eval("notDefinedAnywhere()"), BrowserError);
  EXPECT_EQ(browser.eval("document.body.dataset.step"), "stuck") << "the session survives a failed script";
}

TEST(ChromiumHarness, EndsEveryProcessItStarted) {
  MG_REQUIRE_BROWSER();
  pid_t group = 0;
  {
    Browser browser;
    group = browser.process_group();
    ASSERT_GT(group, 0);
    EXPECT_TRUE(process_group_alive(group)) << "chromedriver runs in its own process group";
    EXPECT_GE(browser.eval("navigator.hardwareConcurrency").get<int>(), 1);
  }
  // Every process of the group was killed and chromedriver reaped;
  // Chromium's processes are at most zombies of another parent now.
  EXPECT_FALSE(process_group_alive(group));
}

TEST(ChromiumHarness, EndsEveryProcessWhenATestThrows) {
  MG_REQUIRE_BROWSER();
  pid_t group = 0;
  try {
    Browser browser;
    group = browser.process_group();
    browser.open("data:text/html,<body></body>");
    browser.wait_until("document.body.dataset.never", Browser::kBodyStart, std::chrono::milliseconds(100));
    ADD_FAILURE() << "no BrowserError";
  } catch (const BrowserError&) {
  }
  ASSERT_GT(group, 0);
  EXPECT_FALSE(process_group_alive(group));
}

TEST(ChromiumHarness, MissingProgramsAreNamedAndCiIsRecognised) {
  {
    const ScopedEnv driver("MG_CHROMEDRIVER", "/nonexistent/chromedriver");
    EXPECT_FALSE(find_chromedriver().has_value());
    const std::optional<std::string> missing = missing_browser();
    ASSERT_TRUE(missing.has_value());
    EXPECT_NE(missing->find("MG_CHROMEDRIVER=/nonexistent/chromedriver"), std::string::npos) << *missing;
  }
  {
    const ScopedEnv path("PATH", "/nonexistent");
    const ScopedEnv chromium("MG_CHROMIUM", nullptr);
    const ScopedEnv driver("MG_CHROMEDRIVER", nullptr);
    const std::optional<std::string> missing = missing_browser();
    ASSERT_TRUE(missing.has_value());
    EXPECT_NE(missing->find("no chromium on PATH"), std::string::npos) << *missing;
    EXPECT_NE(missing->find("no chromedriver on PATH (Debian package chromium-driver"), std::string::npos)
        << *missing;
  }
  {
    const ScopedEnv ci("CI", "true");
    EXPECT_TRUE(in_ci());
  }
  {
    const ScopedEnv ci("CI", nullptr);
    EXPECT_FALSE(in_ci());
  }
}

TEST(ChromiumHarness, ArtifactPathHonoursEnvironment) {
  const std::string dir = (std::filesystem::temp_directory_path() / "mg-artifact-env-test").string();
  std::string path;
  {
    const ScopedEnv env("MG_ARTIFACT_DIR", dir.c_str());
    path = artifact_path("x.png");
  }
  std::string fallback;
  {
    const ScopedEnv env("MG_ARTIFACT_DIR", nullptr);
    fallback = artifact_path("y.png");
  }
  EXPECT_EQ(path, dir + "/x.png");
  EXPECT_TRUE(std::filesystem::is_directory(dir));
  std::filesystem::remove_all(dir);
  EXPECT_EQ(fallback, std::string(MG_BINARY_DIR) + "/test-artifacts/y.png");
}

}  // namespace
}  // namespace mg::testing
