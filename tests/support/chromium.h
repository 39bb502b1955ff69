// Headless Chromium for the browser tests (the replay viewer, the
// dashboard): load a page, read its DOM after a virtual-time budget, the
// console errors it produced, and optionally a screenshot.
//
// A page is loaded twice: once with --dump-dom (the serialized DOM after
// `virtual_time_budget_ms` of virtual time: timers and animation frames
// run that long, however fast the machine) and, when a screenshot is
// asked for, once more with --screenshot (the same budget, a 1280x800
// window). Both runs use a fresh profile directory, software WebGL
// (SwiftShader), no network beyond what the page itself loads, and a
// wall-clock limit of budget + 60 s after which Chromium's whole process
// group is killed (`ok` false, the log says so).
//
// Console messages: Chromium logs every console message at the same
// level ("INFO:CONSOLE..."), so console.log and console.error cannot be
// told apart on stderr. `console_errors` therefore holds every message
// that reads as an error: uncaught exceptions ("Uncaught ..."), failed
// loads, WebGL errors and any message containing "error" or "failed"
// (case-insensitive); `console_messages` holds them all. A page that must
// report its own console.error calls reliably can also write them into
// its DOM (window.onerror, a wrapped console.error) for the test to read.
//
// Thread rules: none; each call starts its own processes.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace mg::testing {

struct BrowserRun {
  bool ok = false;                          // Chromium ran and exited 0 (every invocation)
  std::string dom;                          // --dump-dom output
  std::vector<std::string> console_errors;  // see above
  std::string log;                          // Chromium's stderr (both runs), for failure messages
  std::vector<std::string> console_messages;  // every console message, in order
};

// The chromium executable: $MG_CHROMIUM if set, else `chromium` (or
// `chromium-browser`) on PATH; nullopt when there is none.
std::optional<std::string> find_chromium();

// Loads `url` (file://, http://127.0.0.1:...) in headless Chromium. With
// a non-empty `screenshot_png`, also writes a PNG screenshot there.
// REQUIRES: find_chromium() has a value (tests GTEST_SKIP otherwise).
BrowserRun run_chromium(const std::string& url, int virtual_time_budget_ms,
                        const std::string& screenshot_png = {});

// Where a test keeps an artifact (screenshot, figure) named `name`:
// $MG_ARTIFACT_DIR/<name> when that variable is set, else
// <build dir>/test-artifacts/<name>. The directory is created.
std::string artifact_path(const std::string& name);

// "file://" + an absolute path.
std::string file_url(const std::string& path);

}  // namespace mg::testing
