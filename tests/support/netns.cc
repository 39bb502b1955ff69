#include "tests/support/netns.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "tests/support/process.h"
#include "tests/support/wait.h"

namespace mg::testing {
namespace {

constexpr double kCommandSeconds = 30.0;  // one `ip` or `nft` command; only a hung kernel reaches it
constexpr double kEmptySeconds = 30.0;    // for SIGKILLed processes to leave a namespace
constexpr const char* kPrefix = "mgnet-";

struct CommandResult {
  int status = -1;
  std::string out;
  std::string err;
};

CommandResult run_command(const std::vector<std::string>& argv) {
  ProcessOptions o;
  o.argv = argv;
  Process p(std::move(o));
  CommandResult r;
  if (!p.started()) {
    r.err = p.start_error();
    return r;
  }
  r.status = p.finish(kCommandSeconds).status;
  r.out = p.out();
  r.err = p.err();
  return r;
}

std::string joined(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

std::string ip_path() {
  const auto ip = find_program("ip");
  if (!ip) throw std::runtime_error("network namespaces: no `ip` program (iproute2) on PATH, /usr/sbin or /sbin");
  return *ip;
}

// Runs `argv`; its standard output, or throws naming the command and its
// output when it fails.
std::string run_or_throw(const std::vector<std::string>& argv) {
  const CommandResult r = run_command(argv);
  if (r.status != 0) {
    throw std::runtime_error("`" + joined(argv) + "` failed (status " + std::to_string(r.status) + "): " + r.err +
                             r.out);
  }
  return r.out;
}

// Runs `ip args...` (run_or_throw).
std::string ip(const std::vector<std::string>& args) {
  std::vector<std::string> argv{ip_path()};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_or_throw(argv);
}

bool pid_alive(int pid) { return kill(pid, 0) == 0 || errno == EPERM; }

// SIGKILLs every process in `netns` until none is left, then deletes it.
// Never throws (a destructor's work): what fails is reported on stderr.
void remove_netns(const std::string& netns) {
  const bool empty = wait_for([&] {
    const std::vector<int> pids = netns_pids(netns);
    for (int pid : pids) kill(pid, SIGKILL);
    return pids.empty();
  }, kEmptySeconds);
  if (!empty) std::fprintf(stderr, "netns %s: processes still inside after SIGKILL\n", netns.c_str());
  const auto ip = find_program("ip");
  if (!ip) return;
  const CommandResult r = run_command({*ip, "netns", "delete", netns});
  if (r.status != 0) std::fprintf(stderr, "ip netns delete %s: %s\n", netns.c_str(), r.err.c_str());
}

// Namespaces "mgnet-<pid>-..." of test processes that no longer exist.
void remove_abandoned() {
  for (const std::string& ns : list_netns()) {
    if (ns.rfind(kPrefix, 0) != 0) continue;
    const int pid = std::atoi(ns.c_str() + std::char_traits<char>::length(kPrefix));
    if (pid > 0 && !pid_alive(pid)) remove_netns(ns);
  }
}

void check_host_name(const std::string& name) {
  bool ok = !name.empty() && name.size() <= 12;
  for (char c : name) ok = ok && ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-');
  if (!ok) throw std::runtime_error("network namespaces: host name \"" + name + "\": want 1-12 of [a-z0-9-]");
}

}  // namespace

std::optional<std::string> find_program(const std::string& name) {
  std::string dirs = std::getenv("PATH") != nullptr ? std::getenv("PATH") : "";
  dirs += ":/usr/sbin:/sbin";
  std::istringstream in(dirs);
  std::string dir;
  while (std::getline(in, dir, ':')) {
    if (dir.empty()) continue;
    const std::string path = dir + "/" + name;
    if (access(path.c_str(), X_OK) == 0) return path;
  }
  return std::nullopt;
}

std::optional<std::string> missing_netns() {
  if (geteuid() != 0) return "network namespaces need root (euid " + std::to_string(geteuid()) + ")";
  if (!find_program("ip")) return std::string("no `ip` program (iproute2) on PATH, /usr/sbin or /sbin");
  // A namespace with a bridge and a veth pair, made and removed: what
  // every network here needs from the kernel.
  const std::string probe = std::string(kPrefix) + std::to_string(getpid()) + "-probe";
  try {
    ip({"netns", "add", probe});
    ip({"-n", probe, "link", "add", "br0", "type", "bridge"});
    ip({"-n", probe, "link", "add", "va", "type", "veth", "peer", "name", "vb"});
  } catch (const std::exception& e) {
    remove_netns(probe);
    return std::string("cannot make network namespaces here: ") + e.what();
  }
  remove_netns(probe);
  return std::nullopt;
}

bool netns_required() {
  const char* v = std::getenv("MG_REQUIRE_NETNS");
  return v != nullptr && std::string(v) == "1";
}

NamespaceNetwork::NamespaceNetwork() {
  static std::atomic<int> networks{0};
  prefix_ = std::string(kPrefix) + std::to_string(getpid()) + "-" + std::to_string(networks++) + "-";
  remove_abandoned();
  switch_ns_ = netns_name("switch");
  ip({"netns", "add", switch_ns_});
  made_.push_back(switch_ns_);
  try {
    ip({"-n", switch_ns_, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0"});
    ip({"-n", switch_ns_, "link", "set", "br0", "up"});
  } catch (...) {
    remove_netns(switch_ns_);  // no destructor runs for a constructor that throws
    throw;
  }
}

NamespaceNetwork::~NamespaceNetwork() {
  // Hosts first: their processes are the ones that may still run.
  for (auto it = made_.rbegin(); it != made_.rend(); ++it) remove_netns(*it);
}

std::string NamespaceNetwork::netns_name(const std::string& name) const { return prefix_ + name; }

const NetHost& NamespaceNetwork::add_isolated(const std::string& name) {
  check_host_name(name);
  NetHost h{name, netns_name(name), "127.0.0.1", ""};
  ip({"netns", "add", h.netns});
  made_.push_back(h.netns);
  ip({"-n", h.netns, "link", "set", "lo", "up"});
  hosts_.push_back(h);
  return hosts_.back();
}

const NetHost& NamespaceNetwork::add_host(const std::string& name, const std::string& address_cidr) {
  add_isolated(name);
  NetHost& h = hosts_.back();
  h.address = address_cidr.substr(0, address_cidr.find('/'));
  h.interface = kHostInterface;
  // The pair is made inside the switch namespace with its other end moved
  // straight into the host: it never exists in the machine's namespace.
  const std::string port = "p-" + name;
  ip({"-n", switch_ns_, "link", "add", port, "type", "veth", "peer", "name", h.interface, "netns", h.netns});
  ip({"-n", switch_ns_, "link", "set", port, "master", "br0"});
  ip({"-n", switch_ns_, "link", "set", port, "up"});
  ip({"-n", h.netns, "addr", "add", address_cidr, "dev", h.interface});
  ip({"-n", h.netns, "link", "set", h.interface, "up"});
  return h;
}

std::vector<std::string> NamespaceNetwork::exec_prefix(const NetHost& host) const {
  return {ip_path(), "netns", "exec", host.netns};
}

std::string NamespaceNetwork::run_in(const NetHost& host, const std::vector<std::string>& argv) const {
  std::vector<std::string> full = exec_prefix(host);
  full.insert(full.end(), argv.begin(), argv.end());
  return run_or_throw(full);
}

void NamespaceNetwork::set_link(const NetHost& host, bool up) const {
  if (host.interface.empty()) throw std::runtime_error("network namespaces: host " + host.name + " has no link");
  ip({"-n", host.netns, "link", "set", host.interface, up ? "up" : "down"});
}

std::vector<std::string> NamespaceNetwork::namespaces() const { return made_; }

ProcessOptions in_namespace(const NamespaceNetwork& net, const NetHost& host, const std::vector<std::string>& argv,
                            const std::string& dir, const std::string& name) {
  ProcessOptions o;
  o.argv = net.exec_prefix(host);
  o.argv.insert(o.argv.end(), argv.begin(), argv.end());
  o.cwd = dir;
  o.stdout_path = dir + "/" + name + ".out";
  o.stderr_path = dir + "/" + name + ".err";
  return o;
}

std::vector<std::string> list_netns() {
  const auto ipp = find_program("ip");
  if (!ipp) return {};
  const CommandResult r = run_command({*ipp, "netns", "list"});
  std::vector<std::string> out;
  std::istringstream in(r.out);
  std::string line;
  // "name" or "name (id: 3)".
  while (std::getline(in, line)) {
    const std::string name = line.substr(0, line.find(' '));
    if (!name.empty()) out.push_back(name);
  }
  return out;
}

std::vector<int> netns_pids(const std::string& netns) {
  const auto ipp = find_program("ip");
  if (!ipp) return {};
  const CommandResult r = run_command({*ipp, "netns", "pids", netns});
  std::vector<int> out;
  std::istringstream in(r.out);
  int pid = 0;
  while (in >> pid) out.push_back(pid);
  return out;
}

}  // namespace mg::testing
