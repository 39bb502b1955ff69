#include "tests/integration/run/supervised_run.h"

#include <dirent.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "coordinator/store/store.h"
#include "tests/integration/runtime/child_process.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

const std::string& long_smoke(int tournaments) {
  static const TestDir dir("topology");
  static std::map<int, std::string> paths;
  auto [at, inserted] = paths.try_emplace(tournaments);
  if (inserted) {
    at->second = dir.file("smoke" + std::to_string(tournaments) + ".toml");
    const std::string smoke = read_file(source_dir() + "/experiments/smoke.toml");
    write_file(at->second, replace_once(smoke, "population = 12\ntournaments = 24\ntournament_size",
                                        "population = 12\ntournaments = " + std::to_string(tournaments) +
                                            "\ntournament_size"));
  }
  return at->second;
}

const std::string& undisturbed_digest(const std::string& topology) {
  static std::map<std::string, std::string> digests;
  auto [at, inserted] = digests.try_emplace(topology);
  if (inserted) {
    const TestDir tmp("reference");
    Child run({"run", topology, "--db", tmp.path() + "/ref.db", "--workers", "0", "--quiet", "--no-figures"},
              tmp.path(), "ref");
    EXPECT_EQ(run.wait(120.0), std::optional<int>(0)) << run.err();
    at->second = digest_of(tmp.path() + "/ref.db", tmp.path());
  }
  return at->second;
}

std::string digest_of(const std::string& db, const std::string& dir) {
  Child d({"digest", "--db", db}, dir, "digest");
  EXPECT_EQ(d.wait(60.0), std::optional<int>(0)) << d.err();
  return trimmed(d.out());
}

std::int64_t rounds_in(const std::string& db) {
  auto store = coordinator::Store::open(db, coordinator::Store::Mode::kReadOnly);
  if (!store.ok()) return 0;
  auto n = (*store)->count_rows("rounds");
  return n.ok() ? *n : 0;
}

std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return out;
  while (dirent* e = readdir(proc)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0) continue;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const std::size_t close = text.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(text.substr(close + 2));
    char state = 0;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && state != 'Z') out.push_back(pid);
  }
  closedir(proc);
  return out;
}

std::optional<pid_t> coordinator_of(const Process& run) {
  const std::vector<pid_t> c = children_of(run.pid());
  if (c.size() != 1) return std::nullopt;
  return c.front();
}

namespace {

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return out;
  while (dirent* e = readdir(d)) {
    if (e->d_name[0] != '.') out.emplace_back(e->d_name);
  }
  closedir(d);
  return out;
}

}  // namespace

std::size_t thread_count(pid_t pid) { return entries("/proc/" + std::to_string(pid) + "/task").size(); }

std::size_t socket_count(pid_t pid) {
  const std::string fds = "/proc/" + std::to_string(pid) + "/fd/";
  std::size_t n = 0;
  for (const std::string& fd : entries(fds)) {
    char target[256] = {};
    const ssize_t len = readlink((fds + fd).c_str(), target, sizeof target - 1);
    if (len > 0 && std::string(target, static_cast<std::size_t>(len)).rfind("socket:", 0) == 0) ++n;
  }
  return n;
}

std::size_t count_of(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

void no_core_files() {
  const rlimit none{0, 0};
  setrlimit(RLIMIT_CORE, &none);
}

}  // namespace mg::testing
