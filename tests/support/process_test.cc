// The process launcher: what the child is given (argv, stdin, environment,
// working directory, a terminal), where its output goes, the errors of a
// child that cannot start, and the ending of a whole process group, also
// one that ignores SIGTERM, at a deadline and on destruction.
#include "tests/support/process.h"

#include <signal.h>
#include <stdlib.h>

#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"

namespace mg::testing {
namespace {

constexpr double kDeadline = 60.0;  // only a fault reaches it

ProcessOptions shell(const std::string& script) {
  ProcessOptions o;
  o.argv = {"/bin/sh", "-c", script};
  return o;
}

TEST(Process, CapturesOutputErrorAndTheExitStatus) {
  Process p(shell("echo out; echo err >&2; exit 3"));
  ASSERT_TRUE(p.started()) << p.start_error();
  EXPECT_EQ(p.wait(kDeadline), 3);
  EXPECT_FALSE(p.running());
  EXPECT_EQ(p.out(), "out\n");
  EXPECT_EQ(p.err(), "err\n");
}

TEST(Process, GivesTheChildItsInputEnvironmentAndWorkingDirectory) {
  const TestDir dir;
  ASSERT_EQ(setenv("MG_PROCESS_TEST_OLD", "old", 1), 0);
  ProcessOptions o = shell("cat; echo \"$MG_PROCESS_TEST_NEW\"; env | grep -c '^MG_PROCESS_TEST_OLD='; "
                           "echo \"$MG_PROCESS_TEST_OLD\"; pwd");
  o.stdin_text = "line one\nline two\n";
  o.env = {{"MG_PROCESS_TEST_NEW", "a b"}, {"MG_PROCESS_TEST_OLD", "replaced"}};
  o.cwd = dir.path();
  Process p(std::move(o));
  ASSERT_TRUE(p.started()) << p.start_error();
  EXPECT_EQ(p.wait(kDeadline), 0) << p.err();
  EXPECT_EQ(p.out(), "line one\nline two\na b\n1\nreplaced\n" + dir.path() + "\n");
  unsetenv("MG_PROCESS_TEST_OLD");
}

TEST(Process, WritesToFilesWhenGivenPaths) {
  const TestDir dir;
  ProcessOptions o = shell("echo to-out; echo to-err >&2");
  o.stdout_path = dir.file("child.out");
  o.stderr_path = dir.file("child.err");
  Process p(std::move(o));
  ASSERT_EQ(p.wait(kDeadline), 0);
  EXPECT_EQ(read_file(dir.file("child.out")), "to-out\n");
  EXPECT_EQ(read_file(dir.file("child.err")), "to-err\n");
  EXPECT_EQ(p.out(), "to-out\n");
  EXPECT_EQ(p.err(), "to-err\n");
}

TEST(Process, AChildThatCannotStartSaysWhy) {
  const TestDir dir;
  ProcessOptions missing;
  missing.argv = {dir.file("no-such-program")};
  const Process a(std::move(missing));
  EXPECT_FALSE(a.started());
  EXPECT_NE(a.start_error().find(dir.file("no-such-program")), std::string::npos) << a.start_error();

  ProcessOptions no_dir = shell("true");
  no_dir.cwd = dir.file("no-such-dir");
  const Process b(std::move(no_dir));
  EXPECT_FALSE(b.started());
  EXPECT_NE(b.start_error().find(dir.file("no-such-dir")), std::string::npos) << b.start_error();

  ProcessOptions no_file = shell("true");
  no_file.stdout_path = dir.file("no-such-dir/out");
  const Process c(std::move(no_file));
  EXPECT_FALSE(c.started());
  EXPECT_NE(c.start_error().find(dir.file("no-such-dir/out")), std::string::npos) << c.start_error();

  const Process d{ProcessOptions{}};
  EXPECT_FALSE(d.started());
  EXPECT_FALSE(d.start_error().empty());
}

TEST(Process, WaitLeavesARunningChildRunning) {
  Process p(shell("echo ready; exec sleep 1000"));
  ASSERT_TRUE(wait_for([&] { return p.out() == "ready\n"; }, kDeadline));
  EXPECT_EQ(p.wait(0.0), std::nullopt);
  EXPECT_TRUE(p.running());
  p.signal(SIGTERM);
  EXPECT_EQ(p.wait(kDeadline), 128 + SIGTERM);
}

TEST(Process, ATimedOutChildIsReportedAndItsWholeGroupEnded) {
  // The shell and a background sleep: both in the child's group.
  Process p(shell("sleep 1000 & echo ready; wait"));
  ASSERT_TRUE(wait_for([&] { return p.out() == "ready\n"; }, kDeadline));
  const pid_t group = p.pid();
  EXPECT_EQ(live_group_members(group).size(), 2u);
  // The deadline is reached on purpose: the child never ends by itself.
  const Process::Finished f = p.finish(0.2);
  EXPECT_TRUE(f.timed_out);
  EXPECT_EQ(f.status, 128 + SIGTERM);
  EXPECT_TRUE(live_group_members(group).empty());
  EXPECT_FALSE(p.running());
}

TEST(Process, AGroupThatIgnoresSigtermIsKilledWithinItsGrace) {
  ProcessOptions o = shell("trap '' TERM; sleep 1000 & echo ready; wait; wait");
  o.stop_grace_s = 0.2;
  Process p(std::move(o));
  ASSERT_TRUE(wait_for([&] { return p.out() == "ready\n"; }, kDeadline));
  const pid_t group = p.pid();
  ASSERT_EQ(live_group_members(group).size(), 2u);
  EXPECT_EQ(p.stop(), 128 + SIGKILL);  // SIGTERM was not enough
  EXPECT_TRUE(live_group_members(group).empty());
}

TEST(Process, DestroyingARunningChildEndsItsGroup) {
  pid_t group = -1;
  {
    ProcessOptions o = shell("trap '' TERM; sleep 1000 & echo ready; wait; wait");
    o.stop_grace_s = 0.2;
    Process p(std::move(o));
    ASSERT_TRUE(wait_for([&] { return p.out() == "ready\n"; }, kDeadline));
    group = p.pid();
    ASSERT_EQ(live_group_members(group).size(), 2u);
  }
  EXPECT_TRUE(live_group_members(group).empty());
}

TEST(Process, SignalGroupReachesEveryMember) {
  Process p(shell("sleep 1000 & echo ready; wait"));
  ASSERT_TRUE(wait_for([&] { return p.out() == "ready\n"; }, kDeadline));
  const pid_t group = p.pid();
  p.signal_group(SIGKILL);
  EXPECT_EQ(p.wait(kDeadline), 128 + SIGKILL);
  EXPECT_TRUE(wait_for([&] { return live_group_members(group).empty(); }, kDeadline));
}

TEST(Process, TerminalModeGivesTheChildATerminalAndReadsIt) {
  ProcessOptions o = shell("test -t 0 && test -t 1 && test -t 2 && echo terminal; stty size");
  o.terminal = true;
  Process p(std::move(o));
  ASSERT_TRUE(p.started()) << p.start_error();
  EXPECT_EQ(p.wait(kDeadline), 0);
  EXPECT_EQ(p.out(), "terminal\r\n40 120\r\n");
  EXPECT_EQ(p.err(), "");
}

}  // namespace
}  // namespace mg::testing
