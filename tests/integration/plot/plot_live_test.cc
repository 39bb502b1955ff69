// `morphogrid plot` while `morphogrid run` is writing the database: every
// plot succeeds (the figure shows the last commit, runs in progress end
// early), and the run, undisturbed, finishes with the digest it has when
// nobody reads along.
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/runtime/child_process.h"
#include "tests/integration/store/db_query.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

std::string study() { return source_dir() + "/tests/integration/plot/study_small.toml"; }

// Runs MG_CLI to its end: the exit status; *out gets its output and error.
int run_to_end(const std::vector<std::string>& args, std::string* out = nullptr) {
  const CliResult r = run_cli(args);
  if (out != nullptr) *out = r.out + r.err;
  return r.status;
}

TEST(PlotLive, PlotsWhileACoordinatorWritesAndChangesNothing) {
  const TestDir tmp("live");
  const std::string& dir = tmp.path();
  const std::string db = dir + "/live.db";
  Child run({"run", study(), "--db", db, "--quiet"}, dir, "run");
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(wait_for([&] { return query_int(db, "SELECT count(*) FROM tournament_stats").value_or(0) > 0; },
                         60.0))
      << run.err();
  int plots_during_run = 0;
  int plots = 0;
  while (!run.wait(0.0).has_value() && plots < 200) {
    std::string out;
    const std::string file = dir + (plots % 2 == 0 ? "/live.svg" : "/live.png");
    const int status = run_to_end({"plot", "--db", db, "--out", file}, &out);
    ASSERT_EQ(status, 0) << out;
    ++plots;
    if (!run.wait(0.0).has_value()) ++plots_during_run;
  }
  const auto run_status = run.wait(120.0);
  ASSERT_TRUE(run_status.has_value());
  ASSERT_EQ(*run_status, 0) << run.err();
  std::printf("plots while the run was writing: %d\n", plots_during_run);
  EXPECT_GT(plots_during_run, 0);

  // The same topology run alone gives the same digest.
  const std::string alone = dir + "/alone.db";
  ASSERT_EQ(run_to_end({"run", study(), "--db", alone, "--quiet"}), 0);
  std::string d1, d2;
  ASSERT_EQ(run_to_end({"digest", "--db", db}, &d1), 0);
  ASSERT_EQ(run_to_end({"digest", "--db", alone}, &d2), 0);
  EXPECT_EQ(d1, d2);
  EXPECT_EQ(integrity_check(db), "ok");
}

}  // namespace
}  // namespace mg::testing
