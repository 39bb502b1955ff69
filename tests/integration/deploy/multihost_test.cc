// The coordinator and two workers on three "hosts" of one machine (network
// namespaces on a bridge, multihost_run.h), each process on the DDS
// configuration `morphogrid dds-config` writes for its host.
//
// What it shows: the database digest of a two-tier topology run across the
// namespaces, with multicast discovery and with unicast peers only, equals
// the digest of the same run on one host over loopback, and both workers
// evaluate; a worker whose link goes down until the coordinator declares it
// lost, then comes back, changes nothing but the re-issue count; 1 % of
// packets dropped on every link changes nothing. It prints the discovery
// time across namespaces, the evaluation rate of the namespace runs next to
// the one-host run's (measured in the same test, one after the other) and
// the re-issues after the link cut.
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "tests/integration/deploy/multihost_run.h"
#include "tests/support/netns.h"
#include "tests/support/test_dir.h"

namespace mg::testing {
namespace {

TEST(MultiHost, MulticastAndUnicastRunsAcrossNamespacesReachTheOneHostDigest) {
  MG_REQUIRE_NETNS();
  const RunResult& reference = reference_run();
  ASSERT_EQ(reference.digest().size(), 32u) << reference.coordinator_log;
  print_run("one_host", Discovery::kLoopback, reference);
  ThreeHosts hosts;
  for (Discovery d : {Discovery::kMulticast, Discovery::kUnicast}) {
    SCOPED_TRACE(discovery_name(d));
    const std::string key = d == Discovery::kMulticast ? "multicast" : "unicast";
    const TestDir dir(key);
    const RunResult r = three_host_run(hosts, d, dir.path());
    expect_same_work(r, reference);
    EXPECT_EQ(r.counter("workers_lost"), 0) << r.coordinator_log;
    print_run(key, d, r);
    if (reference.evaluations_per_s() > 0.0) {
      figure(key + "_rate_ratio", std::string(discovery_name(d)) + " / one host evaluation rate = " +
                                      fixed(r.evaluations_per_s() / reference.evaluations_per_s(), 3));
    }
  }
}

TEST(MultiHost, AWorkerCutOffUntilLostAndBackReachesTheSameDigest) {
  MG_REQUIRE_NETNS();
  const RunResult& reference = reference_run();
  ASSERT_EQ(reference.digest().size(), 32u) << reference.coordinator_log;
  ThreeHosts hosts;
  const TestDir dir("cut");
  Cut cut;
  const RunResult r = three_host_run(hosts, Discovery::kUnicast, dir.path(),
                                     [&](Deployment& run) { cut = cut_until_lost(hosts.net, hosts.w1, run, 0); });
  expect_same_work(r, reference);
  EXPECT_GT(cut.requeued, 0) << "no cut caught a batch in w1's hands";
  EXPECT_GT(r.counter("batches_reissued"), 0) << r.coordinator_log;
  EXPECT_GE(r.counter("workers_lost"), 1);
  figure("link_cut", "unicast, w1's link down until lost: " + std::to_string(cut.cuts) + " cut(s), lost " +
                         fixed(cut.lost_after_s, 2) + " s after the cut, " + std::to_string(cut.requeued) +
                         " batches re-queued, rejoined: " + (cut.rejoined ? "yes" : "no (the run ended first)") +
                         "; batches_reissued " + std::to_string(r.counter("batches_reissued")) + ", workers_lost " +
                         std::to_string(r.counter("workers_lost")) + ", results_late " +
                         std::to_string(r.counter("results_late")));
  print_run("link_cut_run", Discovery::kUnicast, r);
}

TEST(MultiHost, OnePercentPacketLossOnEveryLinkReachesTheSameDigest) {
  MG_REQUIRE_NETNS();
  MG_REQUIRE_NFT(nft);
  const RunResult& reference = reference_run();
  ASSERT_EQ(reference.digest().size(), 32u) << reference.coordinator_log;
  ThreeHosts hosts;
  const TestDir dir("loss");
  drop_one_percent(hosts, nft, dir.path());
  const RunResult r = three_host_run(hosts, Discovery::kUnicast, dir.path());
  expect_same_work(r, reference);
  const long dropped = dropped_packets(hosts, nft);
  EXPECT_GT(dropped, 0) << "the rules dropped nothing";
  figure("packet_loss", "unicast, 1 % loss each way on every link: " + std::to_string(dropped) +
                            " packets dropped, batches_reissued " + std::to_string(r.counter("batches_reissued")) +
                            ", workers_lost " + std::to_string(r.counter("workers_lost")));
  print_run("packet_loss_run", Discovery::kUnicast, r);
}

}  // namespace
}  // namespace mg::testing
