// Child processes for the runtime's integration tests: `morphogrid` (the
// MG_CLI binary) started with the loopback DDS configuration, its standard
// output and error in files, in a process group of its own. A Child that is
// destroyed while running is killed with its whole group, so a failing test
// leaves no process behind.
#pragma once

#include <sys/types.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mg::testing {

// deploy/dds/loopback.xml as a CYCLONEDDS_URI value, with a discovery tag
// unique to this test process.
std::string loopback_config_uri();

// A fresh directory for the calling test's files (logs, databases); removed
// when it goes out of scope unless the test has failed, so a failure leaves
// the logs to read. Declare it before the Children that write into it.
class TestDir {
 public:
  explicit TestDir(const std::string& tag);
  ~TestDir();
  TestDir(const TestDir&) = delete;
  TestDir& operator=(const TestDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

class Child {
 public:
  // Runs MG_CLI with `args`; stdout to <dir>/<name>.out, stderr to
  // <dir>/<name>.err. Fails the test (and returns a Child that is not
  // running) when the process cannot start.
  Child(const std::vector<std::string>& args, const std::string& dir, const std::string& name);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int sig) const;             // to the process only
  void signal_group(int sig) const;       // to its process group (a worker's evaluators too)
  // Exit status (or 128 + signal); nullopt if still running after timeout_s.
  std::optional<int> wait(double timeout_s);
  std::string out() const;
  std::string err() const;

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string out_path_;
  std::string err_path_;
};

// Polls `cond` every 10 ms until it holds (true) or timeout_s passes (false).
bool wait_for(const std::function<bool()>& cond, double timeout_s);

// Lines of `text` containing `needle`.
std::vector<std::string> lines_with(const std::string& text, const std::string& needle);

}  // namespace mg::testing
