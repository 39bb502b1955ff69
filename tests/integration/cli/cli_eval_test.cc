// The random-genome and eval subcommands as a user runs them: output forms,
// determinism across processes, and exit status 2 with a named problem for
// bad input.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/integration/cli/cli_test_util.h"

namespace mg::testing {
namespace {

TEST(CliRandomGenome, SameSeedPrintsTheSameGenome) {
  const CommandResult a = run_cli("random-genome --seed 42");
  const CommandResult b = run_cli("random-genome --seed 42");
  const CommandResult c = run_cli("random-genome --seed 43");
  ASSERT_EQ(a.exit_status, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out, c.out);
  EXPECT_EQ(nlohmann::json::parse(a.out).at("format"), "morphogrid-genome/1");
}

TEST(CliEval, JsonHasTheDocumentedKeysAndIsReproducibleAcrossProcesses) {
  const CommandResult genome = run_cli("random-genome --seed 7");
  ASSERT_EQ(genome.exit_status, 0) << genome.err;
  for (const char* task : {"walk", "jump", "light"}) {
    const std::string args = std::string("eval - --json --eval-seconds 2 --seed 5 --task ") + task;
    const CommandResult first = run_cli(args, genome.out);
    const CommandResult second = run_cli(args, genome.out);
    ASSERT_EQ(first.exit_status, 0) << first.err;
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
  const CommandResult genome = run_cli("random-genome --seed 7 --compact");
  ASSERT_EQ(genome.exit_status, 0);
  auto j = nlohmann::json::parse(genome.out);
  j["nodes"][0]["size"][1] = -3.0;
  const CommandResult r = run_cli("eval - --task walk", j.dump());
  EXPECT_EQ(r.exit_status, 2);
  EXPECT_NE(r.err.find("nodes[0].size[1]"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST(CliEval, GarbageAndMissingFilesExitTwo) {
  EXPECT_EQ(run_cli("eval - --task walk", "{not json").exit_status, 2);
  EXPECT_EQ(run_cli("eval - --task walk", "").exit_status, 2);
  const CommandResult missing = run_cli("eval /nonexistent/genome.json --task walk");
  EXPECT_EQ(missing.exit_status, 2);
  EXPECT_NE(missing.err.find("/nonexistent/genome.json"), std::string::npos);
}

TEST(CliEval, UnknownTaskAndBadOptionsExitTwo) {
  const CommandResult genome = run_cli("random-genome --seed 1");
  EXPECT_EQ(run_cli("eval - --task swim", genome.out).exit_status, 2);
  EXPECT_EQ(run_cli("eval - --eval-seconds -1", genome.out).exit_status, 2);
  EXPECT_EQ(run_cli("eval - --no-such-option", genome.out).exit_status, 2);
  EXPECT_EQ(run_cli("no-such-command").exit_status, 2);
}

}  // namespace
}  // namespace mg::testing
