#include "proto/genome/validate.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/unit/proto/genome_test_util.h"

namespace mg::proto {
namespace {

using testing::expect_error;
using testing::neuron;
using testing::small_genome;
using Code = Status::Code;

// Every double field of small_genome(), with its path.
struct DoubleField {
  std::string path;
  std::function<double&(Genome&)> get;
};

std::vector<DoubleField> double_fields() {
  return {
      {"nodes[1].size[0]", [](Genome& g) -> double& { return g.nodes[1].size[0]; }},
      {"nodes[0].size[2]", [](Genome& g) -> double& { return g.nodes[0].size[2]; }},
      {"nodes[1].joint.limit_lo", [](Genome& g) -> double& { return g.nodes[1].joint.limit_lo; }},
      {"nodes[1].joint.limit_hi", [](Genome& g) -> double& { return g.nodes[1].joint.limit_hi; }},
      {"nodes[1].joint.strength", [](Genome& g) -> double& { return g.nodes[1].joint.strength; }},
      {"nodes[0].links[1].u", [](Genome& g) -> double& { return g.nodes[0].links[1].u; }},
      {"nodes[0].links[1].v", [](Genome& g) -> double& { return g.nodes[0].links[1].v; }},
      {"nodes[0].links[0].roll", [](Genome& g) -> double& { return g.nodes[0].links[0].roll; }},
      {"nodes[0].links[0].pitch", [](Genome& g) -> double& { return g.nodes[0].links[0].pitch; }},
      {"nodes[0].links[0].yaw", [](Genome& g) -> double& { return g.nodes[0].links[0].yaw; }},
      {"nodes[1].links[0].scale", [](Genome& g) -> double& { return g.nodes[1].links[0].scale; }},
      {"nodes[1].brain.neurons[2].bias", [](Genome& g) -> double& { return g.nodes[1].brain.neurons[2].bias; }},
      {"nodes[0].brain.neurons[2].frequency",
       [](Genome& g) -> double& { return g.nodes[0].brain.neurons[2].frequency; }},
      {"nodes[0].brain.neurons[2].phase", [](Genome& g) -> double& { return g.nodes[0].brain.neurons[2].phase; }},
      {"nodes[0].brain.neurons[2].amplitude",
       [](Genome& g) -> double& { return g.nodes[0].brain.neurons[2].amplitude; }},
      {"nodes[1].brain.links[2].weight", [](Genome& g) -> double& { return g.nodes[1].brain.links[2].weight; }},
      {"global.neurons[0].frequency", [](Genome& g) -> double& { return g.global.neurons[0].frequency; }},
      {"global.links[0].weight", [](Genome& g) -> double& { return g.global.links[0].weight; }},
  };
}

TEST(GenomeValidate, AcceptsSmallGenome) {
  const Status s = validate_genome(small_genome());
  EXPECT_TRUE(s.is_ok()) << s.to_string();
}

TEST(GenomeValidate, RejectsGenomeWithoutNodes) {
  expect_error(validate_genome(Genome{}), Code::kInvalidArgument, "nodes: a genome needs at least one node");
}

TEST(GenomeValidate, RejectsNonFiniteValueInEveryDoubleFieldWithItsPath) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity()};
  const char* shown[] = {"nan", "inf", "-inf"};
  for (const DoubleField& f : double_fields()) {
    for (int i = 0; i < 3; ++i) {
      Genome g = small_genome();
      f.get(g) = bad[i];
      expect_error(validate_genome(g), Code::kInvalidArgument,
                   f.path + ": must be finite, got " + shown[i]);
    }
  }
}

TEST(GenomeValidate, RejectsOutOfRangeValueInEveryDoubleField) {
  for (const DoubleField& f : double_fields()) {
    for (double v : {-1e6, 1e6}) {
      Genome g = small_genome();
      f.get(g) = v;
      expect_error(validate_genome(g), Code::kInvalidArgument, f.path + ": must be in [");
    }
  }
  Genome g = small_genome();
  g.nodes[0].links[0].scale = 2.5;
  expect_error(validate_genome(g), Code::kInvalidArgument, "nodes[0].links[0].scale: must be in [0.25, 2], got 2.5");
}

TEST(GenomeValidate, AcceptsRangeEndpoints) {
  Genome g = small_genome();
  g.nodes[1].size = {kMinBoxSize, kMaxBoxSize, kMinBoxSize};
  g.nodes[1].joint = Joint{Axis::kZ, -kMaxJointAngle, kMaxJointAngle, 1.0};
  g.nodes[0].links[0].scale = kMaxScale;
  g.nodes[0].links[0].u = -1.0;
  g.nodes[0].links[0].yaw = kMaxAngle;
  g.nodes[0].brain.neurons[2].frequency = kMinFrequency;
  g.nodes[0].brain.neurons[2].phase = -kMaxPhase;
  g.nodes[0].brain.neurons[2].amplitude = 0.0;
  g.nodes[1].brain.links[0].weight = -kMaxWeight;
  g.nodes[1].brain.neurons[2].bias = kMaxBias;
  const Status s = validate_genome(g);
  EXPECT_TRUE(s.is_ok()) << s.to_string();
}

