#include "cli/dds_config.h"

#include <arpa/inet.h>
#include <stdlib.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "coordinator/service/local_workers.h"

namespace mg::cli {
namespace {

// DDSI's default port mapping (PB + DG * domain + offset; PG per index).
constexpr std::uint32_t kPortBase = 7400;
constexpr std::uint32_t kDomainGain = 250;
constexpr std::uint32_t kParticipantGain = 2;
constexpr std::uint32_t kUnicastOffset = 10;
// IPv6 and UDP headers: a datagram of MTU - 48 bytes is never IP-fragmented.
constexpr std::uint32_t kIpUdpHeaders = 48;
// RTPS header and the submessages around one DATA_FRAG (Cyclone's default
// FragmentSize leaves this much of its default retransmit size).
constexpr std::uint32_t kRtpsOverhead = 112;
constexpr const char* kReceiveBuffer = "8MiB";

bool is_address(const std::string& s) {
  unsigned char buf[16];
  return inet_pton(AF_INET, s.c_str(), buf) == 1 || inet_pton(AF_INET6, s.c_str(), buf) == 1;
}

// RFC 1123 host names: dot-separated labels of letters, digits and '-',
// 1-63 characters each, no label starting or ending with '-'.
bool is_host_name(const std::string& s) {
  if (s.empty() || s.size() > 253) return false;
  std::size_t start = 0;
  while (start <= s.size()) {
    std::size_t end = s.find('.', start);
    if (end == std::string::npos) end = s.size();
    const std::string label = s.substr(start, end - start);
    if (label.empty() || label.size() > 63 || label.front() == '-' || label.back() == '-') return false;
    for (char c : label) {
      if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '-') return false;
    }
    start = end + 1;
  }
  return true;
}

// Linux interface names: 1-15 characters, none of them '/' or white space;
// kept to the characters interfaces are named with in practice.
bool is_interface_name(const std::string& s) {
  if (s.empty() || s.size() > 15) return false;
  for (char c : s) {
    if (std::isalnum(static_cast<unsigned char>(c)) == 0 && c != '-' && c != '_' && c != '.' && c != '@' && c != ':') {
      return false;
    }
  }
  return true;
}

Status check(const ClusterDdsOptions& o) {
  if (o.peers.empty() && !o.multicast) {
    return Status::invalid_argument(
        "dds-config: give --peers HOST... for a network without multicast, or --multicast");
  }
  for (const std::string& p : o.peers) {
    if (!is_address(p) && !is_host_name(p)) {
      return Status::invalid_argument("dds-config: --peers: \"" + p + "\" is neither a host name nor an IP address");
    }
  }
  if (!o.interface.empty() && !is_address(o.interface) && !is_interface_name(o.interface)) {
    return Status::invalid_argument("dds-config: --interface: \"" + o.interface +
                                    "\" is neither an interface name nor an IP address");
  }
  if (o.participants_per_host < 1 || o.participants_per_host > 120) {
    return Status::invalid_argument("dds-config: --participants-per-host: must be in [1, 120], got " +
                                    std::to_string(o.participants_per_host));
  }
  if (dds_ports(o.domain, o.participants_per_host).unicast_last > 65535) {
    return Status::invalid_argument("dds-config: --domain " + std::to_string(o.domain) + " with " +
                                    std::to_string(o.participants_per_host) +
                                    " participants per host needs ports above 65535");
  }
  if (!(o.lease_s >= 0.5 && o.lease_s <= 60.0)) {
    return Status::invalid_argument("dds-config: --lease: must be in [0.5, 60] seconds");
  }
  if (o.mtu < 576 || o.mtu > 65535) {
    return Status::invalid_argument("dds-config: --mtu: must be in [576, 65535], got " + std::to_string(o.mtu));
  }
  return Status::ok();
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%gs", s);
  return buf;
}

// The header comment. XML comments may not contain "--": nothing user-given
// but the interface goes in, and interface names are checked above.
std::string header(const ClusterDdsOptions& o, std::uint32_t datagram) {
  const DdsPorts ports = dds_ports(o.domain, o.participants_per_host);
  std::ostringstream h;
  h << "<!--\n  Cyclone DDS configuration for morphogrid on a network "
    << (o.multicast ? "with multicast" : "without multicast (unicast peers only)") << ".\n"
    << "  Written by `morphogrid dds-config` (docs/deploy.md); write a new one rather than edit it.\n"
    << "  Every morphogrid process reads it: CYCLONEDDS_URI=file:///path/to/this.xml\n\n";
  if (o.multicast) {
    h << "  Discovery: multicast (SPDP group 239.255.0.1)";
    if (!o.peers.empty()) h << ", and unicast to the " << o.peers.size() << " peers below";
    h << ".\n";
  } else {
    h << "  Discovery: unicast to the " << o.peers.size()
      << " peers below, on the port of every participant index. List every host\n"
         "  that runs a morphogrid process (a host learns of another when either lists the other).\n";
  }
  h << "  Interface: "
    << (o.interface.empty() ? "chosen by Cyclone (the first one up that is not loopback)"
                            : o.interface + (is_address(o.interface) ? " (by address)" : " (by name)"))
    << ".\n"
    << "  Participant indices: 0-" << o.participants_per_host - 1 << " on each host: one per `morphogrid worker`,\n"
    << "  two for the coordinator, one per running status, watch or submit. One more process on a\n"
    << "  host fails to start, with Cyclone's \"Failed to find a free participant index\".\n"
    << "  Ports to open (UDP, domain " << o.domain << "): " << ports.unicast_first << "-" << ports.unicast_last;
  if (o.multicast) h << ", and " << ports.multicast_discovery << "-" << ports.multicast_data << " (multicast)";
  h << ".\n"
    << "  Datagrams: at most " << datagram << " bytes (MTU " << o.mtu
    << "), so a batch of about 1 MiB travels as some 800\n"
       "  fragments and a lost packet costs one fragment, not a whole IP-fragmented datagram.\n"
    << "  Receive buffer: up to " << kReceiveBuffer << " per socket where net.core.rmem_max allows it\n"
       "  (sysctl net.core.rmem_max=8388608), room for several batches in flight.\n"
    << "  Lease: a participant silent for " << seconds(o.lease_s)
    << " is gone; its batches are re-issued to others.\n-->\n";
  return h.str();
}

}  // namespace

