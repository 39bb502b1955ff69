// The longer form of multihost_test.cc (label slow): a three times longer
// run across the three namespaces with 1 % packet loss on every link, in
// which each worker's link is cut until the coordinator declares it lost,
// then the coordinator is SIGKILLed and started again on the same database
// (it resumes the experiment and finds the workers again), and a worker is
// cut once more. The digest is the one-host run's.
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "tests/integration/deploy/multihost_run.h"
#include "tests/support/netns.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"

namespace mg::testing {
namespace {

// Waits until each worker has published `n` batches (by its log).
bool both_published(Deployment& run, std::size_t n) {
  return wait_for([&] {
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string log = run.worker(i).err();
      std::size_t count = 0;
      for (std::size_t at = log.find(" published batch "); at != std::string::npos;
           at = log.find(" published batch ", at + 1)) {
        ++count;
      }
      if (count < n) return false;
    }
    return true;
  }, kStateTimeout);
}

TEST(MultiHostSlow, CutsOfBothWorkersAndACoordinatorRestartUnderLossReachTheSameDigest) {
  MG_REQUIRE_NETNS();
  MG_REQUIRE_NFT(nft);
  const RunResult& reference = reference_run(kSlowTournaments);
  ASSERT_EQ(reference.digest().size(), 32u) << reference.coordinator_log;
  ThreeHosts hosts;
  const TestDir dir("slow");
  drop_one_percent(hosts, nft, dir.path());
  std::vector<Cut> cuts;
  const auto during = [&](Deployment& run) {
    cuts.push_back(cut_until_lost(hosts.net, hosts.w1, run, 0));
    cuts.push_back(cut_until_lost(hosts.net, hosts.w2, run, 1));
    ASSERT_TRUE(both_published(run, 40)) << run.worker(0).err() << run.worker(1).err();
    run.restart_coordinator();
    if (::testing::Test::HasFatalFailure()) return;
    cuts.push_back(cut_until_lost(hosts.net, hosts.w1, run, 0));
  };
  const RunResult r = three_host_run(hosts, Discovery::kUnicast, dir.path(), during, kSlowTournaments);
  expect_same_work(r, reference);
  ASSERT_EQ(cuts.size(), 3u);
  for (const Cut& c : cuts) EXPECT_GT(c.requeued, 0) << "a cut caught no batch in the worker's hands";
  // The counters are the restarted coordinator's: its one cut.
  EXPECT_GT(r.counter("batches_reissued"), 0) << r.coordinator_log;
  std::string text = "slow: 3 cuts under 1 % loss and a coordinator restart:";
  for (const Cut& c : cuts) {
    text += " [lost after " + fixed(c.lost_after_s, 2) + " s, " + std::to_string(c.requeued) + " re-queued, rejoined " +
            (c.rejoined ? "yes" : "no") + "]";
  }
  figure("slow_cuts", text + "; dropped " + std::to_string(dropped_packets(hosts, nft)) + " packets");
  print_run("slow_run", Discovery::kUnicast, r);
  print_run("slow_one_host", Discovery::kLoopback, reference);
}

}  // namespace
}  // namespace mg::testing
