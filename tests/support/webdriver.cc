// Browser (chromium.h): a WebDriver client of chromedriver over HTTP on
// 127.0.0.1 (cpp-httplib, JSON with nlohmann-json).
//
// Lifetime: Impl owns, in this order, the work directory (profile and
// chromedriver's log), chromedriver's process group and the HTTP client;
// members end in reverse order, so Chromium is dead before its profile is
// removed, also when the constructor throws half-way.
#include <signal.h>
#include <unistd.h>

#include <httplib.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "tests/support/chromium.h"
#include "tests/support/process.h"
#include "tests/support/test_dir.h"

namespace mg::testing {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

// How often a wait looks at the state it waits for.
constexpr std::chrono::milliseconds kPollInterval{50};
// Killed processes leave quickly; this only bounds a wait for the kernel.
constexpr std::chrono::seconds kExitDeadline{30};
// The viewport, in CSS pixels (device pixel ratio 1).
constexpr int kWidth = 1280;
constexpr int kHeight = 800;

std::string tail(const std::string& text, std::size_t n = 4000) {
  return text.size() <= n ? text : "..." + text.substr(text.size() - n);
}

// chromedriver in a process group of its own (Process), its output
// captured; ending it ends the whole group, Chromium included.
class DriverProcess {
 public:
  explicit DriverProcess(const std::string& exe) : process_(options(exe)) {
    if (!process_.started()) throw BrowserError(process_.start_error());
  }

  pid_t pid() const { return process_.pid(); }
  std::string log() const { return process_.out() + process_.err(); }
  // Whether chromedriver has exited (it is reaped then).
  bool exited() { return !process_.running(); }

  // The port chromedriver listens on, from its "started successfully on
  // port N" line (it was started with --port=0, so the kernel chose it).
  int wait_for_port() {
    const std::regex started(R"(started successfully on port (\d+))");
    const auto end = Clock::now() + kBrowserDeadline;
    for (;;) {
      const std::string text = log();
      std::smatch m;
      if (std::regex_search(text, m, started)) return std::stoi(m[1]);
      if (exited()) throw BrowserError("chromedriver exited before it listened:\n" + tail(text));
      if (Clock::now() > end) throw BrowserError("chromedriver did not listen within the deadline:\n" + tail(text));
      std::this_thread::sleep_for(kPollInterval);
    }
  }

 private:
  static ProcessOptions options(const std::string& exe) {
    ProcessOptions o;
    o.argv = {exe, "--port=0"};
    o.stop_grace_s = 0.0;  // the session was deleted before; what is left is killed at once
    return o;
  }

  Process process_;
};

// In JavaScript's sense: null, false, 0 and "" are not.
bool truthy(const json& v) {
  if (v.is_null()) return false;
  if (v.is_boolean()) return v.get<bool>();
  if (v.is_number()) return v.get<double>() != 0.0;
  if (v.is_string()) return !v.get<std::string>().empty();
  return true;
}

int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

std::string base64_decode(const std::string& text) {
  std::string out;
  out.reserve(text.size() / 4 * 3);
  unsigned bits = 0;
  int nbits = 0;
  for (const char c : text) {
    const int v = base64_value(c);
    if (v < 0) {
      if (c == '=') break;
      throw BrowserError("screenshot: not base64 (character " + std::to_string(static_cast<int>(c)) + ")");
    }
    bits = (bits << 6) | static_cast<unsigned>(v);
    nbits += 6;
    if (nbits >= 8) {
      nbits -= 8;
      out.push_back(static_cast<char>((bits >> nbits) & 0xFF));
    }
  }
  return out;
}

json chromium_options(const std::string& chromium, const std::string& profile) {
  json args = {"--headless",
               "--disable-gpu",
               "--enable-unsafe-swiftshader",  // software WebGL
               "--disable-background-networking",
               "--no-first-run",
               "--no-default-browser-check",
               "--disable-extensions",
               "--allow-file-access-from-files",
               "--hide-scrollbars",
               "--window-size=" + std::to_string(kWidth) + "," + std::to_string(kHeight),
               "--user-data-dir=" + profile};
  // Chromium's sandbox refuses to run as root.
  if (geteuid() == 0) args.push_back("--no-sandbox");
  return {{"binary", chromium}, {"args", args}};
}

}  // namespace

struct Browser::Impl {
  TestDir dir{"browser"};
  DriverProcess driver;
  httplib::Client http;
  std::string session;  // empty: none yet, or deleted

  explicit Impl(const std::string& chromedriver)
      : driver(chromedriver), http("127.0.0.1", driver.wait_for_port()) {
    http.set_connection_timeout(10);
    // chromedriver answers within its own timeouts (kBrowserDeadline); this only catches a hung chromedriver.
    http.set_read_timeout(std::chrono::seconds(kBrowserDeadline) + std::chrono::seconds(60));
    http.set_write_timeout(30);
  }

  ~Impl() {
    if (session.empty()) return;
    // Quits Chromium cleanly; whatever is left is killed with the group.
    http.set_read_timeout(kExitDeadline);
    http.Delete("/session/" + session);
  }

