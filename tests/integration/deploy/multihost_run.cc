#include "tests/integration/deploy/multihost_run.h"

#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <optional>

#include <gtest/gtest.h>

#include "tests/integration/runtime/child_process.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"

namespace mg::testing {
namespace {

// tests/data/two_tier.toml, small: two walking replicas promote into a pool
// that seeds a light-following ground with vision; `tournaments` per ground.
std::string topology_text(int tournaments) {
  const std::string sizes = "population = 12\ntournaments = " + std::to_string(tournaments) +
                            "\nround_size = 2\neval_seconds = 2.0";
  return fill_test_data("two_tier.toml",
                        {{"name", "multihost"},
                         {"seed", "31"},
                         {"walk", "replicas = 2\n" + sizes},
                         {"more_grounds", ""},
                         {"vision", "\"svd\", \"sva\""},
                         {"follow", sizes},
                         {"light", "start_distance = 5.0, sensing_radius = 10.0"}});
}

std::string write_topology(const std::string& dir, int tournaments) {
  const std::string path = dir + "/multihost.toml";
  write_file(path, topology_text(tournaments));
  return path;
}

std::size_t count(const std::string& text, const std::string& needle) { return lines_with(text, needle).size(); }

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// The log line's time stamp ("HH:MM:SS.mmm ...", coordinator/service/
// log_line.h) in seconds of the day; nullopt for another line.
std::optional<double> stamp_of(const std::string& line) {
  int h = 0, m = 0, s = 0, ms = 0;
  if (std::sscanf(line.c_str(), "%2d:%2d:%2d.%3d", &h, &m, &s, &ms) != 4) return std::nullopt;
  return h * 3600.0 + m * 60.0 + s + ms / 1000.0;
}

// Seconds from the stamp of line `from` to the stamp of line `to` (both
// logs of this machine's clock; a run that crosses midnight wraps).
double stamp_gap(const std::string& from, const std::string& to) {
  const auto a = stamp_of(from);
  const auto b = stamp_of(to);
  if (!a || !b) return -1.0;
  return *b >= *a ? *b - *a : *b + 86400.0 - *a;
}

// Writes the DDS configuration of `host` with `morphogrid dds-config`, run
// in the host's namespace as it would be on that host; its path, or ""
// (the test has failed). The loopback run uses deploy/dds/loopback.xml.
std::string dds_config(const NamespaceNetwork& net, const NetHost& host, Discovery d, const std::string& peers,
                       const std::string& dir) {
  if (d == Discovery::kLoopback) return source_dir() + "/deploy/dds/loopback.xml";
  const std::string path = dir + "/" + host.name + ".xml";
  std::vector<std::string> argv = net.exec_prefix(host);
  argv.push_back(cli_path());
  argv.push_back("dds-config");
  if (d == Discovery::kMulticast) {
    argv.push_back("--multicast");
  } else {
    argv.insert(argv.end(), {"--peers", peers});
  }
  argv.insert(argv.end(), {"--interface", host.interface, "--domain", std::to_string(kDomain), "--out", path});
  ProcessOptions o;
  o.argv = argv;
  Process p(std::move(o));
  const int status = p.finish(60.0).status;
  EXPECT_EQ(status, 0) << "dds-config for " << host.name << ": " << p.start_error() << p.err();
  return status == 0 ? path : "";
}

// A `morphogrid` process in `host`'s namespace with CYCLONEDDS_URI on
// `config`; standard output and error in <dir>/<name>.out and .err.
std::unique_ptr<Process> start_in(const NamespaceNetwork& net, const NetHost& host, const std::string& config,
                                  const std::vector<std::string>& args, const std::string& dir,
                                  const std::string& name) {
  std::vector<std::string> argv = {cli_path()};
  argv.insert(argv.end(), args.begin(), args.end());
  ProcessOptions o = in_namespace(net, host, argv, dir, name);
  o.env = {{"CYCLONEDDS_URI", "file://" + config}};
  auto p = std::make_unique<Process>(std::move(o));
  EXPECT_TRUE(p->started()) << name << ": " << p->start_error();
  return p;
}

// The coordinator's lines about worker `name` (its id starts "<name>.")
// that contain `what`.
std::vector<std::string> about_worker(const std::string& log, const std::string& name, const std::string& what) {
  std::vector<std::string> out;
  for (const std::string& line : lines_with(log, "worker " + name + ".")) {
    if (line.find(what) != std::string::npos) out.push_back(line);
  }
  return out;
}

// The creatures of a worker's "done: N batches, M creatures, ..." line; -1
// without one.
long creatures_done(const std::string& worker_log) {
  const auto lines = lines_with(worker_log, ": done: ");
  if (lines.empty()) return -1;
  long batches = 0, creatures = 0;
  const std::string& line = lines.back();
  if (std::sscanf(line.c_str() + line.find(": done: ") + 8, "%ld batches, %ld creatures", &batches, &creatures) != 2) {
    return -1;
  }
  return creatures;
}

}  // namespace

const char* discovery_name(Discovery d) {
  switch (d) {
    case Discovery::kLoopback: return "one host, loopback";
    case Discovery::kMulticast: return "3 namespaces, multicast";
    case Discovery::kUnicast: return "3 namespaces, unicast peers";
  }
  return "";
}

double RunResult::evaluations_per_s() const {
  const double s = summary.value("seconds", 0.0);
  return s > 0.0 ? summary.value("evaluations", 0) / s : 0.0;
}

long RunResult::counter(const std::string& name) const {
  return summary.value("counters", nlohmann::json::object()).value(name, -1L);
}

std::string worker_name(std::size_t i) { return "w" + std::to_string(i + 1); }

namespace {

// `morphogrid digest --db` of `db` (no DDS: it reads the file).
std::string db_digest(const std::string& db) {
  const CliResult r = run_cli({"digest", "--db", db}, {});
  EXPECT_EQ(r.status, 0) << r.err;
  std::string d = r.out;
  while (!d.empty() && (d.back() == '\n' || d.back() == ' ')) d.pop_back();
  return d;
}

// The one-host run: the coordinator and both workers in one namespace with
// `lo` alone, on deploy/dds/loopback.xml. Its digest is the reference
// every namespace run must reach.
RunResult one_host_run(int tournaments) {
  const TestDir tmp("one-host");
  NamespaceNetwork net;
  const NetHost& host = net.add_isolated("host");
  Deployment run(net, host, {&host, &host},
                 {{host.name, dds_config(net, host, Discovery::kLoopback, "", tmp.path())}}, tmp.path(), tournaments);
  run.start();
  if (::testing::Test::HasFatalFailure()) return {};
  RunResult r = run.finish();
  EXPECT_EQ(db_digest(r.db), r.digest());
  return r;
}

// Waits until results flow and `worker` holds a batch it has not
// published (by its log), so that the cut catches work in its hands.
bool holds_unpublished_batch(Process& worker) {
  return wait_for([&] {
    const std::string log = worker.err();
    const std::size_t published = count(log, " published batch ");
    return published >= 2 && count(log, " accepted batch ") > published;
  }, kStateTimeout);
}

// nftables rules dropping 1 % of the packets a host sends on its link and
// 1 % of those it receives, counted.
constexpr const char* kLossRules =
    "table inet mg_loss {\n"
    "  chain input { type filter hook input priority 0; policy accept;\n"
    "    iifname \"mg0\" numgen random mod 100 < 1 counter drop; }\n"
    "  chain output { type filter hook output priority 0; policy accept;\n"
    "    oifname \"mg0\" numgen random mod 100 < 1 counter drop; }\n"
    "}\n";

}  // namespace

Deployment::Deployment(const NamespaceNetwork& net, const NetHost& coordinator, std::vector<const NetHost*> workers,
                       std::map<std::string, std::string> configs, const std::string& dir, int tournaments)
    : net_(net), coordinator_host_(coordinator), worker_hosts_(std::move(workers)), configs_(std::move(configs)),
      dir_(dir), tournaments_(tournaments) {}

void Deployment::start() {
  start_coordinator("coordinator");
  if (::testing::Test::HasFatalFailure()) return;
  std::vector<std::chrono::steady_clock::time_point> started;
  for (std::size_t i = 0; i < worker_hosts_.size(); ++i) {
    const NetHost& h = *worker_hosts_[i];
    started.push_back(std::chrono::steady_clock::now());
    workers_.push_back(start_in(net_, h, configs_.at(h.name),
                                {"worker", "--domain", std::to_string(kDomain), "--name", worker_name(i), "--procs",
                                 "1", "--log-batches"},
                                dir_, worker_name(i)));
  }
  await_joins(started);
}

void Deployment::restart_coordinator() {
  coordinator_->signal(SIGKILL);
  ASSERT_EQ(coordinator_->wait(30.0), std::optional<int>(128 + SIGKILL));
  killed_logs_ += coordinator_->err();
  start_coordinator("coordinator-" + std::to_string(++restarts_));
  if (::testing::Test::HasFatalFailure()) return;
  // The workers' statuses are TRANSIENT_LOCAL: the new coordinator finds both.
  ASSERT_TRUE(wait_for([&] {
    const std::string log = coordinator_->err();
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      if (about_worker(log, worker_name(i), " joined: ").empty()) return false;
    }
    return true;
  }, kStateTimeout)) << "the restarted coordinator did not find every worker\n" << coordinator_->err();
}

