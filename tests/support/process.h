// A child process for tests: argv, environment additions, working
// directory, standard output and error in files or captured, or all three
// standard streams on a pseudo-terminal. The child runs in a process group
// of its own (its leader), so one signal reaches every process it starts.
//
// Ending: stop() (and the destructor, and finish() at its deadline) send
// SIGTERM (and SIGCONT, so a stopped group sees it) to the whole group,
// give the group stop_grace_s to be gone, then SIGKILL whatever is left of
// it, and reap the child. A failing test therefore leaves no process
// behind, even one that ignores SIGTERM.
//
// Errors: a child that cannot be started (no such program, a working
// directory or output file that cannot be opened) is not running;
// started() is false and start_error() says what failed, naming the path.
//
// Thread rules: one thread uses a Process. In terminal mode a reader
// thread of the Process drains the terminal into a buffer; out() may be
// called at any time.
#pragma once

#include <sys/types.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mg::testing {

using EnvAdditions = std::vector<std::pair<std::string, std::string>>;

struct ProcessOptions {
  // argv[0] is the program's path (not looked up in PATH). REQUIRES: not empty.
  std::vector<std::string> argv;
  // Set in the child on top of (replacing) the test process's environment.
  EnvAdditions env;
  // The child's working directory; empty: the test process's.
  std::string cwd;
  // The child's standard input, then end of file.
  std::string stdin_text;
  // Files for standard output and error (created or truncated); empty:
  // captured in memory, read with out() and err().
  std::string stdout_path;
  std::string stderr_path;
  // Standard input, output and error on a pseudo-terminal of 120x40
  // characters; out() is what the child wrote to it, err() is empty, and
  // stdin_text, stdout_path and stderr_path are not used.
  bool terminal = false;
  // Seconds between SIGTERM and SIGKILL when the group is ended.
  double stop_grace_s = 5.0;
};

class Process {
 public:
  explicit Process(ProcessOptions options);
  // Ends the group if the child is still running (stop()).
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  bool started() const { return pid_ > 0; }
  const std::string& start_error() const { return start_error_; }
  // The child's process id, also its process group's id; -1 if not started.
  pid_t pid() const { return pid_; }

  // Whether the child has not exited yet (reaps it when it has).
  bool running();
  // To the child only, or to its whole process group. Nothing once it has
  // been reaped.
  void signal(int sig) const;
  void signal_group(int sig) const;

  // Waits up to timeout_s for the child to exit: its exit status, or 128 +
  // the signal that ended it; nullopt if it still runs (it is left
  // running). -1 if it never started.
  std::optional<int> wait(double timeout_s);
  // wait(timeout_s); if it still runs then, ends the group (stop()).
  struct Finished {
    int status = -1;         // as wait(); after a timeout, how stop() ended it
    bool timed_out = false;  // the deadline passed and the group was ended
  };
  Finished finish(double timeout_s);
  // Ends the whole group as described at the top; returns the status.
  int stop();

  // What the child wrote so far to standard output / error (captured, from
  // the files, or from the terminal).
  std::string out() const;
  std::string err() const;

 private:
  struct Terminal;

  void start_plain();
  void start_terminal();
  // After fork: the child runs (pid_ is set) when it reported no exec
  // failure on `report_read`, else it is reaped and start_error_ says why.
  void started_or_reaped(pid_t pid, int report_read);

  ProcessOptions options_;
  pid_t pid_ = -1;
  std::optional<int> status_;
  std::string start_error_;
  int out_fd_ = -1;  // captured standard output (a memory file), else -1
  int err_fd_ = -1;
  std::unique_ptr<Terminal> terminal_;
};

// Processes of process group `pgid` that have not exited (zombies are not
// counted), from /proc.
std::vector<pid_t> live_group_members(pid_t pgid);

}  // namespace mg::testing
