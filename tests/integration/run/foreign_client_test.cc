// A foreign DDS client against an unsecured `morphogrid run`: PyPI's
// cyclonedds 11.0.1 (Cyclone DDS 11) reading mg_ground_status with a
// hand-written type (tests/integration/run/foreign_ground_status_reader.py)
// makes Debian's Cyclone 0.10.2 crash with SIGSEGV in every process of the
// run that parses the type-lookup reply. The supervisor (coordinator/
// service/supervisor.h) starts the coordinator again, on a new session,
// and the run ends with the digest of an undisturbed run; the summary
// counts the restarts.
//
// The reader runs only with a loopback-only configuration
// (deploy/dds/loopback.xml with the run's discovery tag added, checked
// here before it is used), never with Cyclone's default one, which sends
// multicast on the machine's network. It ends by itself after 20 s, or
// when the test sends SIGTERM once the run is over.
//
// Needs the venv of deploy/local/tools.sh (MG_FOREIGN_VENV); skipped
// without it unless MG_REQUIRE_FOREIGN_CLIENT=1 (CI).
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "tests/integration/run/supervised_run.h"
#include "tests/integration/runtime/child_process.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

std::string venv_python() { return std::string(MG_FOREIGN_VENV) + "/bin/python"; }

bool foreign_client_required() {
  const char* v = std::getenv("MG_REQUIRE_FOREIGN_CLIENT");
  return v != nullptr && std::string(v) == "1";
}

// deploy/dds/loopback.xml with <Tag>tag</Tag> as the first element of
// <Discovery>, or "" when the file is not the loopback-only one.
std::string loopback_config_with_tag(const std::string& tag) {
  std::string xml = read_file(std::string(MG_SOURCE_DIR) + "/deploy/dds/loopback.xml");
  const bool loopback_only = xml.find("<NetworkInterface name=\"lo\"/>") != std::string::npos &&
                             xml.find("<AllowMulticast>false</AllowMulticast>") != std::string::npos &&
                             xml.find("<Peer Address=\"127.0.0.1\"/>") != std::string::npos &&
                             xml.find("<Tag>") == std::string::npos;
  const std::size_t at = xml.find("<Discovery>");
  if (!loopback_only || at == std::string::npos) return "";
  return xml.insert(at + std::string("<Discovery>").size(), "\n      <Tag>" + tag + "</Tag>");
}

TEST(ForeignClient, ACyclone11ReaderCrashesTheRunWhichStillEndsWithTheUndisturbedDigest) {
  if (!std::filesystem::exists(venv_python())) {
    if (foreign_client_required()) FAIL() << venv_python() << " is missing (MG_REQUIRE_FOREIGN_CLIENT=1)";
    GTEST_SKIP() << venv_python() << " is missing: run deploy/local/tools.sh (deploy/local/test.sh does)";
  }
  no_core_files();
  // 72 tournaments per Tier-1 ground: the run lasts long enough (about
  // 6 s of work) for the reader to start and be discovered.
  const std::string& topology = long_smoke(72);
  const std::string reference = undisturbed_digest(topology);
  const TestDir tmp("foreign");
  const std::string db = tmp.file("foreign.db");
  Child run({"run", topology, "--db", db, "--workers", "2", "--no-figures"}, tmp.path(), "run");
  std::smatch session;
  const std::regex announced("run: 2 local workers on loopback DDS domain ([0-9]+) \\((mg-run-[0-9a-f]{16})\\)");
  std::string err;
  ASSERT_TRUE(wait_for([&] { return std::regex_search(err = run.err(), session, announced) || !run.running(); }, 30.0));
  ASSERT_FALSE(session.empty()) << err;
  const std::string domain = session[1].str();
  const std::string xml = loopback_config_with_tag(session[2].str());
  ASSERT_FALSE(xml.empty()) << "deploy/dds/loopback.xml is not the loopback-only configuration";
  write_file(tmp.file("foreign.xml"), xml);

  ProcessOptions reader_options;
  reader_options.argv = {venv_python(), std::string(MG_SOURCE_DIR) + "/tests/integration/run/foreign_ground_status_reader.py",
                         domain, "20"};
  reader_options.env = {{"CYCLONEDDS_URI", "file://" + tmp.file("foreign.xml")}};
  Process reader(reader_options);
  ASSERT_TRUE(reader.started()) << reader.start_error();
  ASSERT_TRUE(wait_for([&] { return reader.out().find("reader: ready on domain " + domain) != std::string::npos ||
                                    !reader.running(); },
                       30.0));
  EXPECT_NE(reader.out().find("reader: cyclonedds 11.0.1"), std::string::npos) << reader.out() << reader.err();

  const std::optional<int> status = run.wait(120.0);
  reader.signal(SIGTERM);
  EXPECT_EQ(reader.wait(30.0), std::optional<int>(0)) << reader.out() << reader.err();
  ASSERT_EQ(status, std::optional<int>(0)) << run.err();
  const std::string out = run.out();
  std::smatch restarts;
  ASSERT_TRUE(std::regex_search(out, restarts, std::regex("restarts: coordinator ([0-9]+) [^\n]*\n"))) << out;
  std::printf("with the cyclonedds 11.0.1 reader: %s", restarts[0].str().c_str());
  EXPECT_GE(std::stoi(restarts[1].str()), 1) << run.err();
  EXPECT_NE(run.err().find("run: coordinator died (SIGSEGV); restarting (1 of 5)"), std::string::npos) << run.err();
  EXPECT_NE(out.find("resuming experiment 1"), std::string::npos) << out;
  EXPECT_EQ(digest_of(db, tmp.path()), reference);
}

}  // namespace
}  // namespace mg::testing
