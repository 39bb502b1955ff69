// Structural edits keep a genome's references coherent.
#include <gtest/gtest.h>

#include "coordinator/evolution/genome_edit.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::coordinator {
namespace {

using proto::Genome;
using proto::NeuronKind;
using proto::Scope;

proto::Neuron neuron(NeuronKind k) {
  proto::Neuron n;
  n.kind = k;
  return n;
}

// root -(link 0)-> limb -(link 0)-> foot, root -(link 1)-> foot; one global neuron.
Genome chain() {
  Genome g;
  g.nodes.resize(3);
  for (auto& n : g.nodes) {
    n.brain.neurons = {neuron(NeuronKind::kJointSensor), neuron(NeuronKind::kEffector),
                       neuron(NeuronKind::kComputational), neuron(NeuronKind::kOscillator)};
  }
  g.nodes[0].links = {proto::Link{.child = 1}, proto::Link{.child = 2, .face = proto::Face::kNegX}};
  g.nodes[1].links = {proto::Link{.child = 2, .face = proto::Face::kPosZ}};
  g.nodes[0].brain.links = {{{Scope::kLocal, 0, 3}, 2, 1.0},
                            {{Scope::kChild, 0, 2}, 1, 2.0},
                            {{Scope::kChild, 1, 3}, 1, 3.0}};
  g.nodes[1].brain.links = {{{Scope::kParent, 0, 3}, 2, 4.0}, {{Scope::kGlobal, 0, 0}, 1, 5.0}};
  g.nodes[2].brain.links = {{{Scope::kLocal, 0, 2}, 1, -1.0}};
  g.global.neurons = {neuron(NeuronKind::kOscillator)};
  g.global.links = {{{Scope::kNode, 2, 3}, 0, -2.0}, {{Scope::kNode, 1, 2}, 0, -3.0}};
  return g;
}

TEST(GenomeEdit, ChainFixtureIsValid) { ASSERT_EQ(testing::budget_problem(chain(), {}), ""); }

TEST(GenomeEdit, RemoveNeuronRenumbersEveryReference) {
  Genome g = chain();
  remove_neuron(g, 1, 2);  // limb's computational neuron
  ASSERT_EQ(testing::budget_problem(g, {}), "");
  ASSERT_EQ(g.nodes[1].brain.neurons.size(), 3u);
  // Root's child reference to limb neuron 2 is gone; to foot neuron 3 untouched.
  ASSERT_EQ(g.nodes[0].brain.links.size(), 2u);
  EXPECT_EQ(g.nodes[0].brain.links[1].weight, 3.0);
  // The limb's link into neuron 2 is gone.
  ASSERT_EQ(g.nodes[1].brain.links.size(), 1u);
  EXPECT_EQ(g.nodes[1].brain.links[0].weight, 5.0);
  // The global node reference to limb neuron 2 is gone.
  ASSERT_EQ(g.global.links.size(), 1u);
  EXPECT_EQ(g.global.links[0].weight, -2.0);
}

TEST(GenomeEdit, RemoveNeuronShiftsHigherIndices) {
  Genome g = chain();
  remove_neuron(g, 2, 2);  // foot's computational; foot neuron 3 becomes 2
  ASSERT_EQ(testing::budget_problem(g, {}), "");
  EXPECT_EQ(g.nodes[0].brain.links[2].source.neuron, 2);  // child 1 -> foot
  EXPECT_EQ(g.global.links[0].source.neuron, 2);          // node 2 neuron 3 -> 2
  EXPECT_TRUE(g.nodes[2].brain.links.empty());            // it read neuron 2
}

TEST(GenomeEdit, RemoveGlobalNeuronDropsItsReaders) {
  Genome g = chain();
  remove_neuron(g, kGlobalNet, 0);
  ASSERT_EQ(testing::budget_problem(g, {}), "");
  EXPECT_TRUE(g.global.links.empty());
  ASSERT_EQ(g.nodes[1].brain.links.size(), 1u);
}

TEST(GenomeEdit, RemoveLinkDropsAndRenumbersChildReferences) {
  Genome g = chain();
  remove_link(g, 0, 0);
  ASSERT_EQ(testing::budget_problem(g, {}), "");
  ASSERT_EQ(g.nodes[0].links.size(), 1u);
  ASSERT_EQ(g.nodes[0].brain.links.size(), 2u);
  EXPECT_EQ(g.nodes[0].brain.links[1].source.index, 0);
  EXPECT_EQ(g.nodes[0].brain.links[1].weight, 3.0);
}

TEST(GenomeEdit, GarbageCollectsUnreachableNodes) {
  Genome g = chain();
  remove_link(g, 0, 0);  // the limb is now unreachable
  EXPECT_EQ(remove_unreachable_nodes(g), 1);
  ASSERT_EQ(testing::budget_problem(g, {}), "");
  ASSERT_EQ(g.nodes.size(), 2u);
  EXPECT_EQ(g.nodes[0].links[0].child, 1);
  ASSERT_EQ(g.global.links.size(), 1u);
  EXPECT_EQ(g.global.links[0].source.index, 1);  // foot renumbered 2 -> 1
  EXPECT_EQ(g.global.links[0].weight, -2.0);
}

TEST(GenomeEdit, RepairRedrawsOrDropsStaleReferences) {
  Genome g = chain();
  g.nodes[0].links[0].child = 2;         // child 0 now the foot: neuron 2 still exists
  g.nodes[2].brain.neurons.resize(2);    // but the foot loses neurons 2 and 3
  Rng rng(1);
  EXPECT_GT(repair_references(g, rng, {}), 0);
  EXPECT_EQ(testing::budget_problem(g, {}), "");
}

TEST(GenomeEdit, StructureDigestIgnoresWeightsOnly) {
  Genome a = chain();
  Genome b = a;
  b.nodes[1].brain.links[0].weight = -1.0;
  EXPECT_EQ(structure_digest(a), structure_digest(b));
  b.nodes[1].brain.links[0].target = 1;
  EXPECT_NE(structure_digest(a), structure_digest(b));
  Genome c = a;
  c.nodes[2].size[1] = 0.25;
  EXPECT_NE(structure_digest(a), structure_digest(c));
}

TEST(GenomeEdit, RandomSourcesAreAlwaysLegal) {
  Rng rng(Rng::derive(2, "sources"));
  for (int i = 0; i < 2000; ++i) {
    Genome g = proto::random_genome(rng);
    const int owner = static_cast<int>(rng.below(g.nodes.size() + 1)) - 1;
    proto::Subnetwork& net = subnetwork(g, owner);
    proto::NeuronRef src;
    const int target = random_target(net, rng);
    if (target < 0 || !random_source(g, owner, rng, {}, src)) continue;
    if (static_cast<int>(net.links.size()) >= proto::GenomeBudget{}.max_links_per_subnetwork) continue;
    net.links.push_back({src, static_cast<std::uint16_t>(target), 0.5});
    ASSERT_EQ(testing::budget_problem(g, {}), "") << "owner " << owner;
  }
}

}  // namespace
}  // namespace mg::coordinator
