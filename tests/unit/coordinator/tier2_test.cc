// Tier-2 operators: topology-preserving weight mutation and vision infusion.
#include <algorithm>
#include <cstddef>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "coordinator/evolution/genome_edit.h"
#include "coordinator/evolution/ground.h"
#include "coordinator/evolution/vision_infusion.h"
#include "coordinator/evolution/weight_mutation.h"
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

// A root with two (mirrored) links to a limb node that repeats once more
// under itself; `limb_extra` computational neurons in the limb.
Genome walker(int limb_extra = 1) {
  Genome g;
  proto::Node root;
  root.size = {0.5, 0.3, 0.2};
  root.links.push_back(proto::Link{.child = 1, .face = proto::Face::kPosY});
  proto::Link twin = root.links[0];
  twin.reflect = true;
  root.links.push_back(twin);
  root.brain.neurons = {neuron(NeuronKind::kJointSensor), neuron(NeuronKind::kEffector),
                        neuron(NeuronKind::kOscillator)};
  root.brain.links = {{{Scope::kLocal, 0, 2}, 1, 1.0}};
  proto::Node limb;
  limb.size = {0.1, 0.1, 0.4};
  limb.recursion_limit = 2;
  limb.links.push_back(proto::Link{.child = 1, .face = proto::Face::kPosZ, .scale = 0.8});
  limb.brain.neurons = {neuron(NeuronKind::kJointSensor), neuron(NeuronKind::kEffector)};
  for (int i = 0; i < limb_extra; ++i) limb.brain.neurons.push_back(neuron(NeuronKind::kComputational));
  limb.brain.links = {{{Scope::kParent, 0, 2}, 1, 0.5}, {{Scope::kLocal, 0, 0}, 1, -0.5}};
  g.nodes = {root, limb};
  g.global.neurons = {neuron(NeuronKind::kOscillator)};
  g.global.links = {{{Scope::kNode, 1, 0}, 0, 0.25}};
  return g;
}

// Checks the infusion contract on `after` against `before` for `vision`.
void expect_infusion_contract(const Genome& before, const Genome& after, const VisionList& vision,
                              const proto::GenomeBudget& budget) {
  ASSERT_EQ(testing::budget_problem(after, budget), "");
  ASSERT_EQ(after.nodes.size(), before.nodes.size());
  EXPECT_EQ(after.global, before.global);
  const auto& rb = before.nodes[0].brain;
  const auto& ra = after.nodes[0].brain;
  // Exactly the chosen neurons, appended in the order sva, svd, svaz.
  std::vector<NeuronKind> want;
  if (has_vision_neuron(vision, VisionNeuron::kSva)) want.push_back(NeuronKind::kVisionAlpha);
  if (has_vision_neuron(vision, VisionNeuron::kSvd)) want.push_back(NeuronKind::kVisionSignedDistance);
  if (has_vision_neuron(vision, VisionNeuron::kSvaz)) want.push_back(NeuronKind::kVisionBeta);
  ASSERT_EQ(ra.neurons.size(), rb.neurons.size() + want.size());
  for (std::size_t i = 0; i < rb.neurons.size(); ++i) EXPECT_EQ(ra.neurons[i], rb.neurons[i]);
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_EQ(ra.neurons[rb.neurons.size() + i].kind, want[i]);
  const std::size_t first_new = rb.neurons.size();

  auto parts = proto::unroll(after, budget.max_parts);
  ASSERT_TRUE(parts.ok());
  std::vector<bool> direct_child(after.nodes.size(), false);
  for (const auto& p : *parts) {
    if (p.parent == 0) direct_child[static_cast<std::size_t>(p.node)] = true;
  }
  for (std::size_t n = 0; n < after.nodes.size(); ++n) {
    const auto& nb = before.nodes[n];
    const auto& na = after.nodes[n];
    EXPECT_EQ(na.links, nb.links);
    EXPECT_EQ(na.size, nb.size);
    if (n > 0) {
      EXPECT_EQ(na.brain.neurons, nb.brain.neurons);
    }
    // Old links untouched, new links appended.
    ASSERT_GE(na.brain.links.size(), nb.brain.links.size());
    for (std::size_t i = 0; i < nb.brain.links.size(); ++i) EXPECT_EQ(na.brain.links[i], nb.brain.links[i]);
    for (std::size_t i = nb.brain.links.size(); i < na.brain.links.size(); ++i) {
      const proto::NeuralLink& l = na.brain.links[i];
      EXPECT_GE(l.source.neuron, first_new);
      EXPECT_FALSE(proto::is_sensor(na.brain.neurons[l.target].kind));
      if (l.source.scope == Scope::kLocal) {
        EXPECT_EQ(n, 0u) << "a local vision link outside the root";
        continue;
      }
      ASSERT_EQ(l.source.scope, Scope::kParent) << "node " << n;
      ASSERT_TRUE(direct_child[n]) << "node " << n << " is not a direct child of the root";
      // In every part grown from this node the reference reaches the root's
      // vision neuron or nothing.
      for (std::size_t p = 1; p < parts->size(); ++p) {
        if ((*parts)[p].node != static_cast<int>(n) || (*parts)[p].parent == 0) continue;
        const auto& parent = (*parts)[static_cast<std::size_t>((*parts)[p].parent)];
        EXPECT_NE(parent.node, 0);
        EXPECT_LE(after.nodes[static_cast<std::size_t>(parent.node)].brain.neurons.size(), l.source.neuron);
      }
    }
  }
}

