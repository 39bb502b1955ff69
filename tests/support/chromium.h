// Headless Chromium for the browser tests (the replay viewer, the
// dashboard), driven through WebDriver: a Browser starts Debian's
// `chromedriver` on a free loopback port and one headless Chromium session
// (a fresh profile, software WebGL (SwiftShader), a 1280x800 viewport, every
// console message logged). A test opens a page, waits for the page's own
// readiness markers (a script polled until it holds), then reads the DOM,
// takes a screenshot and reads the console. Nothing waits for a fixed time:
// every wait polls for state and gives up only at kBrowserDeadline, which
// only a fault reaches (a page that never becomes ready, a hung browser),
// however loaded the machine.
//
// Errors: whatever fails (chromedriver or Chromium does not start, a
// WebDriver command fails, a wait reaches its deadline) throws
// BrowserError naming what was attempted, with the tail of chromedriver's
// log when chromedriver failed and the page's state when a wait did.
// GoogleTest reports the exception as the test's failure; the Browser's
// destructor still ends every process it started.
//
// Thread rules: a Browser is used from one thread at a time.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace mg::testing {

// The limit of every wait of a Browser (chromedriver's start, a page load,
// a script, a readiness marker).
inline constexpr std::chrono::seconds kBrowserDeadline{120};

class BrowserError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One entry of the browser's console log, as chromedriver reports it.
struct ConsoleMessage {
  std::string level;   // "SEVERE" (console.error, uncaught exceptions, failed loads), "WARNING", "INFO", "DEBUG"
  std::string source;  // "console-api", "javascript", "network", "rendering", ...
  std::string text;    // "<url> <line>:<column> \"message\"" for console calls

  // SEVERE, or a WebGL error (Chromium reports those as warnings).
  bool is_error() const;
};

// The texts of the messages that are errors, in order.
std::vector<std::string> console_errors(const std::vector<ConsoleMessage>& messages);

// The chromium executable: $MG_CHROMIUM if set, else `chromium` (or
// `chromium-browser`) on PATH; nullopt when there is none.
std::optional<std::string> find_chromium();

// The chromedriver executable: $MG_CHROMEDRIVER if set, else
// `chromedriver` on PATH; nullopt when there is none.
std::optional<std::string> find_chromedriver();

// What a browser test lacks, naming the program and the variable that
// points to it; nullopt when chromium and chromedriver are both there.
std::optional<std::string> missing_browser();

// Whether the environment says the tests run in CI (CI=true).
bool in_ci();

// First statement of a browser test: without chromium or chromedriver the
// test is skipped with the reason, except in CI (CI=true), where it fails.
#define MG_REQUIRE_BROWSER()                                                         \
  do {                                                                               \
    if (const auto mg_missing = ::mg::testing::missing_browser()) {                  \
      if (::mg::testing::in_ci()) FAIL() << *mg_missing << " (CI=true: not skipped)"; \
      GTEST_SKIP() << *mg_missing;                                                   \
    }                                                                                \
  } while (0)

class Browser {
 public:
  // Starts chromedriver in a process group of its own, waits until its
  // /status says ready and creates the headless session. Throws
  // BrowserError when that fails (everything started is ended again).
  // REQUIRES: missing_browser() is nullopt (MG_REQUIRE_BROWSER()).
  Browser();
  // Deletes the session, kills chromedriver's whole process group (every
  // Chromium process with it), waits until none of them is alive and
  // removes the profile directory. Never throws.
  ~Browser();
  Browser(const Browser&) = delete;
  Browser& operator=(const Browser&) = delete;

  // Navigates to `url` (file://, http://127.0.0.1:...); returns once the
  // page's load event has fired.
  void open(const std::string& url);

  // The value of the JavaScript expression `expression` in the page (its
  // result must be JSON: a number, string, boolean, null, array or object).
  nlohmann::json eval(const std::string& expression);

  // Polls `expression` until its value is truthy (in JavaScript's sense)
  // and returns that value. At `deadline` throws BrowserError naming the
  // expression and the value of `progress` (an expression describing the
  // page's state, for the failure message).
  nlohmann::json wait_until(const std::string& expression, const std::string& progress = kBodyStart,
                            std::chrono::milliseconds deadline = kBrowserDeadline);

  // Waits until `condition` holds (as wait_until) and returns the page's
  // serialized DOM from the same script run: what the test reads is the
  // state that met the condition, even on a page that keeps changing.
  std::string dom_when(const std::string& condition);

  // Writes a PNG screenshot of the viewport (1280x800) to `png_path`.
  void screenshot(const std::string& png_path);

  // The console messages logged since the previous call (in order).
  std::vector<ConsoleMessage> console();

  // chromedriver's output so far (Chromium's stderr included), for failure
  // messages.
  std::string log() const;

  // chromedriver's process group (Chromium's processes are in it).
  pid_t process_group() const;

  // The start of the page's <body>, the default `progress` of wait_until.
  static constexpr const char* kBodyStart =
      "document.body ? document.body.outerHTML.slice(0, 1500) : document.readyState";

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Whether some process of group `pgid` is alive (a zombie is not).
bool process_group_alive(pid_t pgid);

// Where a test keeps an artifact (screenshot, figure) named `name`:
// $MG_ARTIFACT_DIR/<name> when that variable is set, else
// <build dir>/test-artifacts/<name>. The directory is created.
std::string artifact_path(const std::string& name);

// "file://" + an absolute path.
std::string file_url(const std::string& path);

// Every integer value of the attribute `attr` in a DOM dump
// (attr="123"), in document order: the page's test hooks.
std::vector<long> attr_values(const std::string& dom, const std::string& attr);

}  // namespace mg::testing
