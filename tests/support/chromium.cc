// The programs a browser test needs, console messages, artifact paths
// (chromium.h). The WebDriver client is in webdriver.cc.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

#include "tests/support/chromium.h"

namespace mg::testing {
namespace {

bool executable(const std::string& path) { return access(path.c_str(), X_OK) == 0; }

std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? std::string(v) : std::string();
}

// $`variable` when set (nullopt unless it is an executable), else the
// first of `names` on PATH.
std::optional<std::string> find_program(const char* variable, std::initializer_list<const char*> names) {
  if (const std::string env = env_or_empty(variable); !env.empty()) {
    if (executable(env)) return env;
    return std::nullopt;
  }
  std::istringstream dirs(env_or_empty("PATH"));
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    for (const char* name : names) {
      const std::string candidate = dir + "/" + name;
      if (executable(candidate)) return candidate;
    }
  }
  return std::nullopt;
}

// Why `program` is not there, naming the variable that points to it.
std::string absent(const char* program, const char* variable, const char* package) {
  if (const std::string env = env_or_empty(variable); !env.empty()) {
    return std::string(variable) + "=" + env + " is not an executable";
  }
  return std::string("no ") + program + " on PATH (Debian package " + package + "; or set " + variable + ")";
}

}  // namespace

bool ConsoleMessage::is_error() const {
  return level == "SEVERE" || text.find("WebGL: INVALID") != std::string::npos ||
         text.find("WebGL: CONTEXT_LOST") != std::string::npos;
}

std::vector<std::string> console_errors(const std::vector<ConsoleMessage>& messages) {
  std::vector<std::string> out;
  for (const ConsoleMessage& m : messages) {
    if (m.is_error()) out.push_back(m.level + " " + m.source + ": " + m.text);
  }
  return out;
}

std::optional<std::string> find_chromium() {
  return find_program("MG_CHROMIUM", {"chromium", "chromium-browser"});
}

std::optional<std::string> find_chromedriver() { return find_program("MG_CHROMEDRIVER", {"chromedriver"}); }

std::optional<std::string> missing_browser() {
  std::string missing;
  if (!find_chromium()) missing = absent("chromium", "MG_CHROMIUM", "chromium");
  if (!find_chromedriver()) {
    missing += (missing.empty() ? "" : "; ") + absent("chromedriver", "MG_CHROMEDRIVER", "chromium-driver");
  }
  if (missing.empty()) return std::nullopt;
  return "browser test needs chromium and chromedriver: " + missing;
}

bool in_ci() { return env_or_empty("CI") == "true"; }

std::string artifact_path(const std::string& name) {
  std::string dir = env_or_empty("MG_ARTIFACT_DIR");
  if (dir.empty()) dir = std::string(MG_BINARY_DIR) + "/test-artifacts";
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return dir + "/" + name;
}

std::string file_url(const std::string& path) {
  return "file://" + std::filesystem::absolute(path).string();
}

std::vector<long> attr_values(const std::string& dom, const std::string& attr) {
  std::vector<long> out;
  const std::regex re(attr + "=\"(-?\\d+)\"");
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), re); it != std::sregex_iterator(); ++it) {
    out.push_back(std::stol((*it)[1]));
  }
  return out;
}

}  // namespace mg::testing
