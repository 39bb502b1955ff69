#include "coordinator/service/supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>
#include <thread>

namespace mg::coordinator {
namespace {

std::string signal_name(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return abbrev != nullptr ? std::string("SIG") + abbrev : "signal " + std::to_string(sig);
}

int cause_of(int wait_status) {
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    if (sig > 0 && sig < kDeathCauses) return sig;
  }
  return 0;
}

std::string causes_text(const std::array<int, kDeathCauses>& deaths) {
  std::string out;
  auto add = [&out](const std::string& what, int n) {
    out += (out.empty() ? "" : ", ") + what + " x" + std::to_string(n);
  };
  for (int sig = 1; sig < kDeathCauses; ++sig) {
    if (deaths[static_cast<std::size_t>(sig)] > 0) add(signal_name(sig), deaths[static_cast<std::size_t>(sig)]);
  }
  if (deaths[0] > 0) add("exit", deaths[0]);
  return out.empty() ? "" : " (" + out + ")";
}

std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2g s", s);
  return text;
}

// Reaps whatever children have ended; true (and `status`) once `pid` is
// among them. The others are orphans of the coordinator (its workers),
// which become the supervisor's when it is PID 1, as in a container.
bool reap(pid_t pid, int& status) {
  bool found = false;
  int st = 0;
  for (pid_t r; (r = ::waitpid(-1, &st, WNOHANG)) > 0;) {
    if (r == pid) {
      status = st;
      found = true;
    }
  }
  return found;
}

// Waits for the child to end, passing every SIGINT/SIGTERM the supervisor
// receives on to it. A pidfd makes the wait event-driven; without one
// (an old kernel) the child is polled every 100 ms.
int wait_for_child(pid_t pid, StopSignals& signals) {
  const int pidfd = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  int status = 0;
  for (;;) {
    if (reap(pid, status)) break;
    pollfd fds[2] = {{signals.fd(), POLLIN, 0}, {pidfd, POLLIN, 0}};
    ::poll(fds, pidfd >= 0 ? 2 : 1, pidfd >= 0 ? -1 : 100);
    if ((fds[0].revents & POLLIN) != 0 && signals.stop_requested()) ::kill(pid, signals.signal_number());
  }
  if (pidfd >= 0) ::close(pidfd);
  return status;
}

// The child: dies with the supervisor, keeps the blocked SIGINT/SIGTERM
// and the StopSignals descriptor (which now reads the child's signals).
[[noreturn]] void run_child(const std::function<int()>& child_main, pid_t supervisor) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != supervisor) ::_exit(1);  // the supervisor died before prctl
  const int status = child_main();
  std::cout.flush();
  std::cerr.flush();
  std::exit(status);
}

}  // namespace

std::string death_text(int wait_status) {
  if (WIFSIGNALED(wait_status)) return signal_name(WTERMSIG(wait_status));
  if (WIFEXITED(wait_status)) return "exit status " + std::to_string(WEXITSTATUS(wait_status));
  return "status " + std::to_string(wait_status);
}

std::string restart_summary(const RestartCounts& c) {
  return "restarts: coordinator " + std::to_string(c.coordinator_restarts) + causes_text(c.coordinator_deaths) +
         ", workers " + std::to_string(c.worker_restarts) + causes_text(c.worker_deaths);
}

std::unique_ptr<RestartLedger> RestartLedger::create() {
  void* memory = ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (memory == MAP_FAILED) return nullptr;
  static_assert(std::atomic<int>::is_always_lock_free, "counters shared between processes");
  return std::unique_ptr<RestartLedger>(new RestartLedger(new (memory) Shared{}));
}

RestartLedger::~RestartLedger() {
  shared_->~Shared();
  ::munmap(shared_, sizeof(Shared));
}

void RestartLedger::coordinator_died(int wait_status, bool restarted) {
  shared_->coordinator_deaths[static_cast<std::size_t>(cause_of(wait_status))].fetch_add(1);
  if (restarted) shared_->coordinator_restarts.fetch_add(1);
}

void RestartLedger::worker_died(int wait_status, bool restarted) {
  shared_->worker_deaths[static_cast<std::size_t>(cause_of(wait_status))].fetch_add(1);
  if (restarted) shared_->worker_restarts.fetch_add(1);
}

RestartCounts RestartLedger::counts() const {
  RestartCounts c;
  c.coordinator_restarts = shared_->coordinator_restarts.load();
  c.worker_restarts = shared_->worker_restarts.load();
  for (std::size_t i = 0; i < c.coordinator_deaths.size(); ++i) {
    c.coordinator_deaths[i] = shared_->coordinator_deaths[i].load();
    c.worker_deaths[i] = shared_->worker_deaths[i].load();
  }
  return c;
}

int supervise(const std::function<int()>& child_main, StopSignals& signals, RestartLedger& ledger,
              const SupervisorOptions& options, const std::function<void(const std::string&)>& say) {
  double backoff = options.first_backoff_s;
  for (int restarts = 0;; ++restarts) {
    // Nothing buffered here may be written twice, by the child as well.
    std::cout.flush();
    std::cerr.flush();
    const pid_t pid = ::fork();
    if (pid < 0) {
      say(std::string("run: cannot start the coordinator process: fork: ") + std::strerror(errno));
      return options.exit_failure;
    }
    if (pid == 0) run_child(child_main, ::getppid());
    const int status = wait_for_child(pid, signals);
    if (!WIFSIGNALED(status)) return WIFEXITED(status) ? WEXITSTATUS(status) : options.exit_failure;
    const std::string how = death_text(status);
    if (signals.stop_requested()) {
      // It was asked to stop; the database holds every commit before.
      ledger.coordinator_died(status, false);
      say("run: coordinator died (" + how + ") while stopping");
      std::cout << "stopped by " << signals.name() << "; run the same command to resume\n";
      return options.exit_stopped;
    }
    if (restarts >= options.max_restarts) {
      ledger.coordinator_died(status, false);
      say("run: coordinator died (" + how + ") after " + std::to_string(restarts) + " restart" +
          (restarts == 1 ? "" : "s") + " (--max-restarts " + std::to_string(options.max_restarts) +
          "); giving up. The database holds every commit before the crash: run the same command to resume");
      std::cout << restart_summary(ledger.counts()) << "\n";
      return options.exit_failure;
    }
    ledger.coordinator_died(status, true);
    say("run: coordinator died (" + how + "); restarting (" + std::to_string(restarts + 1) + " of " +
        std::to_string(options.max_restarts) + ") in " + seconds_text(backoff) + ", resuming from the database");
    if (signals.wait(static_cast<int>(backoff * 1000.0))) {
      std::cout << "stopped by " << signals.name() << " before the restart; run the same command to resume\n";
      return options.exit_stopped;
    }
    backoff = std::min(backoff * 2.0, options.max_backoff_s);
  }
}

bool wait_for_database_unlocked(const std::string& path, double timeout_s) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return true;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool free = false;
  for (;;) {
    free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
    if (free || std::chrono::steady_clock::now() >= deadline) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::close(fd);  // drops the lock again: the coordinator child takes it
  return free;
}

}  // namespace mg::coordinator
