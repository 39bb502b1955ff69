// deploy/container/ (label slow): the Containerfile built with podman and
// no image registry (deploy/container/offline.sh: Debian 12 base images
// made by mmdebstrap, the build with --network none), and the image runs
// experiments/smoke.toml (`morphogrid run`, its entrypoint) to the digest
// of this build's `morphogrid run`. The runtime image holds no build
// tools or -dev packages. Each step's time is printed.
#include <unistd.h>

#include <chrono>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/process.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"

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
  const CliResult host = run_cli({"run", smoke, "--db", dir.file("host.db"), "--quiet", "--no-figures"});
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

  const Ran removed = offline({"podman", "rmi", image}, 300.0, dir.path());
  EXPECT_EQ(removed.status, 0) << removed.err;
}

}  // namespace
}  // namespace mg::testing
