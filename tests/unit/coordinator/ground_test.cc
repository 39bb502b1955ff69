// The steady-state GA against a deterministic fake evaluator.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "coordinator/evolution/ga_state.h"
#include "coordinator/evolution/ground.h"
#include "coordinator/evolution/streams.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::coordinator {
namespace {

using testing::FakeEvaluator;

GroundSpec small_spec(std::uint64_t seed) {
  GroundSpec spec;
  spec.experiment_seed = seed;
  spec.population = 30;
  spec.tournaments = 200;
  spec.census.min_moving_fraction = 0.0;  // the fake evaluator's creatures all "move"
  return spec;
}

Ground run(const GroundSpec& spec, Evaluator& eval) {
  auto g = Ground::create(spec);
  EXPECT_TRUE(g.ok()) << g.status().to_string();
  Ground ground = std::move(g).value();
  while (!ground.finished()) {
    auto out = ground.step(eval);
    EXPECT_TRUE(out.ok()) << out.status().to_string();
    if (!out.ok()) break;
  }
  return ground;
}

TEST(Ground, SameSeedSameDigestWhateverTheEvaluationOrder) {
  FakeEvaluator in_order;
  FakeEvaluator reversed_chunks(4);
  const Ground a = run(small_spec(7), in_order);
  const Ground b = run(small_spec(7), reversed_chunks);
  EXPECT_EQ(population_digest(a.state()), population_digest(b.state()));
  EXPECT_EQ(a.state(), b.state());
  FakeEvaluator other;
  const Ground c = run(small_spec(8), other);
  EXPECT_NE(population_digest(a.state()), population_digest(c.state()));
}

TEST(Ground, RunsTheRequestedTournamentsInRoundsOfDisjointTournaments) {
  GroundSpec spec = small_spec(3);
  spec.tournaments = 47;
  spec.round_size = 5;
  auto g = Ground::create(spec);
  ASSERT_TRUE(g.ok());
  FakeEvaluator eval;
  std::int64_t next_index = 0;
  int rounds = 0;
  while (!g->finished()) {
    const RoundPlan plan = g->plan();
    if (!plan.census) {
      ++rounds;
      EXPECT_LE(plan.tournaments.size(), 5u);
      std::set<int> slots;
      for (const auto& t : plan.tournaments) {
        EXPECT_EQ(t.index, next_index++);
        EXPECT_EQ(t.slots.size(), 3u);
        EXPECT_EQ(t.env_seed, streams::tournament_environment(g->state().ground_key, static_cast<std::uint64_t>(t.index)));
        for (int s : t.slots) EXPECT_TRUE(slots.insert(s).second) << "slot " << s << " twice in a round";
      }
      // Every item of a tournament shares its environment.
      for (std::size_t i = 0; i < plan.batch.items.size(); ++i) {
        EXPECT_EQ(plan.batch.items[i].env_seed, plan.tournaments[i / 3].env_seed);
      }
    }
    ASSERT_TRUE(g->step(eval).ok());
  }
  EXPECT_EQ(g->state().tournaments, 47);
  EXPECT_EQ(rounds, 10);
  EXPECT_EQ(eval.evaluations, 30u + 47u * 3u);
}

TEST(Ground, CensusEvaluatesEveryoneOnceAndTopsUpNonMovers) {
  GroundSpec spec = small_spec(4);
  spec.census.min_moving_fraction = 1.0;
  spec.census.moving_threshold = 3.5;  // fake fitness ~ part count: many are below
  spec.census.max_topup_passes = 2;
  auto g = Ground::create(spec);
  ASSERT_TRUE(g.ok());
  FakeEvaluator eval;
  std::vector<StepOutcome> census;
  while (!g->census_done()) {
    auto out = g->step(eval);
    ASSERT_TRUE(out.ok());
    census.push_back(*out);
  }
  ASSERT_EQ(census.size(), 3u);  // the first pass and two top-ups
  EXPECT_FALSE(census[0].births.empty());
  EXPECT_GT(census[2].moving, census[0].moving);
  for (const auto& b : census[0].births) {
    EXPECT_EQ(b.lineage.op, Operator::kRandom);
    EXPECT_GT(b.id, 30u);
  }
  for (const Individual& ind : g->state().population) EXPECT_TRUE(ind.evaluated);
  EXPECT_EQ(census.back().stats.evaluated, 30);
}

TEST(Ground, RanksInvalidBelowValidAndReplacesTheLoser) {
  GroundSpec spec = small_spec(5);
  spec.tournaments = 300;
  auto g = Ground::create(spec);
  ASSERT_TRUE(g.ok());
  FakeEvaluator eval;
  int with_invalid = 0;
  while (!g->finished()) {
    auto out = g->step(eval);
    ASSERT_TRUE(out.ok());
    for (const TournamentRecord& t : out->tournaments) {
      ASSERT_EQ(t.ranked.size(), 3u);
      for (std::size_t i = 1; i < t.ranked.size(); ++i) {
        const auto& a = t.ranked[i - 1];
        const auto& b = t.ranked[i];
        EXPECT_TRUE(a.valid >= b.valid);
        if (a.valid == b.valid) {
          EXPECT_GE(a.fitness, b.fitness);
        }
      }
      if (!t.ranked.back().valid) ++with_invalid;
      EXPECT_EQ(t.loser, t.ranked.back().id);
      // The loser is gone, its slot holds the offspring.
      bool loser_present = false;
      bool offspring_present = false;
      for (const Individual& ind : g->state().population) {
        loser_present = loser_present || ind.id == t.loser;
        offspring_present = offspring_present || ind.id == t.offspring;
      }
      EXPECT_FALSE(loser_present);
      EXPECT_TRUE(offspring_present || t.index + 1 < g->state().tournaments);
    }
  }
  EXPECT_GT(with_invalid, 0);  // the fake evaluator marks some creatures invalid
}

TEST(Ground, RecordsLineageOfEveryOffspring) {
  GroundSpec spec = small_spec(6);
  auto g = Ground::create(spec);
  ASSERT_TRUE(g.ok());
  FakeEvaluator eval;
  std::vector<int> ops(kOperatorCount, 0);
  while (!g->finished()) {
    auto out = g->step(eval);
    ASSERT_TRUE(out.ok());
    for (std::size_t i = 0; i < out->tournaments.size(); ++i) {
      const TournamentRecord& t = out->tournaments[i];
      const Birth& b = out->births[i];
      EXPECT_EQ(b.id, t.offspring);
      EXPECT_EQ(b.lineage.birth_tournament, t.index);
      EXPECT_EQ(b.lineage.parent_a, t.ranked[0].id);
      if (b.lineage.op == Operator::kCrossover || b.lineage.op == Operator::kGraft) {
        EXPECT_EQ(b.lineage.parent_b, t.ranked[1].id);
      } else {
        EXPECT_EQ(b.lineage.parent_b, 0u);
      }
      ++ops[static_cast<std::size_t>(b.lineage.op)];
    }
  }
  // Default split 0.4 / 0.3 / 0.3 over 200 offspring.
  EXPECT_GT(ops[static_cast<std::size_t>(Operator::kMutation)], 50);
  EXPECT_GT(ops[static_cast<std::size_t>(Operator::kCrossover)], 35);
  EXPECT_GT(ops[static_cast<std::size_t>(Operator::kGraft)], 35);
}

TEST(Ground, ImprovesAFakeFitness) {
  GroundSpec spec = small_spec(9);
  spec.tournaments = 600;
  FakeEvaluator eval;
  auto g = Ground::create(spec);
  ASSERT_TRUE(g.ok());
  ASSERT_TRUE(g->step(eval).ok());  // census
  const PopulationStats initial = population_stats(g->state());
  while (!g->finished()) ASSERT_TRUE(g->step(eval).ok());
  const PopulationStats final_stats = population_stats(g->state());
  EXPECT_GT(final_stats.mean, initial.mean);
  EXPECT_GE(final_stats.best, initial.best);
}

TEST(Ground, ResumedFromSerialisedStateContinuesBitIdentically) {
  const GroundSpec spec = small_spec(11);
  FakeEvaluator eval;
  const Ground straight = run(spec, eval);

  auto g = Ground::create(spec);
  ASSERT_TRUE(g.ok());
  Ground ground = std::move(g).value();
  int steps = 0;
  while (!ground.finished()) {
    ASSERT_TRUE(ground.step(eval).ok());
    if (++steps % 3 == 0) {  // "restart the coordinator" every third step
      const std::vector<std::uint8_t> bytes = encode_state(ground.state());
      auto state = decode_state(bytes);
      ASSERT_TRUE(state.ok()) << state.status().to_string();
      ASSERT_EQ(encode_state(*state), bytes);
      auto resumed = Ground::resume(spec, std::move(state).value());
      ASSERT_TRUE(resumed.ok()) << resumed.status().to_string();
      ground = std::move(resumed).value();
    }
  }
  EXPECT_EQ(population_digest(ground.state()), population_digest(straight.state()));
}

TEST(Ground, RejectsStaleAndMismatchedPlans) {
  auto g = Ground::create(small_spec(12));
  ASSERT_TRUE(g.ok());
  FakeEvaluator eval;
  const RoundPlan census = g->plan();
  auto results = eval.evaluate(census.batch);
  ASSERT_TRUE(results.ok());
  std::vector<proto::EvalResult> short_results(results->begin(), results->end() - 1);
  EXPECT_FALSE(g->apply(census, short_results).ok());
  ASSERT_TRUE(g->apply(census, *results).ok());
  EXPECT_FALSE(g->apply(census, *results).ok());  // stale: the census pass is done
  const RoundPlan round = g->plan();
  auto r2 = eval.evaluate(round.batch);
  ASSERT_TRUE(g->apply(round, *r2).ok());
  EXPECT_FALSE(g->apply(round, *r2).ok());
}

TEST(Ground, RejectsBadSpecs) {
  GroundSpec spec;
  spec.tournament_size = 1;
  EXPECT_FALSE(Ground::create(spec).ok());
  spec = GroundSpec{};
  spec.population = 2;
  EXPECT_FALSE(Ground::create(spec).ok());
  spec = GroundSpec{};
  spec.round_size = 21;  // 21 * 3 > 60
  EXPECT_FALSE(Ground::create(spec).ok());
  spec = GroundSpec{};
  spec.operators.p_mutation = spec.operators.p_crossover = spec.operators.p_graft = 0.0;
  EXPECT_FALSE(Ground::create(spec).ok());
}

TEST(Ground, ResumeRejectsAStateOfAnotherGround) {
  auto g = Ground::create(small_spec(13));
  ASSERT_TRUE(g.ok());
  EXPECT_FALSE(Ground::resume(small_spec(14), g->state()).ok());
  GroundSpec bigger = small_spec(13);
  bigger.population = 31;
  EXPECT_FALSE(Ground::resume(bigger, g->state()).ok());
  EXPECT_TRUE(Ground::resume(small_spec(13), g->state()).ok());
}

}  // namespace
}  // namespace mg::coordinator
