// A small network of Linux network namespaces for tests that need several
// "hosts" on one machine: a switch namespace holding a Linux bridge, and
// host namespaces, each joined to the bridge by a veth pair (its end in the
// host is `kHostInterface`, with an IPv4 address the test chooses) and with
// `lo` up. The bridge lives in the switch namespace, not in the machine's
// own namespace, so no packet of a host can leave the network; a namespace
// with `lo` alone (add_isolated) has no link at all.
//
// Names: every namespace is "mgnet-<pid>-<n>-<name>" (pid of the test
// process, n counting networks in it), so two test processes never share
// one. A network left behind by a test process that was killed (ctest's
// timeout) is removed by the next NamespaceNetwork of any test process
// once its pid is gone.
//
// Ending: the destructor SIGKILLs every process still inside any of the
// network's namespaces, waits until none is left, then deletes the
// namespaces (the veth pairs and the bridge go with them). It runs on a
// failing test too (RAII); declare Processes that run in the namespaces
// after the network, so they are ended first, in their own way.
//
// Errors: a command of `ip` that fails throws std::runtime_error naming
// the command and its output (GoogleTest reports it as the test's failure;
// whatever was made is still removed). Needs root and `ip` (iproute2);
// missing_netns() says what is missing and MG_REQUIRE_NETNS() skips a test
// without it (or fails it when MG_REQUIRE_NETNS=1, as in CI).
//
// Thread rules: one thread uses a NamespaceNetwork.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/process.h"

namespace mg::testing {

// The interface of a host namespace on the bridge.
inline constexpr const char* kHostInterface = "mg0";

// The path of program `name`: PATH, then /usr/sbin and /sbin (where `ip`
// and `nft` live); nullopt when there is none.
std::optional<std::string> find_program(const std::string& name);

// Why namespaces cannot be made here (not root, no `ip`, or making a
// namespace with a bridge and a veth pair fails, with `ip`'s message);
// nullopt when they can.
std::optional<std::string> missing_netns();

// Whether MG_REQUIRE_NETNS=1: a test that needs namespaces then fails
// instead of being skipped.
bool netns_required();

// First statement of a test that makes namespaces: without them the test
// is skipped with the reason, or fails when MG_REQUIRE_NETNS=1.
#define MG_REQUIRE_NETNS()                                                                     \
  do {                                                                                         \
    if (const auto mg_missing = ::mg::testing::missing_netns()) {                              \
      if (::mg::testing::netns_required()) FAIL() << *mg_missing << " (MG_REQUIRE_NETNS=1)"; \
      GTEST_SKIP() << *mg_missing << " (set MG_REQUIRE_NETNS=1 to fail instead)";            \
    }                                                                                          \
  } while (0)

// One host of a network.
struct NetHost {
  std::string name;       // the test's name for it ("coordinator")
  std::string netns;      // its namespace
  std::string address;    // its IPv4 address, without the prefix length
  std::string interface;  // kHostInterface, or "" for an isolated one
};

class NamespaceNetwork {
 public:
  // Makes the switch namespace and its bridge "br0" (multicast snooping
  // off: the bridge floods multicast to every port like a plain hub).
  NamespaceNetwork();
  ~NamespaceNetwork();
  NamespaceNetwork(const NamespaceNetwork&) = delete;
  NamespaceNetwork& operator=(const NamespaceNetwork&) = delete;

  // A host namespace joined to the bridge, `address_cidr` (such as
  // "10.231.0.1/24") on its kHostInterface. `name`: at most 12 of
  // [a-z0-9-], unique in the network.
  const NetHost& add_host(const std::string& name, const std::string& address_cidr);
  // A namespace with `lo` alone (address 127.0.0.1), for a run that must
  // meet nobody.
  const NetHost& add_isolated(const std::string& name);

  // The argv prefix that runs a program in `host`'s namespace:
  // {ip, netns, exec, <namespace>}.
  std::vector<std::string> exec_prefix(const NetHost& host) const;
  // Runs `argv` in `host`'s namespace to its end (30 s at most) and
  // returns its standard output; throws std::runtime_error naming the
  // command when it fails.
  std::string run_in(const NetHost& host, const std::vector<std::string>& argv) const;
  // Takes `host`'s link down or up (its end of the veth pair).
  void set_link(const NetHost& host, bool up) const;

  const std::deque<NetHost>& hosts() const { return hosts_; }
  const std::string& switch_netns() const { return switch_ns_; }
  // Every namespace of the network (switch first).
  std::vector<std::string> namespaces() const;

 private:
  std::string netns_name(const std::string& name) const;

  std::string prefix_;  // "mgnet-<pid>-<n>-"
  std::string switch_ns_;
  std::deque<NetHost> hosts_;  // a deque: the references handed out stay valid
  std::vector<std::string> made_;  // namespaces made, in order
};

// Options for a Process that runs `argv` in `host`'s namespace, working in
// `dir`, with its standard output and error in <dir>/<name>.out and .err.
ProcessOptions in_namespace(const NamespaceNetwork& net, const NetHost& host, const std::vector<std::string>& argv,
                            const std::string& dir, const std::string& name);

// The namespaces of the machine (`ip netns list`).
std::vector<std::string> list_netns();
// The pids of the processes in namespace `netns` (`ip netns pids`).
std::vector<int> netns_pids(const std::string& netns);

}  // namespace mg::testing
