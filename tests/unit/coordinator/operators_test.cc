// Property tests of the Tier-1 and Tier-2 operators over many random parents.
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "coordinator/evolution/genome_edit.h"
#include "coordinator/evolution/mating.h"
#include "coordinator/evolution/mutation.h"
#include "coordinator/evolution/offspring.h"
#include "coordinator/evolution/weight_mutation.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::coordinator {
namespace {

using testing::budget_problem;

constexpr int kOffspring = 10000;

// Parents: fresh random genomes and, half the time, earlier offspring, so
// that grown (larger, mutated) genomes are parents too.
class ParentPool {
 public:
  explicit ParentPool(std::uint64_t seed) : rng_(Rng::derive(seed, "parent-pool")) {
    for (int i = 0; i < 64; ++i) pool_.push_back(proto::random_genome(rng_, budget_));
  }
  const proto::Genome& pick() {
    if (rng_.bernoulli(0.5)) {
      fresh_ = proto::random_genome(rng_, budget_);
      return fresh_;
    }
    return pool_[rng_.below(pool_.size())];
  }
  void offer(const proto::Genome& g) { pool_[rng_.below(pool_.size())] = g; }
  const proto::GenomeBudget& budget() const { return budget_; }

 private:
  proto::GenomeBudget budget_;
  Rng rng_;
  std::vector<proto::Genome> pool_;
  proto::Genome fresh_;
};

// Forces one operator.
OperatorSettings only(Operator op) {
  OperatorSettings s;
  s.p_mutation = op == Operator::kMutation ? 1.0 : 0.0;
  s.p_crossover = op == Operator::kCrossover ? 1.0 : 0.0;
  s.p_graft = op == Operator::kGraft ? 1.0 : 0.0;
  s.weights_only = op == Operator::kWeightMutation;
  return s;
}

class OffspringOfEachOperator : public ::testing::TestWithParam<Operator> {};

TEST_P(OffspringOfEachOperator, PassValidationAndEveryBudgetAfterUnrolling) {
  const Operator op = GetParam();
  ParentPool pool(17 + static_cast<std::uint64_t>(op));
  const OperatorSettings settings = only(op);
  const proto::RandomGenomeSettings random;
  Rng rng(Rng::derive(99, "offspring", {static_cast<std::uint64_t>(op)}));
  int fell_back = 0;
  int as_drawn = 0;
  for (int i = 0; i < kOffspring; ++i) {
    const proto::Genome a = pool.pick();
    const proto::Genome b = pool.pick();
    const Offspring child = make_offspring(a, b, rng, settings, pool.budget(), random);
    const std::string problem = budget_problem(child.genome, pool.budget());
    ASSERT_EQ(problem, "") << operator_name(op) << " offspring " << i;
    ASSERT_EQ(child.genome.nodes[0].brain.neurons.size() >= 2, true);
    fell_back += child.fell_back ? 1 : 0;
    as_drawn += child.op == op ? 1 : 0;
    pool.offer(child.genome);
  }
  std::printf("%s: %d of %d offspring fell back\n", std::string(operator_name(op)).c_str(), fell_back,
              kOffspring);
  // The operator itself, not the fallback, makes almost every offspring.
  EXPECT_LT(fell_back, kOffspring / 20) << operator_name(op);
  EXPECT_GT(as_drawn, kOffspring * 95 / 100) << operator_name(op);
}

INSTANTIATE_TEST_SUITE_P(Operators, OffspringOfEachOperator,
                         ::testing::Values(Operator::kMutation, Operator::kCrossover,
                                           Operator::kGraft, Operator::kWeightMutation),
                         [](const auto& param_info) { return std::string(operator_name(param_info.param)); });

// The raw operators (before the offspring gate) may exceed a budget but
// never break a reference, a range or a neuron-kind rule.
TEST(RawOperators, NeverProduceMalformedGenomes) {
  ParentPool pool(5);
  const proto::RandomGenomeSettings random;
  const MutationSettings mutation;
  Rng rng(Rng::derive(5, "raw"));
  int over_budget = 0;
  for (int i = 0; i < kOffspring; ++i) {
    const proto::Genome& a = pool.pick();
    proto::Genome m = a;
    mutate(m, rng, mutation, pool.budget(), random);
    const proto::Genome& b = pool.pick();
    const proto::Genome children[3] = {m, crossover(a, b, rng, pool.budget()),
                                       graft(a, b, rng, pool.budget())};
    for (const proto::Genome& c : children) {
      const Status s = proto::validate_genome(c, pool.budget());
      if (s.code() == Status::Code::kOverBudget) {
        ++over_budget;
        continue;
      }
      ASSERT_TRUE(s.is_ok()) << "raw offspring " << i << ": " << s.to_string();
    }
    if (proto::validate_genome(m, pool.budget()).is_ok()) pool.offer(m);
  }
  std::printf("raw operators: %d of %d results over budget\n", over_budget, 3 * kOffspring);
  EXPECT_LT(over_budget, 3 * kOffspring / 10);
}

TEST(Mutation, MakesAboutOneChangePerGenome) {
  ParentPool pool(8);
  const proto::RandomGenomeSettings random;
  const MutationSettings settings;
  Rng rng(Rng::derive(8, "rate"));
  double total = 0.0;
  int unchanged = 0;
  const int passes = 4000;
  for (int i = 0; i < passes; ++i) {
    proto::Genome g = pool.pick();
    const MutationReport r = mutate(g, rng, settings, pool.budget(), random);
    total += r.total();
    unchanged += r.total() == 0 ? 1 : 0;
  }
  const double mean = total / passes;
  std::printf("mutation: %.3f changes per pass, %d of %d passes changed nothing\n", mean, unchanged, passes);
  EXPECT_GT(mean, 0.85);
  EXPECT_LT(mean, 1.15);
  // Roughly Poisson(1): about e^-1 of the passes change nothing.
  EXPECT_GT(unchanged, passes / 5);
  EXPECT_LT(unchanged, passes / 2);
}

TEST(Mutation, RateScalesTheNumberOfChanges) {
  ParentPool pool(9);
  const proto::RandomGenomeSettings random;
  const MutationSettings settings;
  Rng rng(Rng::derive(9, "scale"));
  double low = 0.0;
  double high = 0.0;
  for (int i = 0; i < 3000; ++i) {
    proto::Genome g = pool.pick();
    proto::Genome h = g;
    low += mutate(g, rng, settings, pool.budget(), random, 0.5).total();
    high += mutate(h, rng, settings, pool.budget(), random, 3.0).total();
  }
  EXPECT_GT(high, 4.0 * low);
}

TEST(Offspring, SameParentsAndStreamGiveTheSameOffspring) {
  ParentPool pool(10);
  const OperatorSettings settings;
  for (std::uint64_t k = 0; k < 100; ++k) {
    const proto::Genome a = pool.pick();
    const proto::Genome b = pool.pick();
    Rng r1(Rng::derive(10, "same", {k}));
    Rng r2(Rng::derive(10, "same", {k}));
    const Offspring x = make_offspring(a, b, r1, settings, pool.budget(), {});
    const Offspring y = make_offspring(a, b, r2, settings, pool.budget(), {});
    EXPECT_EQ(x.genome, y.genome) << k;
    EXPECT_EQ(x.op, y.op) << k;
  }
}

TEST(Mutation, OffspringDiffersFromItsParent) {
  ParentPool pool(11);
  Rng rng(Rng::derive(11, "differs"));
  for (int i = 0; i < 500; ++i) {
    const proto::Genome parent = pool.pick();
    proto::Genome out;
    int attempts = 0;
    ASSERT_TRUE(try_operator(Operator::kMutation, parent, parent, rng, OperatorSettings{},
                             pool.budget(), {}, out, attempts));
    EXPECT_NE(out, parent);
  }
}

TEST(Crossover, KeepsTheFirstParentsRootAndMixesNodes) {
  ParentPool pool(12);
  Rng rng(Rng::derive(12, "crossover"));
  int from_b = 0;
  for (int i = 0; i < 1000; ++i) {
    const proto::Genome a = proto::random_genome(rng, pool.budget());
    const proto::Genome b = proto::random_genome(rng, pool.budget());
    const proto::Genome c = crossover(a, b, rng, pool.budget());
    ASSERT_FALSE(c.nodes.empty());
    EXPECT_EQ(c.nodes[0].size, a.nodes[0].size);
    EXPECT_EQ(c.nodes[0].joint, a.nodes[0].joint);
    for (std::size_t n = 1; n < c.nodes.size(); ++n) {
      if (n < b.nodes.size() && c.nodes[n].size == b.nodes[n].size) {
        ++from_b;
        break;
      }
    }
  }
  EXPECT_GT(from_b, 300);
}

TEST(Graft, AttachesPartOfTheSecondParent) {
  ParentPool pool(13);
  Rng rng(Rng::derive(13, "graft"));
  int grafted = 0;
  for (int i = 0; i < 1000; ++i) {
    const proto::Genome a = proto::random_genome(rng, pool.budget());
    const proto::Genome b = proto::random_genome(rng, pool.budget());
    const proto::Genome c = graft(a, b, rng, pool.budget());
    EXPECT_EQ(c.nodes[0].size, a.nodes[0].size);
    EXPECT_EQ(c.global.neurons, a.global.neurons);
    bool has_b = false;
    for (const proto::Node& n : c.nodes) {
      for (const proto::Node& m : b.nodes) has_b = has_b || n.size == m.size;
    }
    grafted += has_b ? 1 : 0;
  }
  EXPECT_EQ(grafted, 1000);
}

TEST(Graft, RemovesVisionNeuronsFromTheGraftedRoot) {
  Rng r1(1);
  Rng r2(2);
  const proto::Genome a = proto::random_genome(r1);
  proto::Genome b = proto::random_genome(r2);
  proto::Neuron v;
  v.kind = proto::NeuronKind::kVisionAlpha;
  b.nodes[0].brain.neurons.push_back(v);
  const auto vi = static_cast<std::uint16_t>(b.nodes[0].brain.neurons.size() - 1);
  b.nodes[0].brain.links.push_back({{proto::Scope::kLocal, 0, vi}, 1, 0.5});
  ASSERT_TRUE(proto::validate_genome(b).is_ok());
  Rng rng(3);
  for (int i = 0; i < 50; ++i) {
    const proto::Genome c = graft(a, b, rng, {});
    const Status s = proto::validate_genome(c);
    EXPECT_TRUE(s.is_ok() || s.code() == Status::Code::kOverBudget) << s.to_string();
  }
}

}  // namespace
}  // namespace mg::coordinator