TEST(GenomeValidate, RejectsEnumValuesOutsideTheEnum) {
  Genome g = small_genome();
  g.nodes[1].joint.axis = static_cast<Axis>(3);
  expect_error(validate_genome(g), Code::kInvalidArgument, "nodes[1].joint.axis: unknown axis <3>");
  g = small_genome();
  g.nodes[0].links[1].face = static_cast<Face>(6);
  expect_error(validate_genome(g), Code::kInvalidArgument, "nodes[0].links[1].face: unknown face <6>");
  g = small_genome();
  g.nodes[1].brain.neurons[2].kind = static_cast<NeuronKind>(7);
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[1].brain.neurons[2].kind: unknown neuron kind <7>");
  g = small_genome();
  g.global.links[0].source.scope = static_cast<Scope>(200);
  expect_error(validate_genome(g), Code::kInvalidArgument, "global.links[0].source.scope: unknown scope <200>");
}

TEST(GenomeValidate, RejectsRecursionLimitBelowOne) {
  Genome g = small_genome();
  g.nodes[1].recursion_limit = 0;
  expect_error(validate_genome(g), Code::kInvalidArgument, "nodes[1].recursion_limit: must be at least 1, got 0");
}

TEST(GenomeValidate, RejectsLinkChildOutsideTheGenome) {
  Genome g = small_genome();
  g.nodes[1].links[0].child = 2;
  expect_error(validate_genome(g), Code::kInvalidArgument, "nodes[1].links[0].child: no node 2 (genome has 2)");
}

TEST(GenomeValidate, RejectsNeuralLinkTargetOutsideTheSubnetwork) {
  Genome g = small_genome();
  g.nodes[0].brain.links[0].target = 3;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[0].brain.links[0].target: no neuron 3 in nodes[0] (has 3)");
  g = small_genome();
  g.global.links[0].target = 1;
  expect_error(validate_genome(g), Code::kInvalidArgument, "global.links[0].target: no neuron 1 in global (has 1)");
}

TEST(GenomeValidate, RejectsLocalSourcePastOwnNeurons) {
  Genome g = small_genome();
  g.nodes[1].brain.links[2].source.neuron = 3;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[1].brain.links[2].source.neuron: no neuron 3 in nodes[1] (has 3)");
}

TEST(GenomeValidate, ParentSourceIsBoundedByTheBudgetOnly) {
  Genome g = small_genome();
  g.nodes[1].brain.links[0].source.neuron = 9;  // past the root's 3 neurons: inert, but legal
  EXPECT_TRUE(validate_genome(g).is_ok());
  g.nodes[1].brain.links[0].source.neuron = 10;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[1].brain.links[0].source.neuron: no parent can have neuron 10 (budget "
               "max_neurons_per_node 10)");
}

TEST(GenomeValidate, RejectsChildSourceWithBadLinkOrNeuron) {
  Genome g = small_genome();
  g.nodes[0].brain.links[1].source.index = 2;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[0].brain.links[1].source.index: no link 2 in nodes[0] (has 2)");
  g = small_genome();
  g.nodes[0].brain.links[1].source.neuron = 3;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[0].brain.links[1].source.neuron: no neuron 3 in nodes[1] (has 3)");
}

TEST(GenomeValidate, ReportsTheChildNodeOfAChildSource) {
  // The example from validate.h: a root whose link 1 grows nodes[2] (5 neurons).
  Genome g = small_genome();
  Node third = g.nodes[1];
  third.links.clear();
  third.recursion_limit = 1;
  third.brain.neurons.push_back(neuron(NeuronKind::kComputational));
  third.brain.neurons.push_back(neuron(NeuronKind::kComputational));
  g.nodes.push_back(third);
  g.nodes[0].links[1].child = 2;
  g.nodes[0].brain.links.push_back(g.nodes[0].brain.links[0]);
  g.nodes[0].brain.links.push_back(g.nodes[0].brain.links[0]);
  g.nodes[0].brain.links.push_back(NeuralLink{NeuronRef{Scope::kChild, 1, 4}, 1, 1.0});
  EXPECT_TRUE(validate_genome(g).is_ok()) << validate_genome(g).to_string();
  g.nodes[0].brain.links[4].source.neuron = 9;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[0].brain.links[4].source.neuron: no neuron 9 in nodes[2] (has 5)");
}