TEST(VisionInfusion, AddsTheChosenNeuronsLinkedToEveryRootAndRootChildNeuron) {
  const Genome before = walker();
  Genome g = before;
  const VisionList vision{VisionNeuron::kSvd, VisionNeuron::kSvaz};
  Rng topo(1);
  Rng weights(2);
  auto report = infuse_vision(g, vision, topo, weights, {});
  ASSERT_TRUE(report.ok()) << report.status().to_string();
  expect_infusion_contract(before, g, vision, {});
  EXPECT_EQ(report->neurons, (std::vector<int>{3, 4}));
  EXPECT_EQ(report->linked_children, (std::vector<int>{1}));
  // Root: 2 valid targets (effector, oscillator); limb: 2 (effector, computational).
  EXPECT_EQ(report->links, 2 * 2 + 2 * 2);
  EXPECT_EQ(g.nodes[0].brain.links.size(), 1u + 4u);
  EXPECT_EQ(g.nodes[1].brain.links.size(), 2u + 4u);
}

TEST(VisionInfusion, LeavesOutAChildWhoseOtherCopiesWouldAlsoBeReached) {
  // The limb's second segment has the limb as parent; with 5 limb neurons a
  // parent reference to neuron 3 or 4 would reach the limb's own neurons.
  const Genome before = walker(3);
  Genome g = before;
  Rng topo(1);
  Rng weights(2);
  auto report = infuse_vision(g, VisionList{VisionNeuron::kSva, VisionNeuron::kSvd}, topo, weights, {});
  ASSERT_TRUE(report.ok()) << report.status().to_string();
  EXPECT_EQ(report->skipped_children, (std::vector<int>{1}));
  EXPECT_TRUE(report->linked_children.empty());
  EXPECT_EQ(g.nodes[1].brain, before.nodes[1].brain);
  expect_infusion_contract(before, g, VisionList{VisionNeuron::kSva, VisionNeuron::kSvd}, {});
}