RunResult Deployment::finish() {
  const auto status = coordinator_->wait(kRunTimeout + 30.0);
  EXPECT_EQ(status, std::optional<int>(0)) << coordinator_->err();
  result_.coordinator_log = killed_logs_ + coordinator_->err();
  result_.db = dir_ + "/run.db";
  result_.summary = nlohmann::json::parse(coordinator_->out(), nullptr, false);
  EXPECT_FALSE(result_.summary.is_discarded()) << coordinator_->out() << result_.coordinator_log;
  if (result_.summary.is_discarded()) result_.summary = {{"counters", nlohmann::json::object()}};
  for (std::size_t i = 0; i < workers_.size(); ++i) {
    workers_[i]->signal(SIGTERM);
    EXPECT_EQ(workers_[i]->wait(60.0), std::optional<int>(0)) << workers_[i]->err();
    result_.creatures[worker_name(i)] = creatures_done(workers_[i]->err());
  }
  return result_;
}

void Deployment::start_coordinator(const std::string& name) {
  const std::vector<std::string> args{"coordinator", "--db", dir_ + "/run.db", write_topology(dir_, tournaments_),
                                      "--domain", std::to_string(kDomain), "--batch-creatures", "3",
                                      "--min-workers", std::to_string(worker_hosts_.size()), "--timeout",
                                      std::to_string(kRunTimeout), "--sync", "normal", "--json"};
  coordinator_ = start_in(net_, coordinator_host_, configs_.at(coordinator_host_.name), args, dir_, name);
  ASSERT_TRUE(wait_for([&] { return count(coordinator_->err(), " experiments, database ") > 0; }, kStateTimeout))
      << coordinator_->err();
}

