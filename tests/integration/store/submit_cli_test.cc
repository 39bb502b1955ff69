// `morphogrid submit` and `morphogrid cancel` against a running
// `morphogrid coordinator --serve` with one worker, all over loopback DDS:
// two experiments submitted to one coordinator both finish, each with the
// digest it has when run alone; one is cancelled; bad requests exit 2.
#include <signal.h>

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/runtime/child_process.h"
#include "tests/integration/store/db_query.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

std::string smoke_path() { return std::string(MG_SOURCE_DIR) + "/experiments/smoke.toml"; }

// MG_CLI to its end, on the loopback DDS configuration.
CliResult cli(const std::vector<std::string>& args) { return run_cli(args, loopback_cli()); }

std::string digest(const std::string& db, const std::string& experiment) {
  const CliResult r = cli({"digest", "--db", db, "--experiment", experiment});
  EXPECT_EQ(r.status, 0) << r.err;
  return r.out;
}

TEST(SubmitCli, ExperimentsSubmittedToARunningCoordinatorFinishWithTheirSoloDigests) {
  const TestDir dir;
  const std::string other_path = dir.file("other.toml");
  write_file(other_path, replace_once(replace_once(read_file(smoke_path()), "name = \"smoke\"", "name = \"other\""),
                                      "seed = 20240601", "seed = 99"));
  // Alone, in process.
  ASSERT_EQ(cli({"run", smoke_path(), "--db", dir.file("smoke-alone.db"), "--quiet"}).status, 0);
  ASSERT_EQ(cli({"run", other_path, "--db", dir.file("other-alone.db"), "--quiet"}).status, 0);
  const std::string smoke_alone = digest(dir.file("smoke-alone.db"), "1");
  const std::string other_alone = digest(dir.file("other-alone.db"), "1");

  const std::string db = dir.file("coordinator.db");
  const std::string domain = "181";
  Child coordinator({"coordinator", "--db", db, "--serve", "--domain", domain, "--sync", "normal"}, dir.path(),
                    "coordinator");
  Child worker({"worker", "--domain", domain, "--procs", "1"}, dir.path(), "worker");
  ASSERT_TRUE(coordinator.started() && worker.started());

  const CliResult first = cli({"submit", smoke_path(), "--domain", domain, "--timeout", "20"});
  ASSERT_EQ(first.status, 0) << first.err << coordinator.err();
  EXPECT_EQ(first.out, "1\n");
  const CliResult second = cli({"submit", other_path, "--domain", domain, "--timeout", "20"});
  ASSERT_EQ(second.status, 0) << second.err;
  EXPECT_EQ(second.out, "2\n");
  ASSERT_TRUE(wait_for(
      [&] { return query_int(db, "SELECT count(*) FROM experiments WHERE status = 'finished'").value_or(0) == 2; },
      120.0))
      << coordinator.err();
  EXPECT_EQ(digest(db, "1"), smoke_alone);
  EXPECT_EQ(digest(db, "2"), other_alone);
  // Both ran at once: the second's first commit precedes the first's last.
  EXPECT_LT(query_int(db, "SELECT min(r.id) FROM rounds r JOIN grounds g ON g.id = r.ground_id WHERE g.experiment_id = 2"),
            query_int(db, "SELECT max(r.id) FROM rounds r JOIN grounds g ON g.id = r.ground_id WHERE g.experiment_id = 1"));

  // A third one, cancelled while it runs.
  const CliResult third = cli({"submit", smoke_path(), "--domain", domain});
  ASSERT_EQ(third.status, 0) << third.err;
  EXPECT_EQ(third.out, "3\n");
  const CliResult cancel = cli({"cancel", "3", "--domain", domain});
  EXPECT_EQ(cancel.status, 0) << cancel.err;
  EXPECT_EQ(cancel.out, "cancelled experiment 3\n");
  const CliResult again = cli({"cancel", "3", "--domain", domain});
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("experiment 3 has already ended (cancelled)"), std::string::npos) << again.err;
  const CliResult unknown = cli({"cancel", "99", "--domain", domain});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("no experiment with id 99"), std::string::npos) << unknown.err;

  // A bad topology is refused with its position; nothing new is stored.
  write_file(dir.file("bad.toml"), replace_once(read_file(smoke_path()), "population = 12", "population = \"ten\""));
  const CliResult rejected = cli({"submit", dir.file("bad.toml"), "--domain", domain});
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
  const CliResult s = cli({"submit", smoke_path(), "--domain", "182", "--timeout", "1"});
  EXPECT_EQ(s.status, 1);
  EXPECT_NE(s.err.find("no coordinator on this DDS domain answered"), std::string::npos) << s.err;
  const CliResult c = cli({"cancel", "1", "--domain", "182", "--timeout", "1"});
  EXPECT_EQ(c.status, 1);
}

}  // namespace
}  // namespace mg::testing
