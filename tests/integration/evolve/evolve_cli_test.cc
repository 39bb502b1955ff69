// `morphogrid evolve` end to end with the real evaluator: determinism across
// runs and processes, the JSON contract, Tier-2 runs, bad input.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli/local_evaluator.h"
#include "coordinator/evolution/genome_edit.h"
#include "coordinator/evolution/ground.h"
#include "proto/genome/json_codec.h"
#include "tests/integration/evolve/cli_json.h"
#include "tests/support/test_data.h"

namespace mg {
namespace {

using testing::run_cli;
using testing::run_cli_json;

// `evolve` of a small walking ground, with --seed `seed`.
std::vector<std::string> small_walk(int seed) {
  return {"evolve", "--task", "walk", "--population", "12", "--tournaments", "30", "--eval-seconds", "2", "--json",
          "--seed", std::to_string(seed)};
}

std::string walker_path() { return testing::source_dir() + "/experiments/genomes/quadruped.json"; }

TEST(EvolveCommand, SameSeedSameDigestTwiceAndInAnotherProcess) {
  ASSERT_FALSE(testing::cli_path().empty()) << "MG_CLI not set";
  const nlohmann::json a = run_cli_json(small_walk(5));
  const nlohmann::json b = run_cli_json(small_walk(5));
  ASSERT_TRUE(a.is_object());
  ASSERT_TRUE(b.is_object());
  EXPECT_EQ(a["digest"], b["digest"]);
  EXPECT_EQ(a["curve"], b["curve"]);

  // The same ground in this process gives the same digest.
  coordinator::GroundSpec spec;
  spec.experiment_seed = 5;
  spec.population = 12;
  spec.tournaments = 30;
  spec.task.kind = proto::TaskKind::kWalk;
  spec.task.eval_seconds = 2.0;
  auto ground = coordinator::Ground::create(spec);
  ASSERT_TRUE(ground.ok());
  cli::LocalEvaluator eval;
  while (!ground->finished()) ASSERT_TRUE(ground->step(eval).ok());
  EXPECT_EQ(coordinator::population_digest(ground->state()).hex(), a["digest"].get<std::string>());
  EXPECT_EQ(eval.evaluations(), a["evaluations"].get<std::uint64_t>());

  const nlohmann::json c = run_cli_json(small_walk(6));
  ASSERT_TRUE(c.is_object());
  EXPECT_NE(a["digest"], c["digest"]);
}

TEST(EvolveCommand, JsonHasTheDocumentedFields) {
  const nlohmann::json j = run_cli_json(small_walk(2));
  ASSERT_TRUE(j.is_object());
  for (const char* key : {"initial_best", "final_best", "final_mean", "digest", "curve"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["digest"].get<std::string>().size(), 32u);
  const auto& curve = j["curve"];
  ASSERT_EQ(curve.size(), 31u);
  EXPECT_EQ(curve[0][0], 0);
  EXPECT_EQ(curve[0][1], j["initial_best"]);
  EXPECT_EQ(curve[30][0], 30);
  EXPECT_EQ(curve[30][1], j["final_best"]);
  EXPECT_EQ(curve[30][2], j["final_mean"]);
  EXPECT_EQ(j["tier"], 1);
  // Census plus three evaluations per tournament (and any top-up).
  EXPECT_GE(j["evaluations"].get<int>(), 12 + 30 * 3);
}

TEST(EvolveCommand, FromAGenomeRunsTierTwoWithWeightMutationOnly) {
  const std::vector<std::string> args = {"evolve", "--task", "light", "--population", "9", "--tournaments", "12",
                                         "--eval-seconds", "2", "--seed", "3", "--vision", "svd,svaz", "--json",
                                         "--from", walker_path()};
  const nlohmann::json j = run_cli_json(args);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["tier"], 2);
  EXPECT_EQ(j["vision"], "svd,svaz");
  EXPECT_EQ(j["operators"], (nlohmann::json{{"weight_mutation", 12}}));
  EXPECT_EQ(j["topped_up"], 0);
  EXPECT_EQ(run_cli_json(args)["digest"], j["digest"]);
}

TEST(EvolveCommand, TierTwoPopulationKeepsOneTopology) {
  coordinator::GroundSpec spec;
  spec.population = 9;
  spec.tournaments = 24;
  spec.task.kind = proto::TaskKind::kLight;
  spec.task.eval_seconds = 1.0;
  spec.vision = {coordinator::VisionNeuron::kSva, coordinator::VisionNeuron::kSvd, coordinator::VisionNeuron::kSvaz};
  const std::string json = testing::read_file(walker_path());
  ASSERT_FALSE(json.empty()) << walker_path();
  auto seed = proto::parse_genome_json(json);
  ASSERT_TRUE(seed.ok()) << seed.status().to_string();
  auto ground = coordinator::Ground::create_from_seed(spec, *seed);
  ASSERT_TRUE(ground.ok()) << ground.status().to_string();
  const Digest128 topology = coordinator::structure_digest(ground->state().population[0].genome);
  cli::LocalEvaluator eval;
  while (!ground->finished()) ASSERT_TRUE(ground->step(eval).ok());
  for (const auto& ind : ground->state().population) {
    EXPECT_EQ(coordinator::structure_digest(ind.genome), topology);
  }
}

TEST(EvolveCommand, BadInputExitsWithStatusTwo) {
  EXPECT_EQ(run_cli({"evolve", "--task", "swim", "--tournaments", "1"}).status, 2);
  EXPECT_EQ(run_cli({"evolve", "--vision", "eyes", "--tournaments", "1"}).status, 2);
  EXPECT_EQ(run_cli({"evolve", "--population", "2", "--tournaments", "1"}).status, 2);
  EXPECT_EQ(run_cli({"evolve", "--eval-seconds", "0", "--tournaments", "1"}).status, 2);
  EXPECT_EQ(run_cli({"evolve", "--from", "/nonexistent/genome.json", "--tournaments", "1"}).status, 2);
  EXPECT_EQ(run_cli({"evolve", "--tournaments", "many"}).status, 2);
}

}  // namespace
}  // namespace mg
