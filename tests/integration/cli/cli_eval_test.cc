// The random-genome and eval subcommands as a user runs them: output forms,
// determinism across processes, and exit status 2 with a named problem for
// bad input.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/run_cli.h"

namespace mg::testing {
namespace {

CliOptions on_stdin(const std::string& text) {
  CliOptions o;
  o.stdin_text = text;
  return o;
}

TEST(CliRandomGenome, SameSeedPrintsTheSameGenome) {
  const CliResult a = run_cli({"random-genome", "--seed", "42"});
  const CliResult b = run_cli({"random-genome", "--seed", "42"});
  const CliResult c = run_cli({"random-genome", "--seed", "43"});
  ASSERT_EQ(a.status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  EXPECT_EQ(nlohmann::json::parse(a.out).at("format"), "morphogrid-genome/1");
}

TEST(CliEval, JsonHasTheDocumentedKeysAndIsReproducibleAcrossProcesses) {
  const CliResult genome = run_cli({"random-genome", "--seed", "7"});
  ASSERT_EQ(genome.status, 0) << genome.err;
  for (const char* task : {"walk", "jump", "light"}) {
    const std::vector<std::string> args = {"eval", "-", "--json", "--eval-seconds", "2", "--seed", "5", "--task", task};
    const CliResult first = run_cli(args, on_stdin(genome.out));
    const CliResult second = run_cli(args, on_stdin(genome.out));
    ASSERT_EQ(first.status, 0) << first.err;
    const auto j = nlohmann::json::parse(first.out);
    for (const char* key : {"fitness", "valid", "failure", "steps", "bodies", "state_digest"}) {
      EXPECT_TRUE(j.contains(key)) << task << ": missing " << key;
    }
    EXPECT_EQ(j.at("state_digest").get<std::string>().size(), 32U);
    EXPECT_GT(j.at("steps").get<int>(), 0);
    EXPECT_EQ(first.out, second.out) << task << ": two processes disagree";
  }
}

TEST(CliEval, MalformedGenomeExitsTwoNamingTheField) {
  const CliResult genome = run_cli({"random-genome", "--seed", "7", "--compact"});
  ASSERT_EQ(genome.status, 0);
  auto j = nlohmann::json::parse(genome.out);
  j["nodes"][0]["size"][1] = -3.0;
  const CliResult r = run_cli({"eval", "-", "--task", "walk"}, on_stdin(j.dump()));
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("nodes[0].size[1]"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(CliEval, GarbageAndMissingFilesExitTwo) {
  EXPECT_EQ(run_cli({"eval", "-", "--task", "walk"}, on_stdin("{not json")).status, 2);
  EXPECT_EQ(run_cli({"eval", "-", "--task", "walk"}, on_stdin("")).status, 2);
  const CliResult missing = run_cli({"eval", "/nonexistent/genome.json", "--task", "walk"});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("/nonexistent/genome.json"), std::string::npos);
}

TEST(CliEval, UnknownTaskAndBadOptionsExitTwo) {
  const CliResult genome = run_cli({"random-genome", "--seed", "1"});
  EXPECT_EQ(run_cli({"eval", "-", "--task", "swim"}, on_stdin(genome.out)).status, 2);
  EXPECT_EQ(run_cli({"eval", "-", "--eval-seconds", "-1"}, on_stdin(genome.out)).status, 2);
  EXPECT_EQ(run_cli({"eval", "-", "--no-such-option"}, on_stdin(genome.out)).status, 2);
  EXPECT_EQ(run_cli({"no-such-command"}).status, 2);
}

}  // namespace
}  // namespace mg::testing
