// NamespaceNetwork (netns.h): hosts with their addresses on a bridge that
// lives in the switch namespace, links taken down and up, and the
// destructor leaving neither a namespace nor a process behind.
#include "tests/support/netns.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/process.h"
#include "tests/support/wait.h"

namespace mg::testing {
namespace {

bool has_netns(const std::string& name) {
  const std::vector<std::string> all = list_netns();
  return std::find(all.begin(), all.end(), name) != all.end();
}

// Whether `pid` is a process that has not exited (a zombie has).
bool alive(pid_t pid) {
  // read(2), not a stream: the file of a process that ends while it is
  // read fails with ESRCH.
  const int fd = ::open(("/proc/" + std::to_string(pid) + "/stat").c_str(), O_RDONLY);
  if (fd < 0) return false;
  char buf[512];
  const ssize_t n = ::read(fd, buf, sizeof buf);
  ::close(fd);
  if (n <= 0) return false;
  const std::string text(buf, static_cast<std::size_t>(n));
  const std::size_t paren = text.rfind(')');
  return paren != std::string::npos && paren + 2 < text.size() && text[paren + 2] != 'Z';
}

// `ip -o link show DEV` in the host's namespace: one line with the flags.
std::string link_line(const NamespaceNetwork& net, const NetHost& host) {
  return net.run_in(host, {*find_program("ip"), "-o", "link", "show", host.interface});
}

bool link_up(const std::string& line) {
  const std::string flags = line.substr(line.find('<'), line.find('>') - line.find('<') + 1);
  return flags.find("<UP") != std::string::npos || flags.find(",UP") != std::string::npos;
}

TEST(Netns, HostsHaveTheirAddressesOnABridgeInTheSwitchNamespace) {
  MG_REQUIRE_NETNS();
  NamespaceNetwork net;
  const NetHost& a = net.add_host("a", "10.231.9.1/24");
  const NetHost& b = net.add_host("b", "10.231.9.2/24");
  EXPECT_EQ(a.address, "10.231.9.1");
  EXPECT_EQ(b.interface, kHostInterface);
  const std::string ip = *find_program("ip");
  EXPECT_NE(net.run_in(a, {ip, "-o", "addr", "show", "mg0"}).find("10.231.9.1/24"), std::string::npos);
  EXPECT_NE(net.run_in(b, {ip, "-o", "addr", "show", "lo"}).find("127.0.0.1"), std::string::npos);
  EXPECT_TRUE(link_up(link_line(net, a)));
  // Both ports are on the bridge of the switch namespace ...
  ProcessOptions o;
  o.argv = {ip, "-n", net.switch_netns(), "-o", "link", "show", "master", "br0"};
  Process ports(std::move(o));
  ASSERT_EQ(ports.finish(30.0).status, 0) << ports.err();
  EXPECT_NE(ports.out().find("p-a@"), std::string::npos) << ports.out();
  EXPECT_NE(ports.out().find("p-b@"), std::string::npos) << ports.out();
  // ... and nothing of the network is in the machine's own namespace.
  ProcessOptions root;
  root.argv = {ip, "-o", "link", "show"};
  Process links(std::move(root));
  ASSERT_EQ(links.finish(30.0).status, 0);
  EXPECT_EQ(links.out().find("p-a@"), std::string::npos) << links.out();
  EXPECT_EQ(links.out().find(net.switch_netns()), std::string::npos);
}

TEST(Netns, SetLinkTakesTheHostsInterfaceDownAndUp) {
  MG_REQUIRE_NETNS();
  NamespaceNetwork net;
  const NetHost& a = net.add_host("a", "10.231.9.1/24");
  net.set_link(a, false);
  EXPECT_FALSE(link_up(link_line(net, a))) << link_line(net, a);
  net.set_link(a, true);
  EXPECT_TRUE(link_up(link_line(net, a))) << link_line(net, a);
  const NetHost& lonely = net.add_isolated("lonely");
  EXPECT_THROW(net.set_link(lonely, false), std::runtime_error);
  EXPECT_THROW(net.add_host("Not_A_Name", "10.231.9.3/24"), std::runtime_error);
}

TEST(Netns, TheDestructorKillsEveryProcessInsideAndRemovesTheNamespaces) {
  MG_REQUIRE_NETNS();
  std::vector<std::string> names;
  pid_t detached = 0;
  // Both outlive the network on purpose: nothing but the network ends them.
  std::unique_ptr<Process> starter;
  std::unique_ptr<Process> sleeper;
  {
    NamespaceNetwork net;
    const NetHost& a = net.add_host("a", "10.231.9.1/24");
    const NetHost& solo = net.add_isolated("solo");
    names = net.namespaces();
    ASSERT_EQ(names.size(), 3u);
    for (const auto& n : names) EXPECT_TRUE(has_netns(n)) << n;
    // The starter leaves a process behind in a session of its own, out of
    // the starter's process group: only the namespace still knows it.
    ProcessOptions o;
    o.argv = net.exec_prefix(a);
    o.argv.insert(o.argv.end(), {"/bin/sh", "-c", "setsid sleep 600 >/dev/null 2>&1 & echo $!; exec sleep 600"});
    starter = std::make_unique<Process>(std::move(o));
    ASSERT_TRUE(wait_for([&] { return starter->out().find('\n') != std::string::npos; }, 30.0)) << starter->err();
    detached = static_cast<pid_t>(std::atoi(starter->out().c_str()));
    ASSERT_GT(detached, 0) << starter->out();
    ASSERT_TRUE(wait_for([&] {
      const pid_t group = getpgid(detached);
      return group > 0 && group != starter->pid();
    }, 30.0));
    ProcessOptions s;
    s.argv = net.exec_prefix(solo);
    s.argv.insert(s.argv.end(), {"/bin/sleep", "600"});
    sleeper = std::make_unique<Process>(std::move(s));
    ASSERT_TRUE(wait_for([&] { return netns_pids(solo.netns).size() == 1 && netns_pids(a.netns).size() == 2; }, 30.0));
  }
  for (const auto& n : names) EXPECT_FALSE(has_netns(n)) << n;
  EXPECT_EQ(starter->wait(30.0), std::optional<int>(128 + SIGKILL));
  EXPECT_EQ(sleeper->wait(30.0), std::optional<int>(128 + SIGKILL));
  EXPECT_TRUE(wait_for([&] { return !alive(detached); }, 30.0)) << "pid " << detached << " still alive";
}

}  // namespace
}  // namespace mg::testing
