// GA state serialisation: exact round trip, corruption reported, never a crash.
#include <gtest/gtest.h>

#include "coordinator/evolution/ga_state.h"
#include "coordinator/evolution/ground.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::coordinator {
namespace {

GaState evolved_state() {
  GroundSpec spec;
  spec.population = 9;
  spec.tournaments = 12;
  spec.census.min_moving_fraction = 0.0;
  auto g = Ground::create(spec);
  EXPECT_TRUE(g.ok());
  testing::FakeEvaluator eval;
  while (!g->finished()) EXPECT_TRUE(g->step(eval).ok());
  return g->state();
}

TEST(GaState, RoundTripsExactly) {
  const GaState s = evolved_state();
  const auto bytes = encode_state(s);
  auto back = decode_state(bytes);
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(*back, s);
  EXPECT_EQ(population_digest(*back), population_digest(s));
}

TEST(GaState, RejectsEveryTruncation) {
  const auto bytes = encode_state(evolved_state());
  for (std::size_t n = 0; n < bytes.size(); ++n) {
    auto r = decode_state(std::span<const std::uint8_t>(bytes.data(), n));
    ASSERT_FALSE(r.ok()) << "prefix of " << n << " bytes";
    EXPECT_EQ(r.status().code(), Status::Code::kCorruption);
  }
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_FALSE(decode_state(longer).ok());
}

TEST(GaState, SurvivesFlippedBytes) {
  const auto bytes = encode_state(evolved_state());
  Rng rng(5);
  int rejected = 0;
  for (int i = 0; i < 3000; ++i) {
    auto copy = bytes;
    copy[rng.below(copy.size())] ^= static_cast<std::uint8_t>(1 + rng.below(255));
    auto r = decode_state(copy);  // must not crash; may decode (a flipped fitness bit is legal)
    if (!r.ok()) ++rejected;
  }
  EXPECT_GT(rejected, 0);
  EXPECT_FALSE(decode_state(std::vector<std::uint8_t>{'M', 'G', 'G', 'A', 99}).ok());
}

TEST(GaState, DigestDependsOnGenomesAndFitness) {
  const GaState s = evolved_state();
  GaState t = s;
  t.population[3].fitness += 1e-12;
  EXPECT_NE(population_digest(s), population_digest(t));
  GaState u = s;
  std::reverse(u.population.begin(), u.population.end());  // id order, not slot order
  EXPECT_EQ(population_digest(s), population_digest(u));
}

TEST(GaState, StatsCoverEvaluatedValidIndividualsOnly) {
  GaState s;
  for (int i = 0; i < 4; ++i) {
    Individual ind;
    ind.id = static_cast<std::uint64_t>(i + 1);
    s.population.push_back(ind);
  }
  s.population[0].evaluated = s.population[0].valid = true;
  s.population[0].fitness = 2.0;
  s.population[1].evaluated = s.population[1].valid = true;
  s.population[1].fitness = 4.0;
  s.population[2].evaluated = true;  // invalid
  const PopulationStats st = population_stats(s);
  EXPECT_EQ(st.evaluated, 3);
  EXPECT_EQ(st.valid, 2);
  EXPECT_EQ(st.best, 4.0);
  EXPECT_EQ(st.mean, 3.0);
}

}  // namespace
}  // namespace mg::coordinator
