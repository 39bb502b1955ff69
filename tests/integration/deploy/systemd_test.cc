// deploy/systemd/: the units pass `systemd-analyze verify` against a tree
// installed by `cmake --install`, their command lines (with the shipped
// environment files) name only real options, and the coordinator and
// worker units' ExecStart= lines, run as systemd would run them, take a
// topology over loopback DDS to the digest of `morphogrid run`.
//
// The installed tree is a TestDir with this build installed under
// /usr/local (DESTDIR), the prefix the units name; its etc/morphogrid/
// holds the environment files. Nothing needs a running systemd.
#include <signal.h>

#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/deploy/cli_options.h"
#include "tests/integration/deploy/install_tree.h"
#include "tests/integration/deploy/unit_file.h"
#include "tests/integration/runtime/child_process.h"
#include "tests/integration/security/pki.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

namespace fs = std::filesystem;

constexpr int kDomain = 191;  // this folder's DDS domain id
constexpr double kRunTimeout = 120.0;
const char* const kCoordinatorUnit = "morphogrid-coordinator.service";
const char* const kWorkerUnit = "morphogrid-worker@.service";

std::string unit_source(const std::string& name) { return source_dir() + "/deploy/systemd/" + name; }

UnitFile unit(const std::string& path) {
  UnitFile u;
  const std::string e = read_unit_file(path, u);
  EXPECT_EQ(e, "");
  return u;
}

Command command_of(const std::string& unit_name, const std::string& instance, const std::string& root) {
  Command c;
  const std::string e = exec_start(unit(unit_source(unit_name)), instance, root, c);
  EXPECT_EQ(e, "");
  return c;
}

// The value after `option` in argv; "" when it is not there.
std::string option_value(const std::vector<std::string>& argv, const std::string& option) {
  for (std::size_t i = 0; i + 1 < argv.size(); ++i) {
    if (argv[i] == option) return argv[i + 1];
  }
  return "";
}

// A time span of a unit ("90", "90s", "2min") in seconds; -1 when it is none of those.
double unit_seconds(const std::string& value) {
  std::smatch m;
  if (!std::regex_match(value, m, std::regex("([0-9]+)(s|min)?"))) return -1;
  return std::stod(m[1]) * (m[2] == "min" ? 60 : 1);
}

std::vector<std::string> without_program(const Command& c) { return {c.argv.begin() + 1, c.argv.end()}; }

TEST(Systemd, UnitsPassSystemdAnalyzeVerifyAgainstAnInstalledTree) {
  const TestDir root("root");
  ASSERT_EQ(install_into(root.path()), "");
  // systemd's own units (sysinit.target, ...) for the dependencies every service has.
  fs::create_directories(root.path() + "/usr/lib/systemd");
  fs::copy("/usr/lib/systemd/system", root.path() + "/usr/lib/systemd/system",
           fs::copy_options::recursive | fs::copy_options::copy_symlinks);
  // The units as an administrator installs them by hand, and as `cmake --install` does.
  fs::create_directories(root.path() + "/etc/systemd/system");
  ProcessOptions o;
  o.argv = {"/usr/bin/systemd-analyze", "verify", "--root=" + root.path()};
  for (const char* name : {kCoordinatorUnit, kWorkerUnit}) {
    fs::copy_file(unit_source(name), root.path() + "/etc/systemd/system/" + name);
    EXPECT_EQ(read_file(root.path() + "/usr/local/lib/systemd/system/" + name), read_file(unit_source(name)))
        << name << ": installed under /usr/local, it is the unit of the source tree";
  }
  for (const char* dir : {"/etc/systemd/system/", "/usr/local/lib/systemd/system/"}) {
    o.argv.push_back(std::string(dir) + kCoordinatorUnit);
    o.argv.push_back(std::string(dir) + "morphogrid-worker@4.service");
  }
  Process verify(o);
  ASSERT_TRUE(verify.started()) << verify.start_error();
  EXPECT_EQ(verify.wait(60.0), std::optional<int>(0)) << verify.out() << verify.err();
  EXPECT_EQ(verify.out() + verify.err(), "") << "systemd-analyze verify warned";

  // The same check fails when the program ExecStart= names is missing.
  fs::remove(root.path() + "/usr/local/bin/morphogrid");
  Process missing(o);
  ASSERT_TRUE(missing.started()) << missing.start_error();
  EXPECT_NE(missing.wait(60.0), std::optional<int>(0));
  EXPECT_NE(missing.err().find("/usr/local/bin/morphogrid"), std::string::npos) << missing.err();
}

