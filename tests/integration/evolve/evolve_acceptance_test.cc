// The "evolution works" acceptance runs (labelled slow, a few minutes):
// - Tier 1: population 60, 600 tournaments of 5-second walks; the final
//   best walk fitness must exceed the census best for at least 4 of 5 seeds;
// - Tier 2: 60 clones of the sample quadruped (experiments/genomes, or
//   MG_SEED_WALKER), svd + svaz infused, 600 tournaments of 10-second light
//   following, same criterion.
// Per-seed numbers are printed for the record.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/integration/evolve/cli_json.h"
#include "tests/support/test_data.h"

namespace mg {
namespace {

constexpr int kSeeds = 5;
constexpr double kRunTimeout = 1200.0;  // one acceptance run on a loaded 2-core machine

int count_improved(const std::string& label, const std::vector<std::string>& args) {
  int improved = 0;
  for (int seed = 1; seed <= kSeeds; ++seed) {
    std::vector<std::string> seeded = args;
    seeded.insert(seeded.end(), {"--seed", std::to_string(seed)});
    const nlohmann::json j = testing::run_cli_json(seeded, kRunTimeout);
    EXPECT_TRUE(j.is_object()) << label << " seed " << seed << " did not run";
    if (!j.is_object() || j["initial_best"].is_null() || j["final_best"].is_null()) continue;
    const double initial = j["initial_best"].get<double>();
    const double final_best = j["final_best"].get<double>();
    std::printf("%s seed %d: initial_best %.4f initial_mean %.4f final_best %.4f final_mean %.4f "
                "evaluations %d digest %s\n",
                label.c_str(), seed, initial, j["initial_mean"].get<double>(), final_best,
                j["final_mean"].get<double>(), j["evaluations"].get<int>(),
                j["digest"].get<std::string>().c_str());
    std::fflush(stdout);
    if (final_best > initial) ++improved;
  }
  return improved;
}

TEST(EvolutionWorks, WalkersImproveForAtLeastFourOfFiveSeeds) {
  const int improved = count_improved("walk", {"evolve", "--task", "walk", "--population", "60", "--tournaments",
                                               "600", "--eval-seconds", "5", "--json"});
  EXPECT_GE(improved, 4);
}

TEST(EvolutionWorks, InfusedWalkersLearnToFollowTheLightForAtLeastFourOfFiveSeeds) {
  const char* env = std::getenv("MG_SEED_WALKER");
  const std::string walker =
      env != nullptr ? env : testing::source_dir() + "/experiments/genomes/quadruped.json";
  std::printf("seed walker: %s\n", walker.c_str());
  const int improved = count_improved("light", {"evolve", "--task", "light", "--population", "60", "--tournaments",
                                                "600", "--eval-seconds", "10", "--vision", "svd,svaz", "--json",
                                                "--from", walker});
  EXPECT_GE(improved, 4);
}

}  // namespace
}  // namespace mg
