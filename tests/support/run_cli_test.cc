// run_cli() with $MG_CLI pointed at /bin/sh for the test: arguments
// passed as they are, standard input, environment additions, exit status,
// separate output and error, a timed-out run, and MG_CLI unset.
#include "tests/support/run_cli.h"

#include <signal.h>
#include <stdlib.h>

#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace mg::testing {
namespace {

// Sets MG_CLI for one test and puts the previous value back.
class RunCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const char* old = std::getenv("MG_CLI")) old_ = old;
    setenv("MG_CLI", "/bin/sh", 1);
  }
  void TearDown() override {
    if (old_) {
      setenv("MG_CLI", old_->c_str(), 1);
    } else {
      unsetenv("MG_CLI");
    }
  }

 private:
  std::optional<std::string> old_;
};

TEST_F(RunCli, PassesArgumentsStdinAndEnvironmentAndReturnsWhatTheChildDid) {
  CliOptions o;
  o.stdin_text = "from stdin";
  o.env = {{"MG_RUN_CLI_TEST", "set"}};
  const CliResult r = run_cli({"-c", "cat; echo \"$MG_RUN_CLI_TEST\" \"$0\" >&2; exit 4", "a 'quoted' word"}, o);
  EXPECT_EQ(r.status, 4);
  EXPECT_FALSE(r.timed_out);
  EXPECT_EQ(r.out, "from stdin");
  EXPECT_EQ(r.err, "set a 'quoted' word\n");
}

TEST_F(RunCli, ARunPastItsDeadlineIsEndedAndReportedTimedOut) {
  CliOptions o;
  o.timeout_s = 0.2;  // reached on purpose: the child never ends by itself
  const CliResult r = run_cli({"-c", "echo started; exec sleep 1000"}, o);
  EXPECT_TRUE(r.timed_out);
  EXPECT_EQ(r.status, 128 + SIGTERM);
}

TEST_F(RunCli, WithoutMgCliItFailsNamingTheVariable) {
  unsetenv("MG_CLI");
  const CliResult r = run_cli({"--help"});
  EXPECT_EQ(r.status, -1);
  EXPECT_NE(r.err.find("MG_CLI"), std::string::npos) << r.err;
  setenv("MG_CLI", "/nonexistent/morphogrid", 1);
  const CliResult missing = run_cli({"--help"});
  EXPECT_EQ(missing.status, -1);
  EXPECT_NE(missing.err.find("/nonexistent/morphogrid"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace mg::testing
