// Runs of the coordinator and two workers on three "hosts" of one
// machine, for the multi-host tests: network namespaces joined by a Linux
// bridge in a switch namespace of their own (tests/support/netns.h), every
// process started with `ip netns exec` and the DDS configuration that
// `morphogrid dds-config` writes for its host. Nothing can leave those
// namespaces; the one-host reference run has a namespace of its own with
// `lo` alone (deploy/dds/loopback.xml), so the tests may run from the
// machine's own namespace beside any other test.
//
// The topology is tests/data/two_tier.toml, small (two walking replicas
// promote into a pool that seeds a light-following ground with vision).
//
// Synchronisation is by polling the processes' log lines and exits, never
// by sleeping; every wait has a deadline only a fault reaches. A failing
// test ends every process (each Process, then the network's destructor,
// which kills whatever is left in a namespace).
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/netns.h"
#include "tests/support/process.h"

namespace mg::testing {

inline constexpr int kDomain = 161;
inline constexpr double kRunTimeout = 240.0;   // a whole run on a loaded 2-core machine
inline constexpr double kStateTimeout = 60.0;  // one awaited state (a join, a loss, a first result)

// Tournaments per ground: the default suite's runs take seconds; the slow
// form's run is long enough for several cuts and a coordinator restart.
inline constexpr int kTournaments = 48;
inline constexpr int kSlowTournaments = 144;

// How the processes of a run find each other.
enum class Discovery { kLoopback, kMulticast, kUnicast };
const char* discovery_name(Discovery d);

// The three hosts: the coordinator's and two workers', on 10.231.7.0/24.
struct ThreeHosts {
  NamespaceNetwork net;
  const NetHost& coordinator = net.add_host("coordinator", "10.231.7.1/24");
  const NetHost& w1 = net.add_host("w1", "10.231.7.11/24");
  const NetHost& w2 = net.add_host("w2", "10.231.7.12/24");

  std::string peers() const { return coordinator.address + "," + w1.address + "," + w2.address; }
  std::vector<const NetHost*> all() const { return {&coordinator, &w1, &w2}; }
};

// What one run did.
struct RunResult {
  nlohmann::json summary = {{"counters", nlohmann::json::object()}};  // the (last) coordinator's --json object
  std::string db;
  std::string coordinator_log;                    // every coordinator's, in order
  std::map<std::string, long> creatures;          // per worker, from its "done:" line (-1: none)
  std::map<std::string, double> discovery_s;      // per worker: its start until the coordinator's "joined" line
  std::map<std::string, double> dds_discovery_s;  // per worker: its "serving with" line until "joined" (log stamps)

  std::string digest() const { return summary.value("digest", ""); }
  double evaluations_per_s() const;
  long counter(const std::string& name) const;
};

// "w1", "w2": the name of worker i (0-based).
std::string worker_name(std::size_t i);

// One run: the coordinator on one host and a worker on each of the others
// (or all of them on one host), started in that order. The processes are
// ended when the Deployment goes out of scope.
class Deployment {
 public:
  // `configs`: the DDS configuration file of each host, by host name.
  Deployment(const NamespaceNetwork& net, const NetHost& coordinator, std::vector<const NetHost*> workers,
             std::map<std::string, std::string> configs, const std::string& dir, int tournaments);

  // Starts the coordinator, waits until it is ready, then starts the
  // workers and waits until the coordinator has seen each of them.
  void start();
  // SIGKILLs the coordinator and starts it again on the same database
  // (it resumes the experiment); the workers stay. Returns once the new
  // coordinator has seen every worker.
  void restart_coordinator();
  // Waits for the coordinator to exit 0, stops the workers (SIGTERM: they
  // exit 0 after their "done:" line) and reads what the run did.
  RunResult finish();

  Process& coordinator() { return *coordinator_; }
  Process& worker(std::size_t i) { return *workers_.at(i); }

 private:
  void start_coordinator(const std::string& name);
  void await_joins(const std::vector<std::chrono::steady_clock::time_point>& started);

  const NamespaceNetwork& net_;
  const NetHost& coordinator_host_;
  std::vector<const NetHost*> worker_hosts_;
  std::map<std::string, std::string> configs_;
  std::string dir_;
  int tournaments_;
  std::unique_ptr<Process> coordinator_;
  std::string killed_logs_;  // the logs of coordinators killed by restart_coordinator()
  int restarts_ = 0;
  std::vector<std::unique_ptr<Process>> workers_;
  RunResult result_;
};

// The one-host run (the coordinator and both workers in one namespace
// with `lo` alone, on deploy/dds/loopback.xml), once per test process and
// topology size: its digest is the reference every namespace run must reach.
const RunResult& reference_run(int tournaments = kTournaments);

// A run across the three hosts, each with its own DDS configuration;
// `during` acts on the running deployment (link cuts, a restart) before it
// is waited for.
RunResult three_host_run(ThreeHosts& hosts, Discovery d, const std::string& dir,
                         const std::function<void(Deployment&)>& during = {}, int tournaments = kTournaments);

// The run reached the reference's digest (its --json summary and
// `morphogrid digest --db`), no round failed, and both workers evaluated.
void expect_same_work(const RunResult& r, const RunResult& reference);

// What cutting a worker's link did.
struct Cut {
  int cuts = 0;                // link cuts made (until one found a batch in the worker's hands)
  long requeued = -1;          // batches the coordinator re-queued when it declared the worker lost
  double lost_after_s = -1.0;  // link down until the coordinator's "lost" line
  bool rejoined = false;       // the coordinator saw the worker again before the run ended
};

// Cuts `host`'s link (the host of worker `i`) while that worker holds a
// batch it has not published, keeps it down until the coordinator has
// declared the worker lost, then brings it back and waits until the
// coordinator sees the worker again or the run ends. Again (at most 5
// cuts) when the coordinator re-queued nothing (the batch was published
// just before the cut).
Cut cut_until_lost(const NamespaceNetwork& net, const NetHost& host, Deployment& run, std::size_t i);

// nftables rules on every host of `hosts` dropping 1 % of the packets it
// sends on its link and 1 % of those it receives (`nft`: the program).
void drop_one_percent(const ThreeHosts& hosts, const std::string& nft, const std::string& dir);

// In a test body: declares `const std::string var`, the path of `nft`, or
// skips the test without nftables (fails it when MG_REQUIRE_NETNS=1).
#define MG_REQUIRE_NFT(var)                                                                     \
  const std::optional<std::string> var##_found = ::mg::testing::find_program("nft");           \
  if (!var##_found) {                                                                           \
    if (::mg::testing::netns_required()) FAIL() << "no `nft` program (nftables) (MG_REQUIRE_NETNS=1)"; \
    GTEST_SKIP() << "no `nft` program (nftables; deploy/local/deps.sh installs it)";            \
  }                                                                                             \
  const std::string var = *var##_found
// The packets those rules dropped, on all three hosts.
long dropped_packets(const ThreeHosts& hosts, const std::string& nft);

// A figure: one line "multihost: TEXT" on standard output (ctest -V shows
// it, and ctest keeps it in Testing/Temporary/LastTest.log) and a test
// property `key`.
void figure(const std::string& key, const std::string& text);
// `v` with `digits` decimals.
std::string fixed(double v, int digits);
// The figures of a run: evaluations, seconds, rate, discovery, per-worker creatures.
void print_run(const std::string& key, Discovery d, const RunResult& r);

}  // namespace mg::testing