  // One WebDriver command; its "value", or BrowserError naming `what`.
  json command(const std::string& method, const std::string& path, const json& body, const std::string& what) {
    httplib::Result r = method == "GET"      ? http.Get(path)
                        : method == "DELETE" ? http.Delete(path)
                                             : http.Post(path, body.dump(), "application/json");
    if (!r) {
      throw BrowserError(what + ": no answer from chromedriver (" + httplib::to_string(r.error()) + ")\n" +
                         tail(driver.log()));
    }
    const json reply = json::parse(r->body, nullptr, false);
    if (reply.is_discarded() || !reply.is_object() || !reply.contains("value")) {
      throw BrowserError(what + ": chromedriver answered HTTP " + std::to_string(r->status) + ", not WebDriver JSON: " +
                         tail(r->body, 500));
    }
    if (r->status != 200) {
      const json& v = reply["value"];
      const std::string error = v.is_object() ? v.value("error", "?") : "?";
      const std::string message = v.is_object() ? v.value("message", "") : v.dump();
      throw BrowserError(what + ": " + error + ": " + message + "\n" + tail(driver.log()));
    }
    return reply["value"];
  }

  std::string in_session(const std::string& path) const { return "/session/" + session + path; }

  void wait_until_ready() {
    const auto end = Clock::now() + kBrowserDeadline;
    for (;;) {
      const httplib::Result r = http.Get("/status");
      if (r && r->status == 200) {
        const json reply = json::parse(r->body, nullptr, false);
        const bool ready = reply.is_object() && reply.contains("value") && reply["value"].is_object() &&
                           reply["value"].value("ready", false);
        if (ready) return;
      }
      if (driver.exited()) throw BrowserError("chromedriver exited before it was ready:\n" + tail(driver.log()));
      if (Clock::now() > end) throw BrowserError("chromedriver not ready within the deadline:\n" + tail(driver.log()));
      std::this_thread::sleep_for(kPollInterval);
    }
  }

  void create_session(const std::string& chromium) {
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(kBrowserDeadline).count();
    const json caps = {{"browserName", "chrome"},
                       {"pageLoadStrategy", "normal"},
                       {"timeouts", {{"implicit", 0}, {"pageLoad", ms}, {"script", ms}}},
                       {"goog:loggingPrefs", {{"browser", "ALL"}}},
                       {"goog:chromeOptions", chromium_options(chromium, dir.path() + "/profile")}};
    const json value = command("POST", "/session", {{"capabilities", {{"alwaysMatch", caps}}}}, "new session");
    session = value.value("sessionId", "");
    if (session.empty()) throw BrowserError("new session: no sessionId in " + value.dump());
  }

  // --window-size sizes the window, frame included; this makes the
  // viewport (what the page and a screenshot see) kWidth x kHeight.
  void size_viewport() {
    const json frame = command("POST", in_session("/execute/sync"),
                               {{"script", "return [window.outerWidth - window.innerWidth, "
                                           "window.outerHeight - window.innerHeight];"},
                                {"args", json::array()}},
                               "window frame");
    const json rect = {{"width", kWidth + frame.at(0).get<int>()}, {"height", kHeight + frame.at(1).get<int>()}};
    command("POST", in_session("/window/rect"), rect, "window size");
  }
};

bool process_group_alive(pid_t pgid) { return !live_group_members(pgid).empty(); }

Browser::Browser() {
  const std::optional<std::string> chromium = find_chromium();
  const std::optional<std::string> chromedriver = find_chromedriver();
  if (!chromium || !chromedriver) throw BrowserError(missing_browser().value_or("no browser"));
  impl_ = std::make_unique<Impl>(*chromedriver);
  impl_->wait_until_ready();
  impl_->create_session(*chromium);
  impl_->size_viewport();
}

Browser::~Browser() = default;

void Browser::open(const std::string& url) {
  impl_->command("POST", impl_->in_session("/url"), {{"url", url}}, "open " + url);
}

nlohmann::json Browser::eval(const std::string& expression) {
  // The line break ends a trailing // comment in the expression.
  const json body = {{"script", "return (" + expression + "\n);"}, {"args", json::array()}};
  return impl_->command("POST", impl_->in_session("/execute/sync"), body, "script `" + expression + "`");
}

nlohmann::json Browser::wait_until(const std::string& expression, const std::string& progress,
                                   std::chrono::milliseconds deadline) {
  const auto end = Clock::now() + deadline;
  for (;;) {
    json value = eval(expression);
    if (truthy(value)) return value;
    if (Clock::now() > end) {
      const std::string state = tail(eval(progress).dump(), 3000);
      throw BrowserError("waited " + std::to_string(deadline.count()) + " ms for `" + expression +
                         "` (last value " + value.dump() + "); the page: " + state);
    }
    std::this_thread::sleep_for(kPollInterval);
  }
}

std::string Browser::dom_when(const std::string& condition) {
  const json dom = wait_until("(" + condition + ") ? document.documentElement.outerHTML : null");
  return dom.get<std::string>();
}

void Browser::screenshot(const std::string& png_path) {
  const json value = impl_->command("GET", impl_->in_session("/screenshot"), nullptr, "screenshot");
  if (!value.is_string()) throw BrowserError("screenshot: not a string: " + tail(value.dump(), 200));
  const std::string png = base64_decode(value.get<std::string>());
  std::ofstream out(png_path, std::ios::binary | std::ios::trunc);
  out << png;
  out.close();
  if (!out) throw BrowserError("screenshot: cannot write " + png_path);
}

std::vector<ConsoleMessage> Browser::console() {
  const json entries = impl_->command("POST", impl_->in_session("/se/log"), {{"type", "browser"}}, "console log");
  std::vector<ConsoleMessage> out;
  for (const json& e : entries) {
    out.push_back({e.value("level", ""), e.value("source", ""), e.value("message", "")});
  }
  return out;
}

std::string Browser::log() const { return impl_->driver.log(); }

pid_t Browser::process_group() const { return impl_->driver.pid(); }

}  // namespace mg::testing
