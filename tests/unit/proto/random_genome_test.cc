#include "proto/genome/random_genome.h"

#include <algorithm>
#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include "proto/genome/unroll.h"
#include "proto/genome/validate.h"

namespace mg::proto {
namespace {

// True when the effector of every node has an input from an oscillator
// (a local one, or one of the global subnetwork).
bool every_effector_driven(const Genome& g) {
  for (const Node& node : g.nodes) {
    bool driven = false;
    for (const NeuralLink& l : node.brain.links) {
      if (node.brain.neurons[l.target].kind != NeuronKind::kEffector) continue;
      const Neuron* src = nullptr;
      if (l.source.scope == Scope::kLocal) src = &node.brain.neurons[l.source.neuron];
      if (l.source.scope == Scope::kGlobal) src = &g.global.neurons[l.source.neuron];
      if (src != nullptr && src->kind == NeuronKind::kOscillator) driven = true;
    }
    if (!driven) return false;
  }
  return true;
}

TEST(RandomGenome, TenThousandGenomesValidateWithinTheDefaultBudget) {
  Rng rng(Rng::derive(3, "random-genomes"));
  const GenomeBudget budget;
  std::vector<int> node_counts(budget.max_nodes + 1, 0);
  int max_parts = 0;
  for (int i = 0; i < 10000; ++i) {
    const Genome g = random_genome(rng, budget);
    const Status s = validate_genome(g, budget);
    ASSERT_TRUE(s.is_ok()) << "genome " << i << ": " << s.to_string();
    const auto parts = unroll(g, budget.max_parts);
    ASSERT_TRUE(parts.ok());
    // Every creature has a joint to move, and every joint is driven by an oscillator.
    ASSERT_GE(parts->size(), 2u) << "genome " << i;
    ASSERT_TRUE(every_effector_driven(g)) << "genome " << i;
    ++node_counts[g.nodes.size()];
    max_parts = std::max(max_parts, static_cast<int>(parts->size()));
  }
  // Default settings: 1 to 5 nodes, each count drawn often.
  for (int n = 1; n <= 5; ++n) EXPECT_GT(node_counts[static_cast<std::size_t>(n)], 1000) << n;
  for (int n = 6; n <= budget.max_nodes; ++n) EXPECT_EQ(node_counts[static_cast<std::size_t>(n)], 0) << n;
  EXPECT_LE(max_parts, budget.max_parts);
}

TEST(RandomGenome, DrawsWithinTheDocumentedRanges) {
  Rng rng(Rng::derive(3, "ranges"));
  for (int i = 0; i < 500; ++i) {
    const Genome g = random_genome(rng);
    for (const Node& n : g.nodes) {
      for (double s : n.size) {
        EXPECT_GE(s, 0.06);
        EXPECT_LE(s, 0.6);
      }
      EXPECT_GE(n.joint.limit_lo, -1.5);
      EXPECT_LE(n.joint.limit_hi, 1.5);
      EXPECT_GE(n.joint.strength, 0.3);
      EXPECT_LE(n.recursion_limit, 3);
      EXPECT_GE(n.brain.neurons.size(), 2u);
      EXPECT_LE(n.brain.neurons.size(), 5u);
      EXPECT_LE(n.links.size(), 3u);
      for (const Neuron& nr : n.brain.neurons) EXPECT_FALSE(is_vision(nr.kind));
    }
    EXPECT_GE(g.global.neurons.size(), 1u);
    EXPECT_LE(g.global.neurons.size(), 2u);
    EXPECT_EQ(g.global.neurons[0].kind, NeuronKind::kOscillator);
  }
}

TEST(RandomGenome, IsAPureFunctionOfTheStream) {
  Rng a(42);
  Rng b(42);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(random_genome(a), random_genome(b));
  EXPECT_EQ(a.state(), b.state());
  Rng c(43);
  Rng d(42);
  EXPECT_NE(random_genome(c), random_genome(d));
}

TEST(RandomGenome, RespectsTightBudgets) {
  std::vector<GenomeBudget> budgets;
  GenomeBudget b;
  b.max_parts = 1;
  budgets.push_back(b);
  b = GenomeBudget{};
  b.max_parts = 3;
  b.max_total_neurons = 7;
  budgets.push_back(b);
  b = GenomeBudget{};
  b.max_nodes = 1;
  b.max_recursion = 1;
  budgets.push_back(b);
  b = GenomeBudget{};
  b.max_links_per_node = 0;
  b.max_links_per_subnetwork = 0;
  b.max_global_neurons = 0;
  budgets.push_back(b);
  b = GenomeBudget{};
  b.max_neurons_per_node = 2;
  b.max_links_per_subnetwork = 1;
  b.max_total_neurons = 2 * b.max_parts;
  budgets.push_back(b);
  b = GenomeBudget{};
  b.max_parts = 4;
  b.max_total_neurons = 8;
  b.max_global_neurons = 0;
  budgets.push_back(b);

  RandomGenomeSettings wild;  // settings beyond the budget get clamped
  wild.min_nodes = 8;
  wild.max_nodes = 100;
  wild.max_links_per_node = 10;
  wild.max_recursion = 9;
  wild.max_extra_neurons = 50;
  wild.max_global_neurons = 50;
  wild.neural_link_density = 100.0;

  Rng rng(Rng::derive(3, "tight"));
  for (std::size_t k = 0; k < budgets.size(); ++k) {
    for (const RandomGenomeSettings& s : {RandomGenomeSettings{}, wild}) {
      for (int i = 0; i < 300; ++i) {
        const Genome g = random_genome(rng, budgets[k], s);
        const Status st = validate_genome(g, budgets[k]);
        ASSERT_TRUE(st.is_ok()) << "budget " << k << ", genome " << i << ": " << st.to_string();
      }
    }
  }
}

TEST(RandomGenome, ShrinksOverBudgetDrawsToFit) {
  // Large bodies under the default budget: the re-draw-then-shrink path.
  RandomGenomeSettings big;
  big.min_nodes = 12;
  big.max_nodes = 12;
  big.max_links_per_node = 6;
  big.max_recursion = 4;
  big.max_extra_neurons = 8;
  big.max_global_neurons = 6;
  Rng rng(Rng::derive(3, "shrink"));
  const GenomeBudget budget;
  int full_size = 0;
  for (int i = 0; i < 300; ++i) {
    const Genome g = random_genome(rng, budget, big);
    ASSERT_TRUE(validate_genome(g, budget).is_ok()) << validate_genome(g, budget).to_string();
    if (g.nodes.size() == 12) ++full_size;
  }
  EXPECT_GT(full_size, 0);
}

}  // namespace
}  // namespace mg::proto
