// deploy/container/ (label slow): the Containerfile built with podman and
// no image registry (deploy/container/offline.sh: Debian 12 base images
// made by mmdebstrap, the build with --network none), and the image runs
// experiments/smoke.toml (`morphogrid run`, its entrypoint) to the digest
// of this build's `morphogrid run`. The runtime image holds no build
// tools or -dev packages. Each step's time is printed.
//
// And deploy/systemd/'s units under a real systemd, as the init of a
// container (offline.sh systemd-base) with this build's installed tree
// mounted at /usr/local: every hardening option in force, the coordinator
// and a worker take a topology to the digest of `morphogrid run`, a
// SIGKILLed coordinator is started again, and both units stop cleanly.
//
// DDS runs only inside the containers, each with a network namespace of
// its own (--network none): the host's `morphogrid run` evaluates in
// process (--workers 0). So the test may run from the host's namespace,
// as podman needs (its cgroups are not visible from `ip netns exec`).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/deploy/install_tree.h"
#include "tests/support/process.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"

namespace mg::testing {
namespace {

struct Ran {
  int status = -1;
  std::string out, err;
  double seconds = 0;
};

// deploy/container/offline.sh with `args`, to its end or `timeout_s`.
Ran offline(const std::vector<std::string>& args, double timeout_s, const std::string& log_dir) {
  ProcessOptions o;
  o.argv = {source_dir() + "/deploy/container/offline.sh"};
  o.argv.insert(o.argv.end(), args.begin(), args.end());
  o.stdout_path = log_dir + "/" + args.front() + ".out";
  o.stderr_path = log_dir + "/" + args.front() + ".err";
  const auto t0 = std::chrono::steady_clock::now();
  Process p(o);
  Ran r;
  if (!p.started()) {
    r.err = p.start_error();
    return r;
  }
  const Process::Finished f = p.finish(timeout_s);
  r.status = f.timed_out ? -1 : f.status;
  r.out = p.out();
  r.err = p.err();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// The text after the last line's "digest " in a `morphogrid run` summary.
std::string summary_digest(const std::string& out) {
  std::smatch m;
  std::string found;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (std::regex_match(line, m, std::regex("\\s*digest ([0-9a-f]{32})"))) found = m[1];
  }
  return found;
}

std::string tail(const std::string& s) { return s.size() > 4000 ? s.substr(s.size() - 4000) : s; }

TEST(Container, ImageBuiltWithoutARegistryRunsTheSmokeTopologyToTheHostDigest) {
  const TestDir dir("container");
  const std::string smoke = source_dir() + "/experiments/smoke.toml";
  const CliResult host = run_cli({"run", smoke, "--db", dir.file("host.db"), "--workers", "0", "--quiet", "--no-figures"});
  ASSERT_EQ(host.status, 0) << host.err;
  const std::string expected = summary_digest(host.out);
  ASSERT_EQ(expected.size(), 32u) << host.out;

  const Ran setup = offline({"setup"}, 2400.0, dir.path());
  ASSERT_EQ(setup.status, 0) << tail(setup.out) << tail(setup.err);
  std::printf("base images: %.0f s\n", setup.seconds);

  const std::string image = "localhost/morphogrid-test:" + std::to_string(getpid());
  // Two compile jobs: the machine is shared.
  const Ran build = offline({"build", image, "--no-cache", "--build-arg", "MG_BUILD_JOBS=2"}, 3600.0, dir.path());
  ASSERT_EQ(build.status, 0) << tail(build.out) << tail(build.err);
  std::printf("image build (--network none, --no-cache): %.0f s\n", build.seconds);

  // Only the runtime libraries: no compiler, no cmake, no -dev package.
  const Ran packages = offline({"podman", "run", "--rm", "--entrypoint", "/usr/bin/dpkg-query", image, "-W",
                                "-f", "${Package}\\n"},
                               300.0, dir.path());
  ASSERT_EQ(packages.status, 0) << packages.err;
  EXPECT_FALSE(std::regex_search(packages.out, std::regex("(^|\\n)(cmake|g\\+\\+|gcc|[a-z0-9.+-]*-dev)\\n")))
      << packages.out;
  EXPECT_NE(packages.out.find("libode8\n"), std::string::npos) << packages.out;

  const Ran run = offline({"podman", "run", "--rm", "--network", "none", "-v", source_dir() + "/experiments:/experiments:ro",
                           image, "run", "/experiments/smoke.toml", "--db", "/var/lib/morphogrid/smoke.db", "--quiet",
                           "--no-figures"},
                          600.0, dir.path());
  ASSERT_EQ(run.status, 0) << run.out << run.err;
  std::printf("smoke run in the container: %.1f s, digest %s\n", run.seconds, summary_digest(run.out).c_str());
  EXPECT_EQ(summary_digest(run.out), expected) << run.out;

  // The image and its build stage go; the base images stay for the next build.
  const Ran removed = offline({"podman", "rmi", image}, 300.0, dir.path());
  EXPECT_EQ(removed.status, 0) << removed.err;
  offline({"podman", "image", "prune", "-f"}, 300.0, dir.path());
}

// A container with systemd as its init, removed with the object.
class SystemdContainer {
 public:
  SystemdContainer(const std::string& image, const std::string& tree, const std::string& etc, const std::string& dir)
      : name_("mg-systemd-" + std::to_string(getpid())), dir_(dir) {
    const Ran r = offline({"podman", "run", "-d", "--name", name_, "--systemd=always", "--network", "none", "-v",
                           tree + "/usr/local:/usr/local:ro", "-v", etc + ":/etc/morphogrid:ro", image, "/sbin/init"},
                          120.0, dir_);
    started_ = r.status == 0;
    start_error_ = r.err;
  }
  ~SystemdContainer() { offline({"podman", "rm", "-f", "-t", "0", name_}, 120.0, dir_); }
  bool started() const { return started_; }
  const std::string& start_error() const { return start_error_; }
  // A command in the container; its standard output without the last newline.
  std::string exec(const std::vector<std::string>& command, int* status = nullptr) const {
    std::vector<std::string> args = {"podman", "exec", name_};
    args.insert(args.end(), command.begin(), command.end());
    const Ran r = offline(args, 120.0, dir_);
    if (status != nullptr) *status = r.status;
    std::string out = r.out;
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return out;
  }
  std::string property(const std::string& unit, const std::string& name) const {
    return exec({"systemctl", "show", "-p", name, "--value", unit});
  }

