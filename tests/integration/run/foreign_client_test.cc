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
// without it unless MG_REQUIRE_FOREIGN_CLIENT=1 (CI). The same reader
// against a secured run (`run --security`) crashes nothing.
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/run/supervised_run.h"
#include "tests/integration/runtime/child_process.h"
#include "tests/integration/security/pki.h"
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

struct WithReader {
  std::optional<int> status;  // of `run`
  std::string out, err;       // of `run`
  std::string digest;
};

// `morphogrid run` of `topology` (with `extra` options) and, once it has
// announced its domain, the 11.x reader on that domain and discovery tag.
WithReader run_with_reader(const std::string& topology, const TestDir& tmp,
                           const std::vector<std::string>& extra = {}) {
  WithReader r;
  const std::string db = tmp.file("foreign.db");
  std::vector<std::string> args = {"run", topology, "--db", db, "--workers", "2", "--no-figures"};
  args.insert(args.end(), extra.begin(), extra.end());
  Child run(args, tmp.path(), "run");
  std::smatch session;
  const std::regex announced("run: 2 local workers on loopback DDS domain ([0-9]+) \\((mg-run-[0-9a-f]{16})\\)");
  std::string err;
  EXPECT_TRUE(wait_for([&] { return std::regex_search(err = run.err(), session, announced) || !run.running(); }, 30.0));
  if (session.empty()) {
    ADD_FAILURE() << err;
    return r;
  }
  const std::string domain = session[1].str();
  const std::string xml = loopback_config_with_tag(session[2].str());
  if (xml.empty()) {
    ADD_FAILURE() << "deploy/dds/loopback.xml is not the loopback-only configuration";
    return r;
  }
  write_file(tmp.file("foreign.xml"), xml);

  ProcessOptions reader_options;
  reader_options.argv = {venv_python(), std::string(MG_SOURCE_DIR) + "/tests/integration/run/foreign_ground_status_reader.py",
                         domain, "20"};
  reader_options.env = {{"CYCLONEDDS_URI", "file://" + tmp.file("foreign.xml")}};
  Process reader(reader_options);
  EXPECT_TRUE(reader.started()) << reader.start_error();
  EXPECT_TRUE(wait_for([&] { return reader.out().find("reader: ready on domain " + domain) != std::string::npos ||
                                    !reader.running(); },
                       30.0));
  EXPECT_NE(reader.out().find("reader: cyclonedds 11.0.1"), std::string::npos) << reader.out() << reader.err();

  r.status = run.wait(120.0);
  reader.signal(SIGTERM);
  EXPECT_EQ(reader.wait(30.0), std::optional<int>(0)) << reader.out() << reader.err();
  r.out = run.out();
  r.err = run.err();
  if (r.status == std::optional<int>(0)) r.digest = digest_of(db, tmp.path());
  return r;
}

bool skip_without_venv() {
  if (std::filesystem::exists(venv_python())) return false;
  if (foreign_client_required()) {
    ADD_FAILURE() << venv_python() << " is missing (MG_REQUIRE_FOREIGN_CLIENT=1)";
    return false;
  }
  return true;
}

TEST(ForeignClient, ACyclone11ReaderCrashesTheRunWhichStillEndsWithTheUndisturbedDigest) {
  if (skip_without_venv()) GTEST_SKIP() << venv_python() << " is missing: run deploy/local/tools.sh (deploy/local/test.sh does)";
  ASSERT_TRUE(std::filesystem::exists(venv_python()));
  no_core_files();
  // 72 tournaments per Tier-1 ground: the run lasts long enough (about
  // 6 s of work) for the reader to start and be discovered.
  const std::string& topology = long_smoke(72);
  const std::string reference = undisturbed_digest(topology);
  const TestDir tmp("foreign");
  const WithReader r = run_with_reader(topology, tmp);
  ASSERT_EQ(r.status, std::optional<int>(0)) << r.err;
  std::smatch restarts;
  ASSERT_TRUE(std::regex_search(r.out, restarts, std::regex("restarts: coordinator ([0-9]+) [^\n]*\n"))) << r.out;
  std::printf("with the cyclonedds 11.0.1 reader: %s", restarts[0].str().c_str());
  EXPECT_GE(std::stoi(restarts[1].str()), 1) << r.err;
  EXPECT_NE(r.err.find("run: coordinator died (SIGSEGV); restarting (1 of 5)"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("resuming experiment 1"), std::string::npos) << r.out;
  EXPECT_EQ(r.digest, reference);
}

// DDS Security (docs/security.md): the reader has no identity, so its
// discovery data is never parsed and no type is looked up: nothing dies.
TEST(ForeignClient, AgainstASecuredRunTheSameReaderCrashesNothing) {
  if (skip_without_venv()) GTEST_SKIP() << venv_python() << " is missing: run deploy/local/tools.sh (deploy/local/test.sh does)";
  ASSERT_TRUE(std::filesystem::exists(venv_python()));
  no_core_files();
  const std::string& topology = long_smoke(72);
  const std::string reference = undisturbed_digest(topology);
  const TestDir tmp("foreign-secured");
  TestPki pki(tmp.path(), "pki");
  const WithReader r = run_with_reader(topology, tmp, {"--security", pki.identity("coordinator", "coord")});
  ASSERT_EQ(r.status, std::optional<int>(0)) << r.err;
  EXPECT_EQ(r.err.find("died"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("ddsi_xt_type_init_impl"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("resuming experiment"), std::string::npos) << r.out;
  EXPECT_EQ(r.digest, reference);
}

}  // namespace
}  // namespace mg::testing