TEST(GenomeValidate, RejectsGlobalSourcePastGlobalNeurons) {
  Genome g = small_genome();
  g.nodes[1].brain.links[1].source.neuron = 1;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[1].brain.links[1].source.neuron: no neuron 1 in global (has 1)");
}

TEST(GenomeValidate, RejectsNodeSourceWithBadNodeOrNeuron) {
  Genome g = small_genome();
  g.global.links[0].source.index = 2;
  expect_error(validate_genome(g), Code::kInvalidArgument, "global.links[0].source.index: no node 2 (genome has 2)");
  g = small_genome();
  g.global.links[0].source.neuron = 3;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "global.links[0].source.neuron: no neuron 3 in nodes[1] (has 3)");
}

TEST(GenomeValidate, RejectsNodeScopeInAPartSubnetwork) {
  Genome g = small_genome();
  g.nodes[0].brain.links[0].source = NeuronRef{Scope::kNode, 1, 0};
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[0].brain.links[0].source.scope: scope node is allowed only in the global subnetwork");
}

TEST(GenomeValidate, RejectsPartScopesInTheGlobalSubnetwork) {
  for (Scope scope : {Scope::kLocal, Scope::kParent, Scope::kChild}) {
    Genome g = small_genome();
    g.global.links[0].source = NeuronRef{scope, 0, 0};
    expect_error(validate_genome(g), Code::kInvalidArgument, "global.links[0].source.scope: scope ");
  }
  Genome g = small_genome();
  g.global.links[0].source = NeuronRef{Scope::kGlobal, 0, 0};
  EXPECT_TRUE(validate_genome(g).is_ok());
}

TEST(GenomeValidate, RejectsIndexWhereTheScopeHasNone) {
  Genome g = small_genome();
  g.nodes[1].brain.links[2].source.index = 1;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[1].brain.links[2].source.index: must be 0 for scope local, got 1");
}

TEST(GenomeValidate, RequiresExactlyOneJointSensorAndOneEffectorPerNode) {
  Genome g = small_genome();
  g.nodes[1].brain.neurons[0].kind = NeuronKind::kComputational;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[1].brain.neurons: needs exactly one joint_sensor, has 0");
  g = small_genome();
  g.nodes[1].brain.neurons[2].kind = NeuronKind::kJointSensor;
  g.nodes[1].brain.links.resize(1);
  g.nodes[1].brain.links[0].target = 1;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[1].brain.neurons: needs exactly one joint_sensor, has 2");
  g = small_genome();
  g.nodes[0].brain.neurons[1].kind = NeuronKind::kComputational;
  expect_error(validate_genome(g), Code::kInvalidArgument, "nodes[0].brain.neurons: needs exactly one effector, has 0");
  g = small_genome();
  g.nodes[0].brain.neurons[2].kind = NeuronKind::kEffector;
  expect_error(validate_genome(g), Code::kInvalidArgument, "nodes[0].brain.neurons: needs exactly one effector, has 2");
}

TEST(GenomeValidate, AcceptsOneOfEachVisionNeuronInTheRoot) {
  Genome g = small_genome();
  for (NeuronKind k : {NeuronKind::kVisionAlpha, NeuronKind::kVisionSignedDistance, NeuronKind::kVisionBeta}) {
    g.nodes[0].brain.neurons.push_back(neuron(k));
    g.nodes[0].brain.links.push_back(
        NeuralLink{NeuronRef{Scope::kLocal, 0, static_cast<std::uint16_t>(g.nodes[0].brain.neurons.size() - 1)}, 1, 1.0});
  }
  const Status s = validate_genome(g);
  EXPECT_TRUE(s.is_ok()) << s.to_string();
}

TEST(GenomeValidate, RejectsVisionNeuronsOutsideTheRootAndDuplicates) {
  Genome g = small_genome();
  g.nodes[1].brain.neurons.push_back(neuron(NeuronKind::kVisionAlpha));
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[1].brain.neurons[3].kind: vision neuron sva is allowed only in the root node (nodes[0])");
  g = small_genome();
  g.nodes[0].brain.neurons.push_back(neuron(NeuronKind::kVisionBeta));
  g.nodes[0].brain.neurons.push_back(neuron(NeuronKind::kVisionBeta));
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[0].brain.neurons[4].kind: second svaz neuron (first is neurons[3])");
}

