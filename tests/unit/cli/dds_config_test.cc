// `morphogrid dds-config`'s configurations (cli/dds_config.h): what each
// kind of network gets, what is refused, that Cyclone DDS accepts the file,
// and that the examples in deploy/dds/ are what the command writes.
//
// Loopback only: configurations for multicast or another interface are
// rendered and compared as text, never given to Cyclone. The one Cyclone
// parses (CycloneAcceptsTheConfiguration) names `lo`, the peer 127.0.0.1
// and no multicast, checked before it is used, and gets no participant,
// so nothing is sent at all. The multi-host tests run the other kinds,
// inside network namespaces of their own (tests/integration/deploy/).
#include "cli/dds_config.h"

#include <dds/dds.h>

#include <string>

#include <gtest/gtest.h>

#include "tests/support/test_data.h"

namespace mg::cli {
namespace {

ClusterDdsOptions unicast(std::vector<std::string> peers) {
  ClusterDdsOptions o;
  o.peers = std::move(peers);
  return o;
}

std::string render_ok(const ClusterDdsOptions& o) {
  auto xml = render_cluster_dds(o);
  EXPECT_TRUE(xml.ok()) << xml.status().message();
  return xml.ok() ? *xml : std::string();
}

std::string error_of(const ClusterDdsOptions& o) {
  auto xml = render_cluster_dds(o);
  EXPECT_FALSE(xml.ok());
  return xml.ok() ? std::string() : xml.status().message();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(DdsConfig, UnicastListsEveryPeerAndTurnsMulticastOff) {
  const std::string xml = render_ok(unicast({"node01", "10.1.2.3", "fd00::7"}));
  EXPECT_TRUE(contains(xml, "<AllowMulticast>false</AllowMulticast>"));
  EXPECT_TRUE(contains(xml, "<Peer Address=\"node01\"/>"));
  EXPECT_TRUE(contains(xml, "<Peer Address=\"10.1.2.3\"/>"));
  EXPECT_TRUE(contains(xml, "<Peer Address=\"fd00::7\"/>"));
  EXPECT_FALSE(contains(xml, "<Interfaces>"));  // Cyclone chooses
}

TEST(DdsConfig, MulticastNeedsNoPeers) {
  ClusterDdsOptions o;
  o.multicast = true;
  o.interface = "eth0";
  const std::string xml = render_ok(o);
  EXPECT_TRUE(contains(xml, "<AllowMulticast>true</AllowMulticast>"));
  EXPECT_TRUE(contains(xml, "<NetworkInterface name=\"eth0\"/>"));
  EXPECT_FALSE(contains(xml, "<Peers>"));
  EXPECT_TRUE(contains(xml, "7400-7401 (multicast)"));
}

TEST(DdsConfig, InterfaceGivenByAddressIsMatchedByAddress) {
  ClusterDdsOptions o = unicast({"node01"});
  o.interface = "192.168.7.20";
  EXPECT_TRUE(contains(render_ok(o), "<NetworkInterface address=\"192.168.7.20\"/>"));
}

TEST(DdsConfig, ParticipantsPerHostSizeTheIndicesAndThePorts) {
  ClusterDdsOptions o = unicast({"node01"});
  o.participants_per_host = 40;
  o.domain = 3;
  const std::string xml = render_ok(o);
  EXPECT_TRUE(contains(xml, "<MaxAutoParticipantIndex>39</MaxAutoParticipantIndex>"));
  // 7400 + 250 * 3 + 10 = 8160; the last index, 39, uses 8160 + 78 and + 79.
  EXPECT_TRUE(contains(xml, "Ports to open (UDP, domain 3): 8160-8239."));
  const DdsPorts p = dds_ports(0, 10);
  EXPECT_EQ(p.multicast_discovery, 7400u);
  EXPECT_EQ(p.multicast_data, 7401u);
  EXPECT_EQ(p.unicast_first, 7410u);
  EXPECT_EQ(p.unicast_last, 7429u);
}

TEST(DdsConfig, DatagramsFitTheMtu) {
  ClusterDdsOptions o = unicast({"node01"});
  o.mtu = 9000;
  const std::string xml = render_ok(o);
  EXPECT_TRUE(contains(xml, "<MaxMessageSize>8952B</MaxMessageSize>"));
  EXPECT_TRUE(contains(xml, "<FragmentSize>8840B</FragmentSize>"));
}

TEST(DdsConfig, LeaseSetsTheDiscoveryInterval) {
  ClusterDdsOptions o = unicast({"node01"});
  o.lease_s = 6.0;
  const std::string xml = render_ok(o);
  EXPECT_TRUE(contains(xml, "<LeaseDuration>6s</LeaseDuration>"));
  EXPECT_TRUE(contains(xml, "<SPDPInterval>1.5s</SPDPInterval>"));
}

TEST(DdsConfig, RefusesBadInputNamingTheOption) {
  EXPECT_TRUE(contains(error_of(ClusterDdsOptions{}), "--peers HOST... for a network without multicast"));
  EXPECT_TRUE(contains(error_of(unicast({"node_01"})), "--peers: \"node_01\""));
  EXPECT_TRUE(contains(error_of(unicast({"-node"})), "--peers: \"-node\""));
  EXPECT_TRUE(contains(error_of(unicast({"a\"/><Bad x=\""})), "--peers"));
  ClusterDdsOptions o = unicast({"node01"});
  o.interface = "eth0/../x";
  EXPECT_TRUE(contains(error_of(o), "--interface: \"eth0/../x\""));
  o = unicast({"node01"});
  o.participants_per_host = 0;
  EXPECT_TRUE(contains(error_of(o), "--participants-per-host"));
  o.participants_per_host = 100;
  o.domain = 232;
  EXPECT_TRUE(contains(error_of(o), "needs ports above 65535"));
  o = unicast({"node01"});
  o.lease_s = 0.1;
  EXPECT_TRUE(contains(error_of(o), "--lease"));
  o = unicast({"node01"});
  o.mtu = 100;
  EXPECT_TRUE(contains(error_of(o), "--mtu"));
}

TEST(DdsConfig, HostListsSplitAtCommasAndWhiteSpace) {
  EXPECT_EQ(split_host_list({"a,b", "c\nd  e", ",", "f"}),
            (std::vector<std::string>{"a", "b", "c", "d", "e", "f"}));
}

TEST(DdsConfig, HeaderIsOneWellFormedComment) {
  ClusterDdsOptions o = unicast({"xn--bcher-kva.example"});  // a legal "--" in a host name
  o.multicast = true;
  const std::string xml = render_ok(o);
  const std::size_t open = xml.find("<!--");
  const std::size_t close = xml.find("-->");
  ASSERT_NE(open, std::string::npos);
  ASSERT_NE(close, std::string::npos);
  EXPECT_EQ(xml.find("--", open + 4), close) << "\"--\" inside the comment";
}

// Cyclone parses the configuration when a domain is created and refuses
// unknown elements and bad values: the file is one it runs with. (Loopback
// and unicast only, and no participant: nothing is sent.)
TEST(DdsConfig, CycloneAcceptsTheConfiguration) {
  ClusterDdsOptions o = unicast({"127.0.0.1"});
  o.interface = "lo";
  const std::string xml = render_ok(o);
  ASSERT_TRUE(contains(xml, "<NetworkInterface name=\"lo\"/>") &&
              contains(xml, "<AllowMulticast>false</AllowMulticast>") &&
              contains(xml, "<Peer Address=\"127.0.0.1\"/>") && !contains(xml, "<Peer Address=\"node"))
      << "only a loopback configuration may reach Cyclone here:\n" << xml;
  const dds_entity_t domain = dds_create_domain(230, xml.c_str());
  EXPECT_GT(domain, 0) << dds_strretcode(domain);
  if (domain > 0) dds_delete(domain);

  std::string broken = xml;
  broken.replace(broken.find("<FragmentSize>"), 14, "<FragmentSise>");
  broken.replace(broken.find("</FragmentSize>"), 15, "</FragmentSise>");
  const dds_entity_t refused = dds_create_domain(231, broken.c_str());
  EXPECT_LT(refused, 0) << "Cyclone took an unknown element: this test could not fail";
  if (refused > 0) dds_delete(refused);
}

// deploy/dds/cluster-*.xml are what the command writes for the options
// their headers describe.
TEST(DdsConfig, DeployExamplesAreTheCommandsOutput) {
  ClusterDdsOptions u = unicast({"node01", "node02", "node03"});
  u.interface = "eth0";
  EXPECT_EQ(testing::read_file(testing::source_dir() + "/deploy/dds/cluster-unicast.xml"), render_ok(u))
      << "regenerate: morphogrid dds-config --peers node01,node02,node03 --interface eth0 "
         "--out deploy/dds/cluster-unicast.xml";
  ClusterDdsOptions m;
  m.multicast = true;
  m.interface = "eth0";
  EXPECT_EQ(testing::read_file(testing::source_dir() + "/deploy/dds/cluster-multicast.xml"), render_ok(m))
      << "regenerate: morphogrid dds-config --multicast --interface eth0 --out deploy/dds/cluster-multicast.xml";
}

}  // namespace
}  // namespace mg::cli
