#include "tests/support/chromium.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace mg::testing {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

struct ProcessRun {
  bool exited_ok = false;
  std::string out;
  std::string err;
  std::string note;  // why it did not exit 0
};

// Runs `args` in a process group of its own with stdout and stderr in
// files under `dir`; kills the whole group after `limit`.
ProcessRun run_process(const std::vector<std::string>& args, const std::string& dir,
                       std::chrono::milliseconds limit) {
  const std::string out_path = dir + "/stdout";
  const std::string err_path = dir + "/stderr";
  ProcessRun run;
  const pid_t pid = fork();
  if (pid < 0) {
    run.note = "fork failed";
    return run;
  }
  if (pid == 0) {
    setpgid(0, 0);
    const int out = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int null_in = open("/dev/null", O_RDONLY);
    if (out < 0 || err < 0 || null_in < 0) _exit(126);
    dup2(null_in, 0);
    dup2(out, 1);
    dup2(err, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  setpgid(pid, pid);
  const auto deadline = std::chrono::steady_clock::now() + limit;
  int status = 0;
  bool done = false;
  while (!done) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) {
      done = true;
    } else if (std::chrono::steady_clock::now() > deadline) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      run.note = "killed after " + std::to_string(limit.count()) + " ms";
      break;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  // Chromium's helper processes share the group; none may outlive the run.
  kill(-pid, SIGKILL);
  if (done) {
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
      run.exited_ok = true;
    } else if (WIFEXITED(status)) {
      run.note = "exit status " + std::to_string(WEXITSTATUS(status));
    } else if (WIFSIGNALED(status)) {
      run.note = "killed by signal " + std::to_string(WTERMSIG(status));
    }
  }
  run.out = read_file(out_path);
  run.err = read_file(err_path);
  return run;
}

// The console messages in Chromium's stderr log:
//   [pid:tid:date:INFO:CONSOLE:12] "message", source: file:///x.html (12)
std::vector<std::string> console_messages(const std::string& log) {
  std::vector<std::string> out;
  std::istringstream lines(log);
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t tag = line.find(":CONSOLE");
    if (tag == std::string::npos) continue;
    const std::size_t open = line.find("] ", tag);
    if (open == std::string::npos) continue;
    out.push_back(line.substr(open + 2));
  }
  return out;
}

// Only the quoted message counts, not the ", source: URL (line)" after it.
bool reads_as_error(const std::string& message) {
  const std::size_t source = message.rfind("\", source: ");
  const std::string m = lower(source == std::string::npos ? message : message.substr(0, source));
  for (const char* word : {"uncaught", "error", "failed", "exception", "webgl: invalid"}) {
    if (m.find(word) != std::string::npos) return true;
  }
  return false;
}

std::vector<std::string> common_flags(const std::string& chromium, const std::string& profile,
                                      int budget_ms) {
  return {chromium,
          "--headless",
          "--no-sandbox",
          "--disable-gpu",
          "--enable-unsafe-swiftshader",
          "--disable-background-networking",
          "--no-first-run",
          "--no-default-browser-check",
          "--disable-extensions",
          "--allow-file-access-from-files",
          "--user-data-dir=" + profile,
          "--enable-logging=stderr",
          "--v=0",
          "--virtual-time-budget=" + std::to_string(budget_ms)};
}

bool executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

}  // namespace

std::optional<std::string> find_chromium() {
  if (const char* env = std::getenv("MG_CHROMIUM"); env != nullptr && *env != '\0') {
    if (executable(env)) return std::string(env);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::istringstream dirs(path);
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    for (const char* name : {"chromium", "chromium-browser"}) {
      const std::string candidate = dir + "/" + name;
      if (executable(candidate)) return candidate;
    }
  }
  return std::nullopt;
}

BrowserRun run_chromium(const std::string& url, int virtual_time_budget_ms,
                        const std::string& screenshot_png) {
  BrowserRun result;
  const std::optional<std::string> chromium = find_chromium();
  if (!chromium) {
    result.log = "no chromium on PATH (set MG_CHROMIUM)";
    return result;
  }
  std::string tmpl = (std::filesystem::temp_directory_path() / "mg-chromium-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) {
    result.log = "mkdtemp failed";
    return result;
  }
  const std::string work = tmpl;
  const auto limit = std::chrono::milliseconds(virtual_time_budget_ms + 60000);

  auto dom_args = common_flags(*chromium, work + "/profile-dom", virtual_time_budget_ms);
  dom_args.push_back("--dump-dom");
  dom_args.push_back(url);
  ProcessRun dom = run_process(dom_args, work, limit);
  result.ok = dom.exited_ok && !dom.out.empty();
  result.dom = dom.out;
  result.log = "--dump-dom run: " + (dom.exited_ok ? std::string("exit 0") : dom.note) + "\n" + dom.err;
  result.console_messages = console_messages(dom.err);

  if (!screenshot_png.empty()) {
    auto shot_args = common_flags(*chromium, work + "/profile-shot", virtual_time_budget_ms);
    shot_args.push_back("--window-size=1280,800");
    shot_args.push_back("--hide-scrollbars");
    shot_args.push_back("--screenshot=" + screenshot_png);
    shot_args.push_back(url);
    std::error_code ec;
    std::filesystem::remove(screenshot_png, ec);
    ProcessRun shot = run_process(shot_args, work, limit);
    const bool written = std::filesystem::exists(screenshot_png, ec);
    result.ok = result.ok && shot.exited_ok && written;
    result.log += "\n--screenshot run: " + (shot.exited_ok ? std::string("exit 0") : shot.note) +
                  (written ? "" : ", no screenshot written") + "\n" + shot.err;
    for (std::string& m : console_messages(shot.err)) result.console_messages.push_back(std::move(m));
  }
  for (const std::string& m : result.console_messages) {
    if (reads_as_error(m)) result.console_errors.push_back(m);
  }
  std::error_code ec;
  std::filesystem::remove_all(work, ec);
  return result;
}

std::string artifact_path(const std::string& name) {
  std::string dir;
  if (const char* env = std::getenv("MG_ARTIFACT_DIR"); env != nullptr && *env != '\0') {
    dir = env;
  } else {
    dir = std::string(MG_BINARY_DIR) + "/test-artifacts";
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return dir + "/" + name;
}

std::string file_url(const std::string& path) {
  return "file://" + std::filesystem::absolute(path).string();
}

}  // namespace mg::testing
