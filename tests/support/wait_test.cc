// wait_for(), Gate and thread_is_blocked(): hand-offs between threads
// without sleeping a fixed time.
#include "tests/support/wait.h"

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

namespace mg::testing {
namespace {

constexpr double kDeadline = 60.0;  // only a fault reaches it

TEST(WaitFor, ReturnsWhenTheConditionHoldsAndFalseAtTheDeadline) {
  int calls = 0;
  EXPECT_TRUE(wait_for([&] { return ++calls == 3; }, kDeadline));
  EXPECT_EQ(calls, 3);
  EXPECT_FALSE(wait_for([] { return false; }, 0.0));
}

TEST(Gate, AWaitingThreadGoesOnOnceTheGateOpens) {
  Gate gate;
  std::atomic<pid_t> tid{0};
  std::atomic<bool> passed{false};
  std::thread waiter([&] {
    tid = current_thread_id();
    passed = gate.wait(kDeadline);
  });
  // The waiter is asleep on the gate before it opens.
  ASSERT_TRUE(wait_for([&] { return tid != 0 && thread_is_blocked(tid); }, kDeadline));
  EXPECT_FALSE(passed);
  EXPECT_FALSE(gate.is_open());
  gate.open();
  waiter.join();
  EXPECT_TRUE(passed);
  EXPECT_TRUE(gate.is_open());
  EXPECT_TRUE(gate.wait(0.0));  // stays open
}

TEST(Gate, AClosedGateReturnsFalseAtTheDeadline) {
  const Gate gate;
  EXPECT_FALSE(gate.wait(0.01));  // the deadline is reached on purpose
}

TEST(ThreadIsBlocked, IsFalseForARunningThreadAndForNoThread) {
  EXPECT_FALSE(thread_is_blocked(current_thread_id()));  // this one is running
  EXPECT_FALSE(thread_is_blocked(0));
}

}  // namespace
}  // namespace mg::testing
