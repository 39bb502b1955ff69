// The restart machinery of `morphogrid run` without DDS or a database:
// supervise() restarts a child that dies by a signal, with a growing
// backoff, up to its budget, and passes a clean exit status through;
// RestartLedger's counts are shared with forked children; LocalWorkers
// restarts a worker killed by a signal, with a growing backoff, and gives
// up after max_restarts, naming the signal (a stand-in worker: a shell
// script that kills itself).
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coordinator/service/local_workers.h"
#include "coordinator/service/stop_signals.h"
#include "coordinator/service/supervisor.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"

namespace mg::coordinator {
namespace {

using Clock = std::chrono::steady_clock;

void no_core_files() {
  const rlimit none{0, 0};
  setrlimit(RLIMIT_CORE, &none);
}

// Dies of `sig` with its default action, even where a handler for it is
// installed (AddressSanitizer's for SIGSEGV and SIGBUS would turn the
// crash into an exit with status 1).
void crash(int sig) {
  signal(sig, SIG_DFL);
  raise(sig);
}

int killed_by(int sig) {
  const pid_t pid = fork();
  if (pid == 0) {
    crash(sig);
    _exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

SupervisorOptions quick(int max_restarts) {
  SupervisorOptions o;
  o.max_restarts = max_restarts;
  o.first_backoff_s = 0.02;
  o.max_backoff_s = 0.05;
  return o;
}

TEST(RestartSummary, CountsRestartsAndCausesInTheDocumentedForm) {
  RestartCounts c;
  EXPECT_EQ(restart_summary(c), "restarts: coordinator 0, workers 0");
  c.coordinator_restarts = 1;
  c.coordinator_deaths[SIGSEGV] = 1;
  c.worker_restarts = 3;
  c.worker_deaths[SIGKILL] = 1;
  c.worker_deaths[SIGSEGV] = 1;
  c.worker_deaths[0] = 1;
  EXPECT_EQ(restart_summary(c), "restarts: coordinator 1 (SIGSEGV x1), workers 3 (SIGKILL x1, SIGSEGV x1, exit x1)");
  EXPECT_EQ(death_text(killed_by(SIGABRT)), "SIGABRT");
}

TEST(RestartLedger, ChildrenCountIntoTheSameLedger) {
  no_core_files();
  auto ledger = RestartLedger::create();
  ASSERT_NE(ledger, nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    ledger->worker_died(killed_by(SIGKILL), true);
    ledger->coordinator_died(killed_by(SIGBUS), false);
    _exit(0);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_EQ(status, 0);
  EXPECT_EQ(restart_summary(ledger->counts()), "restarts: coordinator 0 (SIGBUS x1), workers 1 (SIGKILL x1)");
}

TEST(Supervise, RestartsACrashingChildUntilItExitsAndPassesItsStatusThrough) {
  no_core_files();
  StopSignals signals;
  ASSERT_TRUE(signals.ok());
  auto ledger = RestartLedger::create();
  std::vector<std::string> said;
  // Crashes twice (SIGSEGV, then SIGABRT), then exits 3.
  const int status = supervise(
      [&] {
        const int before = ledger->counts().coordinator_restarts;
        if (before == 0) crash(SIGSEGV);
        if (before == 1) crash(SIGABRT);
        return 3;
      },
      signals, *ledger, quick(5), [&](const std::string& line) { said.push_back(line); });
  EXPECT_EQ(status, 3);
  ASSERT_EQ(said.size(), 2u);
  EXPECT_EQ(said[0], "run: coordinator died (SIGSEGV); restarting (1 of 5) in 0.02 s, resuming from the database");
  EXPECT_EQ(said[1], "run: coordinator died (SIGABRT); restarting (2 of 5) in 0.04 s, resuming from the database");
  EXPECT_EQ(restart_summary(ledger->counts()), "restarts: coordinator 2 (SIGABRT x1, SIGSEGV x1), workers 0");
}

TEST(Supervise, AChildThatAlwaysCrashesEndsWithTheFailureStatusAfterTheBudget) {
  no_core_files();
  StopSignals signals;
  auto ledger = RestartLedger::create();
  std::vector<std::string> said;
  SupervisorOptions o = quick(3);
  o.exit_failure = 7;
  const auto start = Clock::now();
  const int status = supervise([] { return crash(SIGSEGV), 0; }, signals, *ledger, o,
                               [&](const std::string& line) { said.push_back(line); });
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_EQ(status, 7);
  ASSERT_EQ(said.size(), 4u);
  EXPECT_EQ(said[3].rfind("run: coordinator died (SIGSEGV) after 3 restarts (--max-restarts 3); giving up.", 0), 0u)
      << said[3];
  EXPECT_EQ(restart_summary(ledger->counts()), "restarts: coordinator 3 (SIGSEGV x4), workers 0");
  EXPECT_GE(seconds, 0.02 + 0.04 + 0.05) << "the backoffs, doubling up to their cap";
}

TEST(Supervise, NoRestartsAllowedMeansTheFirstCrashEndsIt) {
  no_core_files();
  StopSignals signals;
  auto ledger = RestartLedger::create();
  std::vector<std::string> said;
  EXPECT_EQ(supervise([] { return crash(SIGBUS), 0; }, signals, *ledger, quick(0),
                      [&](const std::string& line) { said.push_back(line); }),
            1);
  ASSERT_EQ(said.size(), 1u);
  EXPECT_NE(said[0].find("died (SIGBUS) after 0 restarts (--max-restarts 0)"), std::string::npos) << said[0];
}

// A stand-in for `morphogrid worker`: a script that kills itself.
std::string self_killing_worker(const testing::TestDir& dir, const char* signal_name) {
  const std::string path = dir.file("worker.sh");
  testing::write_file(path, std::string("#!/bin/sh\nkill -") + signal_name + " $$\n");
  chmod(path.c_str(), 0755);
  return path;
}

struct Death {
  int status;
  int restarts;
  bool restarted;
  Clock::time_point when;
};

TEST(LocalWorkers, AWorkerKilledByASignalIsRestartedWithAGrowingBackoffUpToItsBudget) {
  no_core_files();
  const testing::TestDir dir("workers");
  LocalWorkerOptions o;
  o.count = 1;
  o.max_restarts = 4;
  o.first_backoff_s = 0.05;
  o.max_backoff_s = 0.1;
  o.exe = self_killing_worker(dir, "SEGV");
  std::vector<Death> deaths;
  o.on_death = [&](const std::string& name, int status, int restarts, bool restarted) {
    EXPECT_EQ(name, "local-1");
    deaths.push_back({status, restarts, restarted, Clock::now()});
  };
  auto workers = LocalWorkers::start(make_local_session(7), o);
  ASSERT_TRUE(workers.ok()) << workers.status().message();
  Status s = Status::ok();
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (s.is_ok() && Clock::now() < deadline) {
    s = (*workers)->check();
    usleep(2000);
  }
  ASSERT_FALSE(s.is_ok()) << "the budget was not used up within 30 s";
  EXPECT_EQ(s.message(), "local worker local-1 ended (SIGSEGV) after 4 restarts");
  ASSERT_EQ(deaths.size(), 5u);
  for (std::size_t i = 0; i < deaths.size(); ++i) {
    EXPECT_TRUE(WIFSIGNALED(deaths[i].status) && WTERMSIG(deaths[i].status) == SIGSEGV);
    EXPECT_EQ(deaths[i].restarted, i < 4);
    EXPECT_EQ(deaths[i].restarts, static_cast<int>(std::min<std::size_t>(i + 1, 4)));
  }
  // Between a death and the next one lies at least the backoff of that
  // restart: 0.05, 0.1, then the cap 0.1.
  const double backoff[] = {0.05, 0.1, 0.1, 0.1};
  for (std::size_t i = 0; i + 1 < deaths.size(); ++i) {
    EXPECT_GE(std::chrono::duration<double>(deaths[i + 1].when - deaths[i].when).count(), backoff[i]) << i;
  }
  EXPECT_EQ((*workers)->restarts(), 4);
  (*workers)->stop();
}

}  // namespace
}  // namespace mg::coordinator