 private:
  std::string name_, dir_, start_error_;
  bool started_ = false;
};

std::string one_ground_topology() {
  return "[experiment]\nname = \"systemd-init\"\nseed = 11\n\n[[grounds]]\nname = \"walk\"\ntier = 1\n"
         "task = \"walk\"\nsource = \"random\"\npopulation = 8\ntournaments = 12\neval_seconds = 1.5\n";
}

// /etc/morphogrid of the container: loopback DDS, the topology, env files.
void write_etc(const std::string& etc) {
  std::filesystem::create_directories(etc);
  write_file(etc + "/loopback.xml", read_file(source_dir() + "/deploy/dds/loopback.xml"));
  write_file(etc + "/topology.toml", one_ground_topology());
  write_file(etc + "/dds.env", "CYCLONEDDS_URI=file:///etc/morphogrid/loopback.xml\nMORPHOGRID_DOMAIN=192\n");
  write_file(etc + "/coordinator.env",
             "MORPHOGRID_DB=/var/lib/morphogrid/study.db\n"
             "MORPHOGRID_COORDINATOR_ARGS=\"--json --min-workers 1 --timeout 120 /etc/morphogrid/topology.toml\"\n");
  write_file(etc + "/serve.env", "MORPHOGRID_DB=/var/lib/morphogrid/serve.db\nMORPHOGRID_COORDINATOR_ARGS=--serve\n");
}

bool wait_property(const SystemdContainer& c, const std::string& unit, const std::string& name,
                   const std::string& value, double timeout_s) {
  return wait_for([&] { return c.property(unit, name) == value; }, timeout_s);
}

TEST(Container, SystemdRunsTheUnitsWithTheirHardening) {
  const TestDir dir("systemd");
  const std::string topology = dir.file("topology.toml");
  write_file(topology, one_ground_topology());
  const CliResult ref = run_cli({"run", topology, "--db", dir.file("ref.db"), "--workers", "0", "--quiet", "--no-figures"});
  ASSERT_EQ(ref.status, 0) << ref.err;
  const std::string expected = summary_digest(ref.out);

  const Ran base = offline({"systemd-base"}, 1800.0, dir.path());
  ASSERT_EQ(base.status, 0) << tail(base.out) << tail(base.err);
  ASSERT_EQ(install_into(dir.file("tree")), "");
  write_etc(dir.file("etc"));
  std::string image = base.out;  // its last line
  while (!image.empty() && image.back() == '\n') image.pop_back();
  image = image.substr(image.rfind('\n') + 1);
  const SystemdContainer c(image, dir.file("tree"), dir.file("etc"), dir.path());
  ASSERT_TRUE(c.started()) << c.start_error();
  ASSERT_TRUE(wait_for([&] { const std::string s = c.exec({"systemctl", "is-system-running"});
                             return s == "running" || s == "degraded"; }, 120.0));
  c.exec({"systemd-sysusers"});
  c.exec({"systemctl", "daemon-reload"});
  const std::string coordinator = "morphogrid-coordinator.service", worker = "morphogrid-worker@1.service";
  int status = -1;
  c.exec({"systemctl", "start", worker, coordinator}, &status);
  ASSERT_EQ(status, 0) << c.exec({"journalctl", "--no-pager", "-n", "50"});

  // Without --serve the coordinator ends when the topology is done.
  ASSERT_TRUE(wait_property(c, coordinator, "ActiveState", "inactive", 180.0)) << c.exec({"journalctl", "-u", coordinator});
  EXPECT_EQ(c.property(coordinator, "Result"), "success");
  const std::string journal = c.exec({"journalctl", "-u", coordinator, "-o", "cat", "--no-pager"});
  EXPECT_NE(journal.find("\"digest\":\"" + expected + "\""), std::string::npos) << journal;
  const std::string exposure = c.exec({"systemd-analyze", "security", "--no-pager", coordinator});
  std::printf("%s\n", exposure.substr(exposure.rfind("Overall")).c_str());

  // With --serve: SIGKILL is a failure, restarted after RestartSec=; stop is clean.
  c.exec({"sh", "-c", "mkdir -p /run/systemd/system/" + coordinator + ".d && printf '[Service]\\nEnvironmentFile=/etc/morphogrid/serve.env\\n' > /run/systemd/system/" + coordinator + ".d/serve.conf && systemctl daemon-reload"});
  c.exec({"systemctl", "start", coordinator});
  ASSERT_TRUE(wait_property(c, coordinator, "ActiveState", "active", 60.0));
  c.exec({"sh", "-c", "kill -KILL $(systemctl show -p MainPID --value " + coordinator + ")"});
  ASSERT_TRUE(wait_property(c, coordinator, "NRestarts", "1", 60.0)) << c.exec({"journalctl", "-u", coordinator});
  ASSERT_TRUE(wait_property(c, coordinator, "ActiveState", "active", 60.0));
  for (const std::string& unit : {coordinator, worker}) {
    c.exec({"systemctl", "stop", unit}, &status);
    EXPECT_EQ(status, 0) << unit;
    EXPECT_EQ(c.property(unit, "Result"), "success") << unit << c.exec({"journalctl", "-u", unit});
  }
  EXPECT_NE(c.exec({"journalctl", "-u", worker, "-o", "cat"}).find("done: "), std::string::npos);
}

}  // namespace
}  // namespace mg::testing
