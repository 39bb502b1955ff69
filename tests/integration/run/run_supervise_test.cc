// The supervision of `morphogrid run` (docs/cli.md "run", coordinator/
// service/supervisor.h), end to end on experiments/smoke.toml with local
// workers (tests/integration/run/supervised_run.h): a coordinator child killed by SIGSEGV mid-run is started again
// and resumes from the database, local workers killed by SIGKILL and
// SIGSEGV are started again, and the run ends with the digest of an
// undisturbed run and a summary that counts the restarts; SIGINT is still
// a clean stop (exit 130, not a crash) and the run resumes to the same
// digest; a coordinator that crashes at every start (the test hook
// MG_TEST_CRASH_IN_COMMIT) uses up --max-restarts and the run exits 1
// naming the signal.
// Waits are for the database, the output and /proc, each with a deadline.
#include <signal.h>

#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/run/supervised_run.h"
#include "tests/integration/runtime/child_process.h"

namespace mg::testing {
namespace {

constexpr double kRunTimeout = 120.0;

const std::string& topology() { return long_smoke(48); }
const std::string& reference_digest() { return undisturbed_digest(topology()); }

// Kills one local worker of coordinator `coordinator` with `sig` and waits
// until the coordinator has started a new one (its announcement on stderr).
void kill_a_worker_and_see_it_restarted(Child& run, pid_t coordinator, int sig, const std::string& name) {
  std::vector<pid_t> workers;
  ASSERT_TRUE(wait_for([&] { return (workers = children_of(coordinator)).size() == 2 || !run.running(); }, 30.0));
  ASSERT_TRUE(run.running()) << "the run ended before a worker was killed\n" << run.err();
  const std::size_t before = count_of(run.err(), "run: local worker ");
  ASSERT_EQ(kill(workers.front(), sig), 0);
  const std::string said = "died (" + name + "); restarting it";
  ASSERT_TRUE(wait_for([&] { return count_of(run.err(), said) > 0 && count_of(run.err(), "run: local worker ") > before; },
                       30.0))
      << run.err();
  // The worker is started again after its backoff (0.25 s): the
  // coordinator has two workers again, the new one among them.
  EXPECT_TRUE(wait_for(
      [&] {
        const std::vector<pid_t> now = children_of(coordinator);
        return now.size() == 2 && now != workers;
      },
      30.0))
      << run.err();
}

TEST(RunSupervise, CrashedCoordinatorAndWorkersAreRestartedAndTheDigestIsUndisturbed) {
  no_core_files();
  const std::string reference = reference_digest();
  const TestDir tmp("crash");
  const std::string db = tmp.path() + "/crash.db";
  Child run({"run", topology(), "--db", db, "--workers", "2"}, tmp.path(), "crash");
  ASSERT_TRUE(run.started());
  std::optional<pid_t> first;
  ASSERT_TRUE(wait_for([&] { return (first = coordinator_of(run)).has_value() || !run.running(); }, 30.0));
  ASSERT_TRUE(first.has_value()) << run.err();
  kill_a_worker_and_see_it_restarted(run, *first, SIGKILL, "SIGKILL");
  // The supervisor has one thread and no socket: no DDS participant, so
  // nothing on the network reaches it. (Its coordinator has both.)
  EXPECT_EQ(thread_count(run.pid()), 1u);
  EXPECT_EQ(socket_count(run.pid()), 0u);
  EXPECT_GT(thread_count(*first), 1u);
  EXPECT_GT(socket_count(*first), 0u);

  // The coordinator crashes after some committed rounds.
  ASSERT_TRUE(wait_for([&] { return rounds_in(db) >= 6 || !run.running(); }, 60.0));
  ASSERT_TRUE(run.running()) << "the run ended before the coordinator was killed\n" << run.err();
  ASSERT_EQ(kill(*first, SIGSEGV), 0);
  ASSERT_TRUE(wait_for([&] { return run.err().find("run: coordinator died (SIGSEGV); restarting (1 of 5)") !=
                                        std::string::npos; },
                       30.0))
      << run.err();
  std::optional<pid_t> second;
  ASSERT_TRUE(wait_for(
      [&] { return ((second = coordinator_of(run)).has_value() && *second != *first) || !run.running(); }, 30.0));
  ASSERT_TRUE(second.has_value() && *second != *first) << run.err();
  kill_a_worker_and_see_it_restarted(run, *second, SIGSEGV, "SIGSEGV");

  ASSERT_EQ(run.wait(kRunTimeout), std::optional<int>(0)) << run.err();
  const std::string out = run.out();
  EXPECT_NE(out.find("resuming experiment 1"), std::string::npos) << out;
  EXPECT_NE(out.find("experiment 1 \"smoke\": finished"), std::string::npos) << out;
  EXPECT_NE(out.find("restarts: coordinator 1 (SIGSEGV x1), workers 2 (SIGKILL x1, SIGSEGV x1)\n"), std::string::npos)
      << out;
  EXPECT_EQ(count_of(out, "restarts: "), 1u) << "one summary, from the last coordinator\n" << out;
  // Each coordinator announced its own session.
  EXPECT_EQ(count_of(run.err(), "local workers on loopback DDS domain"), 2u) << run.err();
  EXPECT_EQ(digest_of(db, tmp.path()), reference);
}

TEST(RunSupervise, SigintIsACleanStopNotACrashAndTheRunResumes) {
  const std::string reference = reference_digest();
  const TestDir tmp("sigint");
  const std::string db = tmp.path() + "/int.db";
  const std::vector<std::string> args = {"run", topology(), "--db", db, "--workers", "2"};
  {
    Child run(args, tmp.path(), "interrupted");
    ASSERT_TRUE(wait_for([&] { return rounds_in(db) >= 4 || !run.running(); }, 60.0));
    ASSERT_TRUE(run.running()) << "the run ended before the signal\n" << run.err();
    const std::optional<pid_t> coordinator = coordinator_of(run);
    ASSERT_TRUE(coordinator.has_value());
    run.signal_group(SIGINT);  // as Ctrl-C on a terminal: the supervisor and the coordinator
    ASSERT_EQ(run.wait(60.0), std::optional<int>(130)) << run.err();
    EXPECT_NE(run.out().find("stopped by SIGINT after the latest commit; run the same command to resume"),
              std::string::npos)
        << run.out();
    EXPECT_NE(run.out().find("restarts: coordinator 0, workers 0\n"), std::string::npos) << run.out();
    EXPECT_EQ(run.err().find("coordinator died"), std::string::npos) << run.err();
    EXPECT_TRUE(wait_for([&] { return children_of(*coordinator).empty(); }, 10.0)) << "workers outlived the run";
  }
  {
    // SIGTERM sent to the coordinator itself is a clean stop too.
    Child run(args, tmp.path(), "terminated");
    std::optional<pid_t> coordinator;
    const std::int64_t before = rounds_in(db);
    ASSERT_TRUE(wait_for([&] { return (rounds_in(db) > before && (coordinator = coordinator_of(run)).has_value()) ||
                                      !run.running(); },
                         60.0));
    ASSERT_TRUE(run.running() && coordinator.has_value()) << "the run ended before the signal\n" << run.err();
    ASSERT_EQ(kill(*coordinator, SIGTERM), 0);
    ASSERT_EQ(run.wait(60.0), std::optional<int>(130)) << run.err();
    EXPECT_NE(run.out().find("stopped by SIGTERM after the latest commit"), std::string::npos) << run.out();
    EXPECT_EQ(run.err().find("coordinator died"), std::string::npos) << run.err();
  }
  Child again(args, tmp.path(), "resumed");
  ASSERT_EQ(again.wait(kRunTimeout), std::optional<int>(0)) << again.err();
  EXPECT_NE(again.out().find("resuming experiment 1"), std::string::npos) << again.out();
  EXPECT_EQ(digest_of(db, tmp.path()), reference);
}

TEST(RunSupervise, ACoordinatorThatKeepsCrashingUsesUpTheRestartBudgetAndExitsOne) {
  const TestDir tmp("budget");
  const std::string db = tmp.path() + "/budget.db";
  // Every coordinator process raises SIGSEGV inside its first commit.
  Child run({"run", topology(), "--db", db, "--workers", "1", "--max-restarts", "2"}, tmp.path(), "budget",
            {{"MG_TEST_CRASH_IN_COMMIT", "1"}});
  ASSERT_EQ(run.wait(kRunTimeout), std::optional<int>(1)) << run.err();
  const std::string err = run.err();
  EXPECT_EQ(count_of(err, "crashing inside commit 1"), 3u) << err;
  EXPECT_NE(err.find("run: coordinator died (SIGSEGV); restarting (1 of 2) in 0.5 s, resuming from the database"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("run: coordinator died (SIGSEGV); restarting (2 of 2) in 1 s"), std::string::npos) << err;
  EXPECT_NE(err.find("run: coordinator died (SIGSEGV) after 2 restarts (--max-restarts 2); giving up"),
            std::string::npos)
      << err;
  EXPECT_NE(run.out().find("restarts: coordinator 2 (SIGSEGV x3), workers 0\n"), std::string::npos) << run.out();
  // Nothing past the schema and the experiment's start was committed: no round.
  EXPECT_EQ(rounds_in(db), 0);
  // Without the hook the same command resumes and finishes.
  Child again({"run", topology(), "--db", db, "--workers", "1", "--quiet"}, tmp.path(), "again");
  ASSERT_EQ(again.wait(kRunTimeout), std::optional<int>(0)) << again.err();
  EXPECT_EQ(digest_of(db, tmp.path()), reference_digest());
}

TEST(RunSupervise, BadMaxRestartsIsExitTwo) {
  const TestDir tmp("bad");
  Child run({"run", topology(), "--db", tmp.path() + "/bad.db", "--max-restarts", "-1"}, tmp.path(), "bad");
  ASSERT_EQ(run.wait(30.0), std::optional<int>(2));
  EXPECT_NE(run.err().find("--max-restarts: must be in [0, 1000], got -1"), std::string::npos) << run.err();
  EXPECT_FALSE(std::ifstream(tmp.path() + "/bad.db").good());
}

}  // namespace
}  // namespace mg::testing