TEST(GenomeValidate, RejectsGlobalNeuronsOtherThanComputationalAndOscillator) {
  for (NeuronKind k : {NeuronKind::kJointSensor, NeuronKind::kEffector, NeuronKind::kVisionSignedDistance}) {
    Genome g = small_genome();
    g.global.neurons.push_back(neuron(k));
    expect_error(validate_genome(g), Code::kInvalidArgument,
                 "global.neurons[1].kind: the global subnetwork holds only computational and oscillator neurons");
  }
  Genome g = small_genome();
  g.global.neurons.push_back(neuron(NeuronKind::kComputational));
  EXPECT_TRUE(validate_genome(g).is_ok());
}

TEST(GenomeValidate, RejectsSensorsAsLinkTargets) {
  Genome g = small_genome();
  g.nodes[1].brain.links[1].target = 0;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[1].brain.links[1].target: neuron 0 is a joint_sensor sensor; sensors cannot be link targets");
  g = small_genome();
  g.nodes[0].brain.neurons.push_back(neuron(NeuronKind::kVisionSignedDistance));
  g.nodes[0].brain.links[0].target = 3;
  expect_error(validate_genome(g), Code::kInvalidArgument,
               "nodes[0].brain.links[0].target: neuron 3 is a svd sensor");
}

// --- budgets ---------------------------------------------------------------------

TEST(GenomeValidate, RejectsTooManyNodesAsOverBudget) {
  Genome g = small_genome();
  GenomeBudget b;
  b.max_nodes = 1;
  expect_error(validate_genome(g, b), Code::kOverBudget, "nodes: 2 nodes, more than 1 (budget max_nodes)");
}

TEST(GenomeValidate, RejectsOverBudgetCountsPerNodeAndSubnetwork) {
  const Genome g = small_genome();
  GenomeBudget b;
  b.max_links_per_node = 1;
  expect_error(validate_genome(g, b), Code::kOverBudget,
               "nodes[0].links: 2 links, more than 1 (budget max_links_per_node)");
  b = GenomeBudget{};
  b.max_neurons_per_node = 2;
  expect_error(validate_genome(g, b), Code::kOverBudget,
               "nodes[0].brain.neurons: 3 neurons, more than 2 (budget max_neurons_per_node)");
  b = GenomeBudget{};
  b.max_global_neurons = 0;
  expect_error(validate_genome(g, b), Code::kOverBudget,
               "global.neurons: 1 neurons, more than 0 (budget max_global_neurons)");
  b = GenomeBudget{};
  b.max_links_per_subnetwork = 2;
  expect_error(validate_genome(g, b), Code::kOverBudget,
               "nodes[1].brain.links: 3 links, more than 2 (budget max_links_per_subnetwork)");
  b = GenomeBudget{};
  b.max_recursion = 1;
  expect_error(validate_genome(g, b), Code::kOverBudget,
               "nodes[1].recursion_limit: 2, more than 1 (budget max_recursion)");
}

TEST(GenomeValidate, RejectsTooManyPartsAfterUnrolling) {
  Genome g = small_genome();  // 1 root + 2 limbs x 2 segments = 5 parts
  GenomeBudget b;
  b.max_parts = 5;
  EXPECT_TRUE(validate_genome(g, b).is_ok());
  b.max_parts = 4;
  expect_error(validate_genome(g, b), Code::kOverBudget, "genome: unrolls to more than 4 parts (budget max_parts)");
  // A node graph that would unroll to 1 + 3 + 9 + 27 + 81 parts.
  Genome bushy = small_genome();
  bushy.nodes[1].recursion_limit = 4;
  bushy.nodes[1].links = {bushy.nodes[1].links[0], bushy.nodes[1].links[0], bushy.nodes[1].links[0]};
  expect_error(validate_genome(bushy), Code::kOverBudget,
               "genome: unrolls to more than 32 parts (budget max_parts)");
}

TEST(GenomeValidate, RejectsTooManyNeuronsAfterUnrolling) {
  const Genome g = small_genome();  // 3 + 4 parts x 3 + 1 global = 16 neurons
  GenomeBudget b;
  b.max_total_neurons = 16;
  EXPECT_TRUE(validate_genome(g, b).is_ok());
  b.max_total_neurons = 15;
  expect_error(validate_genome(g, b), Code::kOverBudget,
               "genome: unrolls to 16 neurons, more than 15 (budget max_total_neurons)");
}

TEST(GenomeValidate, ReportsStructureBeforeValues) {
  Genome g = small_genome();
  g.nodes[0].size[0] = std::numeric_limits<double>::quiet_NaN();
  GenomeBudget b;
  b.max_nodes = 1;
  EXPECT_EQ(validate_genome(g, b).code(), Code::kOverBudget);
  EXPECT_EQ(validate_genome(g).code(), Code::kInvalidArgument);
}

}  // namespace
}  // namespace mg::proto
