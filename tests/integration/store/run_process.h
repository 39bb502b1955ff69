// A `morphogrid` child process (the MG_CLI binary) with extra environment
// variables, its output in files; killed if still running when destroyed.
// And a few read-only looks into a database from the test process.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mg::testing {

class RunProcess {
 public:
  RunProcess(const std::vector<std::string>& args, const std::vector<std::pair<std::string, std::string>>& env,
             const std::string& dir, const std::string& name);
  ~RunProcess();
  RunProcess(const RunProcess&) = delete;
  RunProcess& operator=(const RunProcess&) = delete;

  bool started() const { return pid_ > 0; }
  void signal(int sig) const;
  // Exit status, or 128 + signal number; nullopt if still running after timeout_s.
  std::optional<int> wait(double timeout_s);
  std::string out() const;
  std::string err() const;

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string out_path_;
  std::string err_path_;
};

// Polls `cond` every 5 ms until it holds (true) or timeout_s passes (false).
bool wait_until(const std::function<bool()>& cond, double timeout_s);

std::string read_file(const std::string& path);
void write_file(const std::string& path, const std::string& text);

// A single integer from a query on `db` opened read-only; nullopt when the
// file or the table does not exist yet.
std::optional<std::int64_t> query_int(const std::string& db, const std::string& sql);
// PRAGMA integrity_check on a read-write connection (which also recovers
// the WAL of a killed writer): "ok" or the first problem.
std::string integrity_check(const std::string& db);
// Runs SQL that changes the database (to age it on purpose).
void exec_sql(const std::string& db, const std::string& sql);

}  // namespace mg::testing
