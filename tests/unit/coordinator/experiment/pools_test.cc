// Promotion ranking, pool readiness and the seed draw, as pure functions.
#include <set>

#include <gtest/gtest.h>

#include "coordinator/experiment/pools.h"

namespace mg::coordinator {
namespace {

Individual ind(std::uint64_t id, bool evaluated, bool valid, double fitness) {
  Individual i;
  i.id = id;
  i.evaluated = evaluated;
  i.valid = valid;
  i.fitness = fitness;
  return i;
}

GaState population() {
  GaState s;
  s.population = {ind(1, true, true, 0.5), ind(2, true, true, 2.0), ind(3, false, false, 0.0),
                  ind(4, true, false, 0.0), ind(5, true, true, 2.0), ind(6, true, true, 1.0),
                  ind(7, true, true, -1.0)};
  s.next_id = 8;
  return s;
}

std::vector<std::uint64_t> ids(const std::vector<NewPromotion>& p) {
  std::vector<std::uint64_t> out;
  for (const NewPromotion& x : p) out.push_back(x.individual);
  return out;
}

TEST(Promotion, TakesTheBestKEvaluatedValidOnesWithTiesByAge) {
  PromotionRule rule;
  rule.pool = "p";
  rule.best = 3;
  const auto p = select_promotions(population(), rule, 11);
  EXPECT_EQ(ids(p), (std::vector<std::uint64_t>{2, 5, 6}));
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(p[i].rank, static_cast<int>(i));
    EXPECT_EQ(p[i].pool_id, 11);
  }
  EXPECT_DOUBLE_EQ(p[2].fitness, 1.0);
}

TEST(Promotion, NeverPromotesUnevaluatedOrInvalidIndividuals) {
  PromotionRule rule;
  rule.best = 100;
  EXPECT_EQ(ids(select_promotions(population(), rule, 1)), (std::vector<std::uint64_t>{2, 5, 6, 1, 7}));
}

TEST(Promotion, ThresholdAloneAndCombinedWithBest) {
  PromotionRule rule;
  rule.threshold = 0.5;
  EXPECT_EQ(ids(select_promotions(population(), rule, 1)), (std::vector<std::uint64_t>{2, 5, 6, 1}));
  rule.best = 1;
  EXPECT_EQ(ids(select_promotions(population(), rule, 1)), (std::vector<std::uint64_t>{2}));
  rule.best.reset();
  rule.threshold = 5.0;
  EXPECT_TRUE(select_promotions(population(), rule, 1).empty());
}

PromotionRow member(std::int64_t ground, std::uint64_t individual) {
  PromotionRow r;
  r.ground_id = ground;
  r.individual = individual;
  return r;
}

TEST(PoolReadiness, WaitsForEveryFillerByDefault) {
  PoolDef pool;
  std::vector<PoolFiller> fillers(2);
  fillers[0] = {true, {member(1, 10), member(1, 11)}};
  fillers[1] = {false, {}};
  EXPECT_FALSE(pool_readiness(pool, fillers).ready);
  fillers[1] = {true, {member(2, 20)}};
  const PoolReadiness r = pool_readiness(pool, fillers);
  ASSERT_TRUE(r.ready);
  ASSERT_EQ(r.members.size(), 3u);
  EXPECT_EQ(r.members[2].individual, 20u);
}

TEST(PoolReadiness, MinMembersUsesAPrefixOfFillersInDeclarationOrder) {
  PoolDef pool;
  pool.min_members = 2;
  std::vector<PoolFiller> fillers(3);
  fillers[0] = {true, {member(1, 10)}};
  fillers[1] = {true, {member(2, 20), member(2, 21)}};
  fillers[2] = {false, {}};
  PoolReadiness r = pool_readiness(pool, fillers);
  ASSERT_TRUE(r.ready);
  EXPECT_EQ(r.members.size(), 3u);  // the whole prefix that reached 2
  // A later filler that finished first does not count while an earlier one runs.
  fillers[0] = {false, {}};
  fillers[2] = {true, {member(3, 30), member(3, 31)}};
  EXPECT_FALSE(pool_readiness(pool, fillers).ready);
  // Fewer members than asked once everything ended: ready with what there is.
  pool.min_members = 10;
  fillers[0] = {true, {}};
  r = pool_readiness(pool, fillers);
  ASSERT_TRUE(r.ready);
  EXPECT_EQ(r.members.size(), 4u);
}

TEST(SeedChoice, IsAPureFunctionOfTheInstanceSeedAndSpreadsOverMembers) {
  EXPECT_EQ(choose_seed_member(123, 7), choose_seed_member(123, 7));
  std::set<std::size_t> seen;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const std::size_t i = choose_seed_member(instance_seed(5, 1, static_cast<int>(seed)), 4);
    EXPECT_LT(i, 4u);
    seen.insert(i);
  }
  EXPECT_EQ(seen.size(), 4u);
}

}  // namespace
}  // namespace mg::coordinator