// Polls for every worker's "joined" line at once, so that each one's time
// is taken when it appears.
void Deployment::await_joins(const std::vector<std::chrono::steady_clock::time_point>& started) {
  const bool all = wait_for([&] {
    const std::string log = coordinator_->err();
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      const std::string name = worker_name(i);
      if (result_.discovery_s.contains(name) || about_worker(log, name, " joined: ").empty()) continue;
      result_.discovery_s[name] = seconds_since(started[i]);
    }
    return result_.discovery_s.size() == workers_.size();
  }, kStateTimeout);
  ASSERT_TRUE(all) << "not every worker joined\n" << coordinator_->err();
  for (std::size_t i = 0; i < workers_.size(); ++i) {
    const std::string name = worker_name(i);
    const auto serving = lines_with(workers_[i]->err(), " serving with ");
    const auto joined = about_worker(coordinator_->err(), name, " joined: ");
    if (!serving.empty()) result_.dds_discovery_s[name] = stamp_gap(serving.front(), joined.front());
  }
}

// Once per test process and topology: every test compares with it, and
// the first test measures the namespace runs right after it.
const RunResult& reference_run(int tournaments) {
  static std::map<int, RunResult> references;
  if (!references.contains(tournaments)) references[tournaments] = one_host_run(tournaments);
  return references.at(tournaments);
}

RunResult three_host_run(ThreeHosts& hosts, Discovery d, const std::string& dir,
                         const std::function<void(Deployment&)>& during, int tournaments) {
  std::map<std::string, std::string> configs;
  for (const NetHost* h : hosts.all()) {
    configs[h->name] = dds_config(hosts.net, *h, d, hosts.peers(), dir);
    if (configs[h->name].empty()) return {};
  }
  Deployment run(hosts.net, hosts.coordinator, {&hosts.w1, &hosts.w2}, configs, dir, tournaments);
  run.start();
  if (::testing::Test::HasFatalFailure()) return {};
  if (during) during(run);
  if (::testing::Test::HasFatalFailure()) return {};  // the processes are ended, not waited for
  RunResult r = run.finish();
  EXPECT_EQ(db_digest(r.db), r.digest());
  return r;
}

