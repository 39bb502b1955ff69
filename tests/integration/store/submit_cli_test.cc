// `morphogrid submit` and `morphogrid cancel` against a running
// `morphogrid coordinator --serve` with one worker, all over loopback DDS:
// two experiments submitted to one coordinator both finish, each with the
// digest it has when run alone; one is cancelled; bad requests exit 2.
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/integration/store/run_process.h"

namespace mg::testing {
namespace {

std::string smoke_path() { return std::string(MG_SOURCE_DIR) + "/experiments/smoke.toml"; }

std::vector<std::pair<std::string, std::string>> dds_env() {
  return {{"CYCLONEDDS_URI", "file://" + std::string(MG_SOURCE_DIR) +
                                 "/deploy/dds/loopback.xml,<Discovery><Tag>mg-store-test-" +
                                 std::to_string(getpid()) + "</Tag></Discovery>"}};
}

struct Dir {
  std::string path;
  Dir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "mg-submit-XXXXXX").string();
    path = mkdtemp(pattern.data()) != nullptr ? pattern : "";
  }
  ~Dir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& n) const { return path + "/" + n; }
};

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

Result cli(const std::vector<std::string>& args, const Dir& dir, const std::string& name) {
  RunProcess p(args, dds_env(), dir.path, name);
  Result r;
  r.status = p.wait(120.0).value_or(-1);
  r.out = p.out();
  r.err = p.err();
  return r;
}

std::string digest(const std::string& db, const Dir& dir, const std::string& experiment) {
  const Result r = cli({"digest", "--db", db, "--experiment", experiment}, dir, "digest-" + experiment);
  EXPECT_EQ(r.status, 0) << r.err;
  return r.out;
}

TEST(SubmitCli, ExperimentsSubmittedToARunningCoordinatorFinishWithTheirSoloDigests) {
  Dir dir;
  std::string other = read_file(smoke_path());
  other.replace(other.find("name = \"smoke\""), 14, "name = \"other\"");
  other.replace(other.find("seed = 20240601"), 15, "seed = 99");
  const std::string other_path = dir.file("other.toml");
  write_file(other_path, other);
  // Alone, in process.
  ASSERT_EQ(cli({"run", smoke_path(), "--db", dir.file("smoke-alone.db"), "--quiet"}, dir, "smoke-alone").status, 0);
  ASSERT_EQ(cli({"run", other_path, "--db", dir.file("other-alone.db"), "--quiet"}, dir, "other-alone").status, 0);
  const std::string smoke_alone = digest(dir.file("smoke-alone.db"), dir, "1");
  const std::string other_alone = digest(dir.file("other-alone.db"), dir, "1");

  const std::string db = dir.file("coordinator.db");
  const std::string domain = "181";
  RunProcess coordinator({"coordinator", "--db", db, "--serve", "--domain", domain, "--sync", "normal"}, dds_env(),
                         dir.path, "coordinator");
  RunProcess worker({"worker", "--domain", domain, "--procs", "1"}, dds_env(), dir.path, "worker");
  ASSERT_TRUE(coordinator.started() && worker.started());

  const Result first = cli({"submit", smoke_path(), "--domain", domain, "--timeout", "20"}, dir, "submit1");
  ASSERT_EQ(first.status, 0) << first.err << coordinator.err();
  EXPECT_EQ(first.out, "1\n");
  const Result second = cli({"submit", other_path, "--domain", domain, "--timeout", "20"}, dir, "submit2");
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(second.out, "2\n");
  ASSERT_TRUE(wait_until(
      [&] { return query_int(db, "SELECT count(*) FROM experiments WHERE status = 'finished'").value_or(0) == 2; },
      120.0))
      << coordinator.err();
  EXPECT_EQ(digest(db, dir, "1"), smoke_alone);
  EXPECT_EQ(digest(db, dir, "2"), other_alone);
  // Both ran at once: the second's first commit precedes the first's last.
  EXPECT_LT(query_int(db, "SELECT min(r.id) FROM rounds r JOIN grounds g ON g.id = r.ground_id WHERE g.experiment_id = 2"),
            query_int(db, "SELECT max(r.id) FROM rounds r JOIN grounds g ON g.id = r.ground_id WHERE g.experiment_id = 1"));

  // A third one, cancelled while it runs.
  const Result third = cli({"submit", smoke_path(), "--domain", domain}, dir, "submit3");
  ASSERT_EQ(third.status, 0) << third.err;
  EXPECT_EQ(third.out, "3\n");
  const Result cancel = cli({"cancel", "3", "--domain", domain}, dir, "cancel3");
  EXPECT_EQ(cancel.status, 0) << cancel.err;
  EXPECT_EQ(cancel.out, "cancelled experiment 3\n");
  const Result again = cli({"cancel", "3", "--domain", domain}, dir, "cancel3-again");
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("experiment 3 has already ended (cancelled)"), std::string::npos) << again.err;
  const Result unknown = cli({"cancel", "99", "--domain", domain}, dir, "cancel99");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("no experiment with id 99"), std::string::npos) << unknown.err;

  // A bad topology is refused with its position; nothing new is stored.
  std::string bad = read_file(smoke_path());
  bad.replace(bad.find("population = 12"), 15, "population = \"ten\"");
  write_file(dir.file("bad.toml"), bad);
  const Result rejected = cli({"submit", dir.file("bad.toml"), "--domain", domain}, dir, "submit-bad");
  EXPECT_EQ(rejected.status, 2);
  EXPECT_EQ(rejected.err, dir.file("bad.toml") + ":20:14: grounds[0].population: must be an integer, got a string\n");
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM experiments"), 3);

  coordinator.signal(SIGTERM);
  EXPECT_EQ(coordinator.wait(20.0), 0) << coordinator.err();
  worker.signal(SIGTERM);
  EXPECT_TRUE(worker.wait(70.0).has_value());
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM experiments WHERE status = 'cancelled'"), 1);
  EXPECT_EQ(integrity_check(db), "ok");
}

TEST(SubmitCli, WithoutACoordinatorSubmitAndCancelGiveUpAfterTheirTimeout) {
  Dir dir;
  const Result s = cli({"submit", smoke_path(), "--domain", "182", "--timeout", "1"}, dir, "lonely");
  EXPECT_EQ(s.status, 1);
  EXPECT_NE(s.err.find("no coordinator on this DDS domain answered"), std::string::npos) << s.err;
  const Result c = cli({"cancel", "1", "--domain", "182", "--timeout", "1"}, dir, "lonely-cancel");
  EXPECT_EQ(c.status, 1);
}

}  // namespace
}  // namespace mg::testing
