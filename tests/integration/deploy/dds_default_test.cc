// A coordinator and a worker started without a DDS configuration
// (CYCLONEDDS_URI unset, or empty) stay on loopback: they meet each other
// on the machine, finish a run to the digest of `morphogrid run`, and send
// no UDP packet on any other interface (cli/dds_config.h,
// default_to_loopback_dds).
//
// Cyclone's own default, which this replaces, sends multicast discovery on
// the machine's network, so the two processes run in a network namespace
// of this test: `lo` and a link to a bridge in a namespace of its own
// (tests/support/netns.h), so that even a regression sends nothing off the
// machine. An nftables counter in the host namespace counts the UDP
// packets leaving on any interface but `lo`; the processes' default DDS
// domain is free there, since nobody else is in the namespace.
#include <signal.h>

#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/netns.h"
#include "tests/support/process.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"

namespace mg::testing {
namespace {

constexpr const char* kNote = "CYCLONEDDS_URI is not set: DDS on loopback only";

// The UDP packets counted so far by the table `mg_udp_out` in `host`.
long udp_out(const NamespaceNetwork& net, const NetHost& host, const std::string& nft) {
  const std::string table = net.run_in(host, {nft, "list", "table", "inet", "mg_udp_out"});
  const std::size_t at = table.find("counter packets ");
  return at == std::string::npos ? -1 : std::stol(table.substr(at + 16));
}

// `morphogrid ARGS` in `host`'s namespace under `env ENV...` (which unsets
// or empties CYCLONEDDS_URI).
std::unique_ptr<Process> start_in(const NamespaceNetwork& net, const NetHost& host,
                                  const std::vector<std::string>& env, const std::vector<std::string>& args,
                                  const std::string& dir, const std::string& name) {
  std::vector<std::string> argv = {"/usr/bin/env"};
  argv.insert(argv.end(), env.begin(), env.end());
  argv.push_back(cli_path());
  argv.insert(argv.end(), args.begin(), args.end());
  auto p = std::make_unique<Process>(in_namespace(net, host, argv, dir, name));
  EXPECT_TRUE(p->started()) << name << ": " << p->start_error();
  return p;
}

TEST(DdsDefault, WithoutAConfigurationACoordinatorAndAWorkerStayOnLoopback) {
  MG_REQUIRE_NETNS();
  const auto nft = find_program("nft");
  if (!nft) {
    if (netns_required()) FAIL() << "no `nft` (nftables; deploy/local/deps.sh installs it)";
    GTEST_SKIP() << "no `nft` (nftables)";
  }
  const TestDir tmp("dds-default");
  const std::string topology = source_dir() + "/experiments/smoke.toml";
  const CliResult reference = run_cli({"run", topology, "--db", tmp.file("ref.db"), "--workers", "0", "--quiet",
                                       "--no-figures"});
  ASSERT_EQ(reference.status, 0) << reference.err;
  const CliResult ref_digest = run_cli({"digest", "--db", tmp.file("ref.db")});
  ASSERT_EQ(ref_digest.status, 0) << ref_digest.err;

  NamespaceNetwork net;
  const NetHost& host = net.add_host("host", "10.231.40.1/24");
  write_file(tmp.file("count.nft"),
             "table inet mg_udp_out {\n  chain out {\n    type filter hook output priority 0;\n"
             "    oifname != \"lo\" meta l4proto udp counter\n  }\n}\n");
  net.run_in(host, {*nft, "-f", tmp.file("count.nft")});
  ASSERT_EQ(udp_out(net, host, *nft), 0);

  // Unset for the coordinator, empty for the worker: both mean "none".
  auto worker = start_in(net, host, {"CYCLONEDDS_URI="}, {"worker", "--procs", "1", "--name", "w1"}, tmp.path(),
                         "worker");
  auto coordinator = start_in(net, host, {"-u", "CYCLONEDDS_URI"},
                              {"coordinator", "--db", tmp.file("run.db"), topology, "--quiet"}, tmp.path(),
                              "coordinator");
  const std::optional<int> done = coordinator->wait(300.0);
  worker->signal(SIGTERM);
  EXPECT_EQ(worker->wait(60.0), std::optional<int>(0)) << read_file(tmp.file("worker.err"));
  ASSERT_EQ(done, std::optional<int>(0)) << read_file(tmp.file("coordinator.err"));

  const CliResult digest = run_cli({"digest", "--db", tmp.file("run.db")});
  EXPECT_EQ(digest.out, ref_digest.out) << digest.err;
  EXPECT_EQ(udp_out(net, host, *nft), 0) << "UDP left the host namespace on an interface other than lo";
  EXPECT_NE(read_file(tmp.file("coordinator.err")).find(kNote), std::string::npos)
      << read_file(tmp.file("coordinator.err"));
  EXPECT_NE(read_file(tmp.file("worker.err")).find(kNote), std::string::npos) << read_file(tmp.file("worker.err"));
  const std::string worker_log = read_file(tmp.file("worker.err"));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(worker_log, m, std::regex(": done: [0-9]+ batches, ([0-9]+) creatures"))) << worker_log;
  EXPECT_GT(std::stol(m[1].str()), 0) << worker_log;
}

}  // namespace
}  // namespace mg::testing