// The same work as the reference, with both workers evaluating.
void expect_same_work(const RunResult& r, const RunResult& reference) {
  EXPECT_EQ(r.digest().size(), 32u) << r.coordinator_log;
  EXPECT_EQ(r.digest(), reference.digest()) << r.coordinator_log;
  EXPECT_GE(r.counter("workers_seen"), 2);
  EXPECT_EQ(r.counter("rounds_failed"), 0);
  for (std::size_t i = 0; i < 2; ++i) {
    const std::string name = worker_name(i);
    EXPECT_GT(r.creatures.count(name) ? r.creatures.at(name) : -1, 0) << name << " evaluated nothing";
  }
}

void figure(const std::string& key, const std::string& text) {
  std::printf("multihost: %s\n", text.c_str());
  std::fflush(stdout);
  ::testing::Test::RecordProperty(key, text);
}

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

void print_run(const std::string& key, Discovery d, const RunResult& r) {
  std::string text = std::string(discovery_name(d)) + ": " + std::to_string(r.summary.value("evaluations", 0)) +
                     " evaluations in " + fixed(r.summary.value("seconds", 0.0), 2) + " s = " +
                     fixed(r.evaluations_per_s(), 1) + " evaluations/s; discovery (worker start to joined)";
  for (const auto& [name, s] : r.discovery_s) {
    text += " " + name + " " + fixed(s, 3) + " s";
    if (r.dds_discovery_s.contains(name)) text += " (DDS " + fixed(r.dds_discovery_s.at(name), 3) + " s)";
  }
  for (const auto& [name, n] : r.creatures) text += "; " + name + " " + std::to_string(n) + " creatures";
  figure(key, text);
}

Cut cut_until_lost(const NamespaceNetwork& net, const NetHost& host, Deployment& run, std::size_t i) {
  Cut cut;
  Process& coordinator = run.coordinator();
  const std::string name = worker_name(i);
  const auto about = [&](const char* what) { return about_worker(coordinator.err(), name, what).size(); };
  while (cut.cuts < 5 && cut.requeued <= 0) {
    ++cut.cuts;
    if (!holds_unpublished_batch(run.worker(i))) {
      ADD_FAILURE() << name << " never held an unpublished batch\n" << run.worker(i).err();
      return cut;
    }
    const std::size_t lost_before = about(" lost; ");
    const std::size_t joined_before = about(" joined: ");
    net.set_link(host, false);
    const auto down = std::chrono::steady_clock::now();
    const bool lost =
        wait_for([&] { return about(" lost; ") > lost_before || !coordinator.running(); }, kStateTimeout) &&
        about(" lost; ") > lost_before;
    cut.lost_after_s = seconds_since(down);
    net.set_link(host, true);
    if (!lost) {
      ADD_FAILURE() << "the coordinator never declared " << name << " lost\n" << coordinator.err();
      return cut;
    }
    const std::string line = about_worker(coordinator.err(), name, " lost; ").back();
    cut.requeued = std::atol(line.c_str() + line.find(" lost; ") + 7);
    wait_for([&] { return about(" joined: ") > joined_before || !coordinator.running(); }, kStateTimeout);
    cut.rejoined = about(" joined: ") > joined_before;
  }
  return cut;
}

void drop_one_percent(const ThreeHosts& hosts, const std::string& nft, const std::string& dir) {
  const std::string rules = dir + "/loss.nft";
  write_file(rules, kLossRules);
  for (const NetHost* h : hosts.all()) hosts.net.run_in(*h, {nft, "-f", rules});
}

long dropped_packets(const ThreeHosts& hosts, const std::string& nft) {
  long total = 0;
  for (const NetHost* h : hosts.all()) {
    const std::string table = hosts.net.run_in(*h, {nft, "list", "table", "inet", "mg_loss"});
    for (std::size_t at = table.find("packets "); at != std::string::npos; at = table.find("packets ", at + 1)) {
      total += std::atol(table.c_str() + at + 8);
    }
  }
  return total;
}

}  // namespace mg::testing
