// Cyclone DDS configurations for real networks, written by
// `morphogrid dds-config` (docs/deploy.md "1. DDS on a real network") so
// that no one edits XML by hand. Every process reads the file through
// CYCLONEDDS_URI, as with deploy/dds/loopback.xml on one machine.
//
// Two kinds of network:
//  - unicast (`peers`): no multicast at all; discovery is sent to each peer
//    host, on the port of every participant index a host may use;
//  - multicast: discovery and data by multicast on the chosen interface,
//    with extra unicast peers if given (hosts on another subnet).
//
// Choices the file encodes (each explained in its header comment):
// fixed participant indices, so the ports to open are known; datagrams no
// larger than the link's MTU, so a lost packet costs one fragment of a
// ~1 MiB batch and never a whole IP-fragmented datagram; a large receive
// buffer for those fragments; the short participant lease of the loopback
// configuration.
//
// A process given no configuration (CYCLONEDDS_URI unset or empty) does
// not fall back to Cyclone's default, which sends multicast discovery on
// the machine's network: it stays on loopback (default_to_loopback_dds).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "proto/status.h"

namespace mg::cli {

struct ClusterDdsOptions {
  std::vector<std::string> peers;  // host names or addresses; empty: multicast only
  bool multicast = false;
  std::string interface;           // a name (eth0) or one of its addresses; empty: Cyclone chooses
  std::uint32_t participants_per_host = 10;
  double lease_s = 2.0;
  std::uint32_t domain = 0;        // only for the ports listed in the header
  std::uint32_t mtu = 1500;        // the link's MTU: the largest datagram is mtu - 28 bytes
};

// The ports a configuration uses for `domain`, as a header comment lists them
// (UDP; DDSI's default port mapping: 7400 + 250 * domain + offsets).
struct DdsPorts {
  std::uint32_t multicast_discovery = 0;  // only with multicast
  std::uint32_t multicast_data = 0;
  std::uint32_t unicast_first = 0;        // discovery and data of participant index 0
  std::uint32_t unicast_last = 0;         // ... of the last index
};
DdsPorts dds_ports(std::uint32_t domain, std::uint32_t participants_per_host);

// Splits each value at commas and white space ("a,b c" -> a, b, c), so a
// peer list can come from one shell word or from `scontrol show hostnames`.
std::vector<std::string> split_host_list(const std::vector<std::string>& values);

// The XML, or invalid_argument naming the option at fault.
Result<std::string> render_cluster_dds(const ClusterDdsOptions& options);

// When CYCLONEDDS_URI is unset or empty, sets it to the loopback-only
// configuration built into the binary (deploy/dds/loopback.xml, without a
// discovery tag) and returns true; otherwise leaves it and returns false.
// So a `coordinator`, `worker`, `status`, `watch`, `submit` or `cancel`
// started without a configuration meets the processes of this machine and
// sends nothing off it; a cluster's hosts need the file `dds-config`
// writes. Called by main before any thread exists (setenv).
bool default_to_loopback_dds();

}  // namespace mg::cli
