#include "tests/support/process.h"

#include <dirent.h>
#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <string_view>
#include <thread>

#include "tests/support/wait.h"

extern char** environ;

namespace mg::testing {

// The reader of a pseudo-terminal's master side: everything the child
// writes is appended to `screen` (the terminal's buffer is small; a child
// that nobody reads would block).
struct Process::Terminal {
  int master = -1;
  std::thread reader;
  std::atomic<bool> stop{false};
  std::atomic<bool> ended{false};  // the reader saw end of file (no writer left)
  mutable std::mutex mutex;
  std::string screen;

  void read_loop() {
    char buf[4096];
    while (!stop) {
      pollfd p{master, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;  // EIO: every process has closed the terminal
      std::lock_guard<std::mutex> lock(mutex);
      screen.append(buf, static_cast<std::size_t>(n));
    }
    ended = true;
  }
  // Lets the reader take what the child wrote before it ended (bounded:
  // a process still holding the terminal is ended by stop()).
  void finish() {
    wait_for([this] { return ended.load(); }, 10.0);
    stop = true;
    if (reader.joinable()) reader.join();
  }
  ~Terminal() {
    stop = true;
    if (reader.joinable()) reader.join();
    if (master >= 0) ::close(master);
  }
};

namespace {

constexpr double kKillSeconds = 30.0;  // for SIGKILL to take effect

int decode_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

std::string read_fd(int fd) {
  std::string out;
  char buf[65536];
  off_t at = 0;
  for (;;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return out;
    out.append(buf, static_cast<std::size_t>(n));
    at += n;
  }
}

std::string read_path(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// An anonymous file in memory; with `text` written and the offset back at 0.
int memory_file(const char* name, const std::string& text) {
  const int fd = memfd_create(name, MFD_CLOEXEC);
  if (fd < 0) return -1;
  if (!text.empty() && ::write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
    ::close(fd);
    return -1;
  }
  ::lseek(fd, 0, SEEK_SET);
  return fd;
}

// What execve needs, built before fork: between fork and exec the child
// makes only async-signal-safe calls.
struct ExecImage {
  explicit ExecImage(const ProcessOptions& o) : argv_s(o.argv) {
    for (char** e = environ; *e != nullptr; ++e) {
      const std::string_view entry(*e);
      const std::string_view key = entry.substr(0, entry.find('='));
      bool replaced = false;
      for (const auto& [k, v] : o.env) replaced = replaced || key == k;
      if (!replaced) env_s.emplace_back(entry);
    }
    for (const auto& [k, v] : o.env) env_s.push_back(k + "=" + v);
    for (std::string& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    for (std::string& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
  }
  ExecImage(const ExecImage&) = delete;
  ExecImage& operator=(const ExecImage&) = delete;

  std::vector<std::string> argv_s;
  std::vector<std::string> env_s;
  std::vector<char*> argv;
  std::vector<char*> envp;
};

// Why the child could not exec, sent back over a close-on-exec pipe.
struct ExecFailure {
  int chdir_failed = 0;  // 1: chdir, 0: execve
  int error = 0;
};

// In the child after fork: default signal handling, the working
// directory, then exec. Reports a failure on `report` and exits 127.
[[noreturn]] void exec_child(const ExecImage& image, const char* cwd, int report) {
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  for (int sig : {SIGPIPE, SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGCHLD}) sigaction(sig, &dfl, nullptr);
  ExecFailure failure;
  if (cwd != nullptr && chdir(cwd) != 0) {
    failure = {1, errno};
  } else {
    execve(image.argv[0], image.argv.data(), image.envp.data());
    failure = {0, errno};
  }
  [[maybe_unused]] const ssize_t n = ::write(report, &failure, sizeof failure);
  _exit(127);
}

}  // namespace

Process::Process(ProcessOptions options) : options_(std::move(options)) {
  if (options_.argv.empty()) {
    start_error_ = "no program to run (argv is empty)";
    return;
  }
  if (options_.terminal) {
    start_terminal();
  } else {
    start_plain();
  }
}

Process::~Process() {
  if (started()) stop();
  terminal_.reset();
  if (out_fd_ >= 0) ::close(out_fd_);
  if (err_fd_ >= 0) ::close(err_fd_);
}

namespace {

// Opens where a standard stream goes: the file, else a memory file kept in
// *captured. Returns the descriptor for the child, or -1 with *error set.
int output_fd(const std::string& path, const char* name, int* captured, std::string* error) {
  if (path.empty()) {
    *captured = memory_file(name, "");
    if (*captured < 0) *error = std::string("cannot capture ") + name + ": " + std::strerror(errno);
    return *captured;
  }
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) *error = "cannot create " + path + ": " + std::strerror(errno);
  return fd;
}

// Reads the child's exec report: empty when exec succeeded (the pipe
// closed on exec), else what failed.
std::string exec_report(int report_read, const ProcessOptions& options) {
  ExecFailure failure;
  ssize_t n = 0;
  do {
    n = ::read(report_read, &failure, sizeof failure);
  } while (n < 0 && errno == EINTR);
  ::close(report_read);
  if (n != static_cast<ssize_t>(sizeof failure)) return "";
  if (failure.chdir_failed != 0) {
    return "cannot change to directory " + options.cwd + ": " + std::strerror(failure.error);
  }
  return "cannot run " + options.argv[0] + ": " + std::strerror(failure.error);
}

}  // namespace

void Process::start_plain() {
  const ExecImage image(options_);
  const int in = memory_file("stdin", options_.stdin_text);
  if (in < 0) start_error_ = std::string("cannot make standard input: ") + std::strerror(errno);
  const int out = in < 0 ? -1 : output_fd(options_.stdout_path, "stdout", &out_fd_, &start_error_);
  const int err = out < 0 ? -1 : output_fd(options_.stderr_path, "stderr", &err_fd_, &start_error_);
  int report[2] = {-1, -1};
  if (start_error_.empty() && pipe2(report, O_CLOEXEC) != 0) start_error_ = "pipe2 failed";
  pid_t pid = -1;
  if (start_error_.empty()) {
    const char* cwd = options_.cwd.empty() ? nullptr : options_.cwd.c_str();
    pid = fork();
    if (pid == 0) {
      setpgid(0, 0);
      dup2(in, 0);
      dup2(out, 1);
      dup2(err, 2);
      exec_child(image, cwd, report[1]);
    }
    if (pid < 0) start_error_ = std::string("fork failed: ") + std::strerror(errno);
  }
  // Closes the child's ends (captured outputs stay open for out()/err()).
  for (int fd : {in, report[1], out == out_fd_ ? -1 : out, err == err_fd_ ? -1 : err}) {
    if (fd >= 0) ::close(fd);
  }
  if (pid <= 0) {
    if (report[0] >= 0) ::close(report[0]);
    return;
  }
  setpgid(pid, pid);  // also here, so the group exists before the child runs
  started_or_reaped(pid, report[0]);
}

void Process::start_terminal() {
  const ExecImage image(options_);
  int report[2] = {-1, -1};
  if (pipe2(report, O_CLOEXEC) != 0) {
    start_error_ = "pipe2 failed";
    return;
  }
  winsize ws{};
  ws.ws_col = 120;
  ws.ws_row = 40;
  int master = -1;
  const char* cwd = options_.cwd.empty() ? nullptr : options_.cwd.c_str();
  // forkpty makes the child a session leader, hence a process group leader.
  const pid_t pid = forkpty(&master, nullptr, nullptr, &ws);
  if (pid == 0) exec_child(image, cwd, report[1]);
  ::close(report[1]);
  if (pid < 0) {
    start_error_ = std::string("forkpty failed: ") + std::strerror(errno);
    ::close(report[0]);
    return;
  }
  terminal_ = std::make_unique<Terminal>();
  terminal_->master = master;
  terminal_->reader = std::thread([t = terminal_.get()] { t->read_loop(); });
  started_or_reaped(pid, report[0]);
}

void Process::started_or_reaped(pid_t pid, int report_read) {
  start_error_ = exec_report(report_read, options_);
  if (start_error_.empty()) {
    pid_ = pid;
    return;
  }
  int status = 0;
  waitpid(pid, &status, 0);
}

bool Process::running() {
  if (!started() || status_) return false;
  int status = 0;
  if (waitpid(pid_, &status, WNOHANG) != pid_) return true;
  status_ = decode_status(status);
  if (terminal_) terminal_->finish();
  return false;
}

void Process::signal(int sig) const {
  if (started() && !status_) ::kill(pid_, sig);
}

void Process::signal_group(int sig) const {
  if (started() && !status_) ::kill(-pid_, sig);
}

std::optional<int> Process::wait(double timeout_s) {
  if (!started()) return -1;
  wait_for([this] { return !running(); }, timeout_s);
  return status_;
}

Process::Finished Process::finish(double timeout_s) {
  if (const std::optional<int> status = wait(timeout_s)) return {*status, false};
  return {stop(), true};
}

int Process::stop() {
  if (!started()) return -1;
  // The group id stays this group's while the leader is not reaped (or
  // while any member lives), so the signals reach no other process.
  const auto gone = [this] { return live_group_members(pid_).empty(); };
  if (!gone()) {
    ::kill(-pid_, SIGTERM);
    ::kill(-pid_, SIGCONT);
    if (!wait_for(gone, options_.stop_grace_s)) {
      ::kill(-pid_, SIGKILL);
      wait_for(gone, kKillSeconds);
    }
  }
  if (!status_) {
    int status = 0;
    while (waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    status_ = decode_status(status);
    if (terminal_) terminal_->finish();
  }
  return *status_;
}

std::string Process::out() const {
  if (terminal_) {
    std::lock_guard<std::mutex> lock(terminal_->mutex);
    return terminal_->screen;
  }
  return out_fd_ >= 0 ? read_fd(out_fd_) : read_path(options_.stdout_path);
}

std::string Process::err() const {
  if (terminal_) return "";
  return err_fd_ >= 0 ? read_fd(err_fd_) : read_path(options_.stderr_path);
}

std::vector<pid_t> live_group_members(pid_t pgid) {
  std::vector<pid_t> out;
  DIR* proc = opendir("/proc");
  if (proc == nullptr) return out;
  while (const dirent* e = readdir(proc)) {
    char* end = nullptr;
    const long pid = std::strtol(e->d_name, &end, 10);
    if (pid <= 0 || *end != '\0') continue;
    // read(2), not a stream: a process that exits while its file is read
    // makes the read fail with ESRCH, which std::filebuf throws.
    const int fd = ::open((std::string("/proc/") + e->d_name + "/stat").c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) continue;
    const std::string stat = read_fd(fd);
    ::close(fd);
    // "pid (comm) state ppid pgrp ...": comm may hold any character.
    const std::size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(stat.substr(close + 1));
    char state = 0;
    long ppid = 0;
    long pgrp = 0;
    rest >> state >> ppid >> pgrp;
    if (rest && pgrp == pgid && state != 'Z' && state != 'X') out.push_back(static_cast<pid_t>(pid));
  }
  closedir(proc);
  return out;
}

}  // namespace mg::testing