DdsPorts dds_ports(std::uint32_t domain, std::uint32_t participants_per_host) {
  const std::uint32_t base = kPortBase + kDomainGain * domain;
  DdsPorts p;
  p.multicast_discovery = base;
  p.multicast_data = base + 1;
  p.unicast_first = base + kUnicastOffset;
  p.unicast_last = base + kUnicastOffset + kParticipantGain * (participants_per_host - 1) + 1;
  return p;
}

std::vector<std::string> split_host_list(const std::vector<std::string>& values) {
  std::vector<std::string> hosts;
  for (const std::string& v : values) {
    std::string current;
    for (char c : v) {
      if (c == ',' || std::isspace(static_cast<unsigned char>(c)) != 0) {
        if (!current.empty()) hosts.push_back(current);
        current.clear();
      } else {
        current += c;
      }
    }
    if (!current.empty()) hosts.push_back(current);
  }
  return hosts;
}

Result<std::string> render_cluster_dds(const ClusterDdsOptions& o) {
  if (Status s = check(o); !s.is_ok()) return s;
  const std::uint32_t datagram = o.mtu - kIpUdpHeaders;
  const std::uint32_t fragment = (datagram - kRtpsOverhead) & ~7u;
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" << header(o, datagram);
  x << "<CycloneDDS xmlns=\"https://cdds.io/config\">\n  <Domain Id=\"any\">\n    <General>\n";
  if (!o.interface.empty()) {
    x << "      <Interfaces>\n        <NetworkInterface " << (is_address(o.interface) ? "address" : "name") << "=\""
      << o.interface << "\"/>\n      </Interfaces>\n";
  }
  x << "      <AllowMulticast>" << (o.multicast ? "true" : "false") << "</AllowMulticast>\n"
    << "      <MaxMessageSize>" << datagram << "B</MaxMessageSize>\n"
    << "      <MaxRexmitMessageSize>" << datagram << "B</MaxRexmitMessageSize>\n"
    << "      <FragmentSize>" << fragment << "B</FragmentSize>\n"
    << "    </General>\n    <Discovery>\n"
    << "      <ParticipantIndex>auto</ParticipantIndex>\n"
    << "      <MaxAutoParticipantIndex>" << o.participants_per_host - 1 << "</MaxAutoParticipantIndex>\n";
  if (!o.peers.empty()) {
    x << "      <Peers>\n";
    for (const std::string& p : o.peers) x << "        <Peer Address=\"" << p << "\"/>\n";
    x << "      </Peers>\n";
  }
  x << "      <LeaseDuration>" << seconds(o.lease_s) << "</LeaseDuration>\n"
    << "      <SPDPInterval>" << seconds(o.lease_s / 4.0) << "</SPDPInterval>\n"
    << "    </Discovery>\n    <Internal>\n"
    << "      <SocketReceiveBufferSize min=\"default\" max=\"" << kReceiveBuffer << "\"/>\n"
    << "    </Internal>\n    <Tracing>\n"
    << "      <Verbosity>warning</Verbosity>\n      <OutputFile>stderr</OutputFile>\n"
    << "    </Tracing>\n  </Domain>\n</CycloneDDS>\n";
  return x.str();
}

bool default_to_loopback_dds() {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (uri != nullptr && *uri != '\0') return false;
  return setenv("CYCLONEDDS_URI", coordinator::loopback_dds_config("").c_str(), 1) == 0;
}

}  // namespace mg::cli