TEST(Systemd, UnitsWithTheShippedEnvironmentFilesNameOnlyRealOptions) {
  const TestDir root("shipped");
  fs::create_directories(root.path() + "/etc/morphogrid");
  for (const char* env : {"dds.env", "coordinator.env", "worker.env"}) {
    fs::copy_file(unit_source(env), root.path() + "/etc/morphogrid/" + env);
  }
  const Command coordinator = command_of(kCoordinatorUnit, "", root.path());
  const Command worker = command_of(kWorkerUnit, "4", root.path());
  for (const Command* c : {&coordinator, &worker}) {
    ASSERT_GE(c->argv.size(), 2u);
    EXPECT_EQ(c->argv.front(), root.path() + "/usr/local/bin/morphogrid");
    EXPECT_EQ(check_command_line(without_program(*c), c->argv[1] + " unit"), "");
    EXPECT_EQ(c->env.at("CYCLONEDDS_URI"), "file:///etc/morphogrid/dds.xml");
  }
  // DDS Security: each unit its own identity (docs/security.md).
  EXPECT_EQ(coordinator.env.at("MORPHOGRID_SECURITY"), "/etc/morphogrid/coordinator-identity");
  EXPECT_EQ(worker.env.at("MORPHOGRID_SECURITY"), "/etc/morphogrid/worker-identity");
  EXPECT_EQ(option_value(worker.argv, "--procs"), "4") << "the instance name is the number of processes";
  EXPECT_EQ(option_value(coordinator.argv, "--db"), "/var/lib/morphogrid/study.db");
  EXPECT_EQ(coordinator.working_directory, root.path() + "/var/lib/morphogrid");

  // Stopping: the worker's drain ends before systemd would kill it.
  const UnitFile w = unit(unit_source(kWorkerUnit));
  const double drain = unit_seconds(option_value(worker.argv, "--drain-timeout"));
  ASSERT_GT(drain, 0) << "the worker unit sets --drain-timeout";
  EXPECT_GT(unit_seconds(w.last("Service.TimeoutStopSec")), drain);
  for (const char* name : {kCoordinatorUnit, kWorkerUnit}) {
    const UnitFile u = unit(unit_source(name));
    EXPECT_EQ(u.last("Service.KillSignal"), "SIGTERM") << name;
    EXPECT_EQ(u.last("Service.KillMode"), "mixed") << name << ": SIGTERM to the main process only";
    EXPECT_EQ(u.last("Service.Restart"), "on-failure") << name;
  }
}

// The digest of `morphogrid run` (in process) on `topology`.
std::string reference_digest(const std::string& topology, const std::string& dir) {
  const CliResult run = run_cli({"run", topology, "--db", dir + "/ref.db", "--workers", "0", "--quiet", "--no-figures"});
  EXPECT_EQ(run.status, 0) << run.err;
  const CliResult digest = run_cli({"digest", "--db", dir + "/ref.db"});
  EXPECT_EQ(digest.status, 0) << digest.err;
  return digest.out.substr(0, digest.out.find('\n'));
}

Process start(const Command& c, const std::string& dir, const std::string& name) {
  ProcessOptions o;
  o.argv = c.argv;
  o.env.assign(c.env.begin(), c.env.end());
  o.cwd = c.working_directory;
  o.stdout_path = dir + "/" + name + ".out";
  o.stderr_path = dir + "/" + name + ".err";
  return Process(o);
}