TEST(VisionInfusion, HoldsOnRandomGenomesForEverySubset) {
  Rng rng(Rng::derive(4, "infusion"));
  const proto::GenomeBudget budget;
  int infused = 0;
  for (int i = 0; i < 2000; ++i) {
    const Genome before = proto::random_genome(rng, budget);
    VisionList vision;
    if ((i & 1) != 0) vision.push_back(VisionNeuron::kSva);
    if ((i & 2) != 0) vision.push_back(VisionNeuron::kSvd);
    if ((i & 4) != 0 || (i & 7) == 0) vision.push_back(VisionNeuron::kSvaz);
    Genome g = before;
    Rng topo = rng.child("topology", {static_cast<std::uint64_t>(i)});
    Rng weights = rng.child("weights", {static_cast<std::uint64_t>(i)});
    auto report = infuse_vision(g, vision, topo, weights, budget);
    if (!report.ok()) {
      EXPECT_EQ(report.status().code(), Status::Code::kOverBudget) << report.status().to_string();
      EXPECT_EQ(g, before);
      continue;
    }
    ++infused;
    expect_infusion_contract(before, g, vision, budget);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_GT(infused, 1800);
}

// With the Tier-2 allowance, every genome that fits the budget takes every
// vision subset, and each vision neuron gets the same links whichever
// subset it comes with: no setting loses a replica or a link to room.
TEST(VisionInfusion, WithTheAllowanceEverySubsetFitsAndEachNeuronGetsTheSameLinks) {
  Rng rng(Rng::derive(5, "allowance"));
  const proto::GenomeBudget budget;
  const std::vector<VisionList> subsets = {
      {VisionNeuron::kSva}, {VisionNeuron::kSvd}, {VisionNeuron::kSvaz},
      {VisionNeuron::kSva, VisionNeuron::kSvd}, {VisionNeuron::kSva, VisionNeuron::kSvaz},
      {VisionNeuron::kSvd, VisionNeuron::kSvaz}, {VisionNeuron::kSva, VisionNeuron::kSvd, VisionNeuron::kSvaz}};
  // Random genomes, and the hard case: a root at the neuron and link budgets.
  std::vector<Genome> genomes;
  for (int i = 0; i < 500; ++i) genomes.push_back(proto::random_genome(rng, budget));
  Genome full = walker();
  auto& root = full.nodes[0].brain;
  while (static_cast<int>(root.neurons.size()) < budget.max_neurons_per_node) {
    root.neurons.push_back(neuron(NeuronKind::kComputational));
  }
  for (std::uint16_t t = 3; static_cast<int>(root.links.size()) < budget.max_links_per_subnetwork; ++t) {
    root.links.push_back({{Scope::kLocal, 0, static_cast<std::uint16_t>(t % 10)}, static_cast<std::uint16_t>(3 + t % 7), 0.1});
  }
  ASSERT_EQ(testing::budget_problem(full, budget), "");
  {
    // Without the allowance this root cannot take three vision neurons.
    Genome g = full;
    Rng topo(1);
    Rng weights(2);
    EXPECT_EQ(infuse_vision(g, subsets.back(), topo, weights, budget).status().code(), Status::Code::kOverBudget);
  }
  genomes.push_back(full);
  for (std::size_t i = 0; i < genomes.size(); ++i) {
    const Genome& before = genomes[i];
    std::optional<int> per_neuron;
    for (const VisionList& vision : subsets) {
      const proto::GenomeBudget room = with_vision_allowance(budget, vision.size());
      Genome g = before;
      Rng topo(Rng::derive(7, "topology", {i}));
      Rng weights(Rng::derive(7, "weights", {i}));
      auto report = infuse_vision(g, vision, topo, weights, room);
      ASSERT_TRUE(report.ok()) << "genome " << i << ", " << format_vision_list(vision) << ": "
                               << report.status().to_string();
      expect_infusion_contract(before, g, vision, room);
      ASSERT_EQ(report->links % static_cast<int>(vision.size()), 0);
      const int links = report->links / static_cast<int>(vision.size());
      if (!per_neuron) per_neuron = links;
      EXPECT_EQ(links, *per_neuron) << "genome " << i << ", " << format_vision_list(vision);
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST(VisionInfusion, IsReproducibleAndClonesDifferOnlyInWeights) {
  const Genome seed = walker();
  const VisionList vision{VisionNeuron::kSva, VisionNeuron::kSvd, VisionNeuron::kSvaz};
  auto infuse = [&](std::uint64_t weight_key) {
    Genome g = seed;
    Rng topo(77);
    Rng weights(weight_key);
    EXPECT_TRUE(infuse_vision(g, vision, topo, weights, {}).ok());
    return g;
  };
  EXPECT_EQ(infuse(5), infuse(5));
  const Genome a = infuse(5);
  const Genome b = infuse(6);
  EXPECT_EQ(structure_digest(a), structure_digest(b));
  EXPECT_NE(neural_weights(a), neural_weights(b));
}

TEST(VisionInfusion, RejectsAKindAlreadyPresentAndTheNeuronBudget) {
  Genome g = walker();
  Rng topo(1);
  Rng weights(2);
  ASSERT_TRUE(infuse_vision(g, VisionList{VisionNeuron::kSva}, topo, weights, {}).ok());
  const Genome once = g;
  auto again = infuse_vision(g, VisionList{VisionNeuron::kSva, VisionNeuron::kSvd}, topo, weights, {});
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(g, once);
  proto::GenomeBudget tight;
  tight.max_neurons_per_node = 4;
  Genome h = walker();
  auto over = infuse_vision(h, VisionList{VisionNeuron::kSva, VisionNeuron::kSvd}, topo, weights, tight);
  ASSERT_FALSE(over.ok());
  EXPECT_EQ(over.status().code(), Status::Code::kOverBudget);
  EXPECT_EQ(h, walker());
}

TEST(VisionInfusion, DrawsATopologySubsetWhenTheLinkBudgetIsShort) {
  proto::GenomeBudget budget;
  budget.max_links_per_subnetwork = 3;  // root has 1 link: 2 free slots for 6 candidates
  const Genome seed = walker();
  auto infuse = [&](std::uint64_t weight_key) {
    Genome g = seed;
    Rng topo(9);
    Rng weights(weight_key);
    auto r = infuse_vision(g, VisionList{VisionNeuron::kSva, VisionNeuron::kSvd, VisionNeuron::kSvaz}, topo, weights, budget);
    EXPECT_TRUE(r.ok()) << r.status().to_string();
    return g;
  };
  const Genome a = infuse(1);
  EXPECT_EQ(a.nodes[0].brain.links.size(), 3u);
  EXPECT_EQ(structure_digest(a), structure_digest(infuse(2)));
}

TEST(VisionListParsing, AcceptsListsInAnyOrderAndNamesBadItems) {
  auto v = parse_vision_list("svaz,svd");
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(*v, (VisionList{VisionNeuron::kSvd, VisionNeuron::kSvaz}));  // canonical order
  EXPECT_EQ(format_vision_list(*v), "svd,svaz");
  EXPECT_TRUE(parse_vision_list("")->empty());
  EXPECT_TRUE(parse_vision_list("none")->empty());
  auto bad = parse_vision_list("sva,eye");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().message(), "vision[1]: unknown vision neuron 'eye' (expected sva, svd or svaz)");
  auto twice = parse_vision_list("sva,svd,sva");
  ASSERT_FALSE(twice.ok());
  EXPECT_EQ(twice.status().message(), "vision[2]: 'sva' given twice");
  EXPECT_EQ(parse_vision_list("sva,").status().message(),
            "vision[1]: unknown vision neuron '' (expected sva, svd or svaz)");
}

TEST(VisionListParsing, FormatAndParseRoundTripEverySubset) {
  for (int mask = 0; mask < 8; ++mask) {
    VisionList list;
    for (VisionNeuron n : kVisionNeurons) {
      if (((mask >> static_cast<int>(n)) & 1) != 0) {
        ASSERT_TRUE(add_vision_neuron(list, n).is_ok());
      }
    }
    EXPECT_TRUE(is_canonical(list));
    const std::string text = format_vision_list(list);
    auto back = parse_vision_list(text);
    ASSERT_TRUE(back.ok()) << text;
    EXPECT_EQ(*back, list) << text;
  }
  // The stored text (grounds.vision, hashed by the digest) is the names in
  // the order sva, svd, svaz, whatever order they were given in.
  VisionList list;
  for (VisionNeuron n : {VisionNeuron::kSvaz, VisionNeuron::kSva, VisionNeuron::kSvd}) {
    ASSERT_TRUE(add_vision_neuron(list, n).is_ok());
  }
  EXPECT_EQ(format_vision_list(list), "sva,svd,svaz");
  EXPECT_FALSE(add_vision_neuron(list, VisionNeuron::kSvd).is_ok());
  EXPECT_EQ(list.size(), 3u);
  EXPECT_FALSE(is_canonical(VisionList{VisionNeuron::kSvd, VisionNeuron::kSva}));
  EXPECT_FALSE(is_canonical(VisionList{VisionNeuron::kSva, VisionNeuron::kSva}));
}

TEST(VisionListNames, NamesWordsAndKinds) {
  EXPECT_EQ(vision_neuron_name(VisionNeuron::kSvd), "svd");
  EXPECT_EQ(vision_neuron_word(VisionNeuron::kSvd), "signed distance");
  EXPECT_EQ(vision_neuron_kind(VisionNeuron::kSvaz), NeuronKind::kVisionBeta);
  EXPECT_EQ(vision_neuron_from_name("sva"), VisionNeuron::kSva);
  EXPECT_FALSE(vision_neuron_from_name("SVA").has_value());
}

TEST(WeightMutation, ChangesNoStructureAndAboutTenPercentOfTheWeights) {
  Rng rng(Rng::derive(6, "weights"));
  const WeightMutationSettings settings;
  std::size_t weights = 0;
  std::size_t changed = 0;
  for (int i = 0; i < 2000; ++i) {
    const Genome before = proto::random_genome(rng);
    Genome after = before;
    mutate_weights(after, rng, settings);
    ASSERT_EQ(structure_digest(after), structure_digest(before));
    ASSERT_EQ(testing::budget_problem(after, {}), "");
    const auto wb = neural_weights(before);
    const auto wa = neural_weights(after);
    ASSERT_EQ(wa.size(), wb.size());
    for (std::size_t k = 0; k < wa.size(); ++k) changed += wa[k] != wb[k] ? 1 : 0;
    weights += wb.size();
  }
  ASSERT_GT(weights, 10000u);
  const double fraction = static_cast<double>(changed) / static_cast<double>(weights);
  EXPECT_GT(fraction, 0.09);
  EXPECT_LT(fraction, 0.11);
}

TEST(WeightMutation, IsReproducibleFromTheStream) {
  Rng g_rng(3);
  const Genome g = proto::random_genome(g_rng);
  Genome a = g;
  Genome b = g;
  Rng r1(Rng::derive(3, "w"));
  Rng r2(Rng::derive(3, "w"));
  mutate_weights(a, r1, {});
  mutate_weights(b, r2, {});
  EXPECT_EQ(a, b);
  WeightMutationSettings all;
  all.probability = 1.0;
  Genome c = g;
  Rng r3(4);
  EXPECT_EQ(mutate_weights(c, r3, all), static_cast<int>(neural_weights(g).size()));
}

TEST(TierTwoGround, ClonesShareMorphologyAndTopologyAndDifferInWeights) {
  GroundSpec spec;
  spec.population = 12;
  spec.vision = VisionList{VisionNeuron::kSva, VisionNeuron::kSvd};
  auto ground = Ground::create_from_seed(spec, walker());
  ASSERT_TRUE(ground.ok()) << ground.status().to_string();
  const std::vector<Individual> pop = ground->state().population;
  ASSERT_EQ(pop.size(), 12u);
  for (const Individual& ind : pop) {
    EXPECT_EQ(structure_digest(ind.genome), structure_digest(pop[0].genome));
    EXPECT_EQ(ind.lineage.op, Operator::kClone);
  }
  EXPECT_NE(neural_weights(pop[0].genome), neural_weights(pop[1].genome));
  EXPECT_TRUE(ground->spec().operators.weights_only);
  // Offspring of a Tier-2 ground keep the topology.
  testing::FakeEvaluator eval;
  while (!ground->finished() && ground->state().tournaments < 30) ASSERT_TRUE(ground->step(eval).ok());
  for (const Individual& ind : ground->state().population) {
    EXPECT_EQ(structure_digest(ind.genome), structure_digest(pop[0].genome));
  }
}

}  // namespace
}  // namespace mg::coordinator
