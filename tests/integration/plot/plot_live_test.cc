// `morphogrid plot` while `morphogrid run` is writing the database: every
// plot succeeds (the figure shows the last commit, runs in progress end
// early), and the run, undisturbed, finishes with the digest it has when
// nobody reads along.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/integration/store/run_process.h"

namespace mg::testing {
namespace {

namespace fs = std::filesystem;

std::string study() { return std::string(MG_SOURCE_DIR) + "/tests/integration/plot/study_small.toml"; }

std::string temp_dir() {
  std::string pattern = (fs::temp_directory_path() / "mg-plot-live-XXXXXX").string();
  return mkdtemp(pattern.data()) != nullptr ? pattern : "";
}

int run_to_end(const std::vector<std::string>& args, const std::string& dir, const std::string& name,
               std::string* out = nullptr) {
  RunProcess p(args, {}, dir, name);
  const auto status = p.wait(120.0);
  if (out != nullptr) *out = p.out() + p.err();
  return status.value_or(-1);
}

TEST(PlotLive, PlotsWhileACoordinatorWritesAndChangesNothing) {
  const std::string dir = temp_dir();
  ASSERT_FALSE(dir.empty());
  const std::string db = dir + "/live.db";
  RunProcess run({"run", study(), "--db", db, "--quiet"}, {}, dir, "run");
  ASSERT_TRUE(run.started());
  ASSERT_TRUE(wait_until([&] { return query_int(db, "SELECT count(*) FROM tournament_stats").value_or(0) > 0; },
                         60.0))
      << run.err();
  int plots_during_run = 0;
  int plots = 0;
  while (!run.wait(0.0).has_value() && plots < 200) {
    std::string out;
    const std::string file = dir + (plots % 2 == 0 ? "/live.svg" : "/live.png");
    const int status = run_to_end({"plot", "--db", db, "--out", file}, dir, "plot", &out);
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
  ASSERT_EQ(run_to_end({"run", study(), "--db", alone, "--quiet"}, dir, "alone"), 0);
  std::string d1, d2;
  ASSERT_EQ(run_to_end({"digest", "--db", db}, dir, "digest1", &d1), 0);
  ASSERT_EQ(run_to_end({"digest", "--db", alone}, dir, "digest2", &d2), 0);
  EXPECT_EQ(d1, d2);
  EXPECT_EQ(integrity_check(db), "ok");
  std::error_code ec;
  if (!::testing::Test::HasFailure()) fs::remove_all(dir, ec);
}

}  // namespace
}  // namespace mg::testing