TEST(Systemd, CoordinatorAndWorkerUnitsRunATopologyToTheDigestOfMorphogridRun) {
  const TestDir root("run");
  const std::string& r = root.path();
  const std::string topology = r + "/one-ground.toml";
  write_file(topology,
             "[experiment]\nname = \"systemd-units\"\nseed = 11\n\n[[grounds]]\nname = \"walk\"\ntier = 1\n"
             "task = \"walk\"\nsource = \"random\"\npopulation = 8\ntournaments = 12\neval_seconds = 1.5\n");
  const std::string reference = reference_digest(topology, r);
  ASSERT_EQ(reference.size(), 32u) << reference;

  ASSERT_EQ(install_into(r), "");
  fs::create_directories(r + "/etc/morphogrid");
  fs::create_directories(r + "/var/lib/morphogrid");  // the coordinator's StateDirectory=
  write_file(r + "/etc/morphogrid/dds.env", "# loopback only, this test's discovery tag\nCYCLONEDDS_URI=" +
                                                loopback_config_uri() + "\nMORPHOGRID_DOMAIN=" +
                                                std::to_string(kDomain) + "\n");
  // Secured, as the shipped environment files are: an identity each.
  TestPki pki(r, "pki");
  write_file(r + "/etc/morphogrid/coordinator.env",
             "MORPHOGRID_SECURITY=" + pki.identity("coordinator", "coord") + "\n" +
                 "MORPHOGRID_DB=" + r + "/var/lib/morphogrid/study.db\n" +
                 "MORPHOGRID_COORDINATOR_ARGS=\"--json --min-workers 1 --sync normal --timeout " +
                 std::to_string(static_cast<int>(kRunTimeout)) + " " + topology + "\"\n");
  write_file(r + "/etc/morphogrid/worker.env", "MORPHOGRID_SECURITY=" + pki.identity("worker", "systemd-test") +
                                                   "\nMORPHOGRID_WORKER_ARGS=\"--name systemd-test --log-batches\"\n");

  Process worker = start(command_of(kWorkerUnit, "1", r), r, "worker");
  ASSERT_TRUE(worker.started()) << worker.start_error();
  Process coordinator = start(command_of(kCoordinatorUnit, "", r), r, "coordinator");
  ASSERT_TRUE(coordinator.started()) << coordinator.start_error();

  EXPECT_EQ(coordinator.wait(kRunTimeout + 30.0), std::optional<int>(0)) << coordinator.err();
  const auto j = nlohmann::json::parse(coordinator.out(), nullptr, false);
  ASSERT_FALSE(j.is_discarded()) << coordinator.out() << coordinator.err();
  EXPECT_EQ(j.value("digest", ""), reference);
  EXPECT_FALSE(lines_with(worker.err(), "published batch").empty()) << "the worker got no work: " << worker.err();

  // `systemctl stop`: KillSignal= to the main process, then TimeoutStopSec= to be gone.
  const UnitFile w = unit(unit_source(kWorkerUnit));
  worker.signal(SIGTERM);
  EXPECT_EQ(worker.wait(unit_seconds(w.last("Service.TimeoutStopSec"))), std::optional<int>(0)) << worker.err();
}

TEST(Systemd, CommandLinesExpandAsSystemdDoes) {
  const std::map<std::string, std::string> env = {{"A", "one two"}, {"E", ""}, {"P", "/x"}};
  std::vector<std::string> out;
  EXPECT_EQ(expand_word("$A", env, out), "");
  EXPECT_EQ(expand_word("$E", env, out), "");
  EXPECT_EQ(expand_word("${P}/db", env, out), "");
  EXPECT_EQ(expand_word("${A}", env, out), "");
  EXPECT_EQ(out, (std::vector<std::string>{"one", "two", "/x/db", "one two"}));
  EXPECT_NE(expand_word("${MISSING}", env, out), "");
  EXPECT_NE(expand_word("a$A", env, out), "");
  std::vector<std::string> words;
  EXPECT_EQ(split_words("a \"b c\" 'd'  e\\ f", words), "");
  EXPECT_EQ(words, (std::vector<std::string>{"a", "b c", "d", "e f"}));
}

}  // namespace
}  // namespace mg::testing
