#include "tests/integration/runtime/child_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

extern char** environ;

namespace mg::testing {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

int decode_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

std::string loopback_config_uri() {
  const char* src = std::getenv("MG_SOURCE_DIR");
  // The discovery tag keeps two runs of the tests on one machine (other
  // build trees, other users) apart even where their domain ids are equal.
  return std::string("file://") + (src != nullptr ? src : MG_SOURCE_DIR) +
         "/deploy/dds/loopback.xml,<Discovery><Tag>mg-test-" + std::to_string(getpid()) + "</Tag></Discovery>";
}

TestDir::TestDir(const std::string& tag) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info != nullptr ? info->name() : "test") + "-" + tag;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mg-runtime-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  path_ = dir.string();
}

TestDir::~TestDir() {
  if (::testing::Test::HasFailure()) {
    std::fprintf(stderr, "logs kept in %s\n", path_.c_str());
    return;
  }
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

Child::Child(const std::vector<std::string>& args, const std::string& dir, const std::string& name)
    : out_path_(dir + "/" + name + ".out"), err_path_(dir + "/" + name + ".err") {
  const char* cli = std::getenv("MG_CLI");
  if (cli == nullptr) {
    ADD_FAILURE() << "MG_CLI is not set";
    return;
  }
  // Everything the child needs is built before fork: only async-signal-safe
  // calls happen between fork and exec.
  std::vector<std::string> argv_s = {cli};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_s;
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "CYCLONEDDS_URI=", 15) != 0) env_s.emplace_back(*e);
  }
  env_s.push_back("CYCLONEDDS_URI=" + loopback_config_uri());
  std::vector<char*> envp;
  for (std::string& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int out = open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err = open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0 || err < 0) {
    ADD_FAILURE() << "cannot create " << out_path_;
    return;
  }
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    dup2(out, 1);
    dup2(err, 2);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  close(out);
  close(err);
  if (pid < 0) {
    ADD_FAILURE() << "fork failed";
    return;
  }
  setpgid(pid, pid);  // also here, so the group exists before the child runs
  pid_ = pid;
}

Child::~Child() {
  if (pid_ > 0 && !status_) {
    // The whole group (a worker's evaluator processes too), while the
    // unreaped leader keeps the group id ours.
    kill(-pid_, SIGKILL);
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
}

bool Child::running() {
  if (pid_ <= 0 || status_) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == pid_) {
    status_ = decode_status(status);
    return false;
  }
  return true;
}

void Child::signal(int sig) const {
  if (pid_ > 0) kill(pid_, sig);
}

void Child::signal_group(int sig) const {
  if (pid_ > 0 && !status_) kill(-pid_, sig);
}

std::optional<int> Child::wait(double timeout_s) {
  wait_for([&] { return !running(); }, timeout_s);
  return status_;
}

std::string Child::out() const { return slurp(out_path_); }
std::string Child::err() const { return slurp(err_path_); }

bool wait_for(const std::function<bool()>& cond, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    if (cond()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::vector<std::string> lines_with(const std::string& text, const std::string& needle) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(needle) != std::string::npos) out.push_back(line);
  }
  return out;
}

}  // namespace mg::testing
