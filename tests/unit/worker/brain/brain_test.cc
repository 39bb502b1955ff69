// compile_brain() and Brain: synchronous propagation, neuron functions,
// input resolution over the unrolled body.
#include "worker/brain/brain.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "proto/genome/unroll.h"
#include "proto/rng.h"

namespace mg::worker {
namespace {

using proto::NeuronKind;
using proto::Scope;

proto::Neuron neuron(NeuronKind kind, double bias = 0.0) {
  proto::Neuron n;
  n.kind = kind;
  n.bias = bias;
  return n;
}

proto::Neuron oscillator(double amplitude, double frequency, double phase) {
  proto::Neuron n;
  n.kind = NeuronKind::kOscillator;
  n.amplitude = amplitude;
  n.frequency = frequency;
  n.phase = phase;
  return n;
}

// A node whose subnetwork is [joint sensor, effector] plus `extra`.
proto::Node node_with(std::vector<proto::Neuron> extra = {}, int recursion_limit = 1) {
  proto::Node n;
  n.recursion_limit = recursion_limit;
  n.brain.neurons = {neuron(NeuronKind::kJointSensor), neuron(NeuronKind::kEffector)};
  for (const auto& e : extra) n.brain.neurons.push_back(e);
  return n;
}

void connect(proto::Subnetwork& net, int target, Scope scope, int neuron_index, double weight,
             int index = 0) {
  proto::NeuralLink l;
  l.source.scope = scope;
  l.source.index = static_cast<std::uint16_t>(index);
  l.source.neuron = static_cast<std::uint16_t>(neuron_index);
  l.target = static_cast<std::uint16_t>(target);
  l.weight = weight;
  net.links.push_back(l);
}

void add_body_link(proto::Genome& g, int from, int to) {
  proto::Link l;
  l.child = static_cast<std::uint16_t>(to);
  g.nodes[static_cast<std::size_t>(from)].links.push_back(l);
}

// Compiles over the unrolled genome; keeps everything alive together.
struct Compiled {
  explicit Compiled(const proto::Genome& g) : genome(g) {
    auto r = proto::unroll(genome, 64);
    EXPECT_TRUE(r.ok());
    parts = r.value();
    model = compile_brain(genome, parts);
  }
  proto::Genome genome;
  std::vector<proto::UnrolledPart> parts;
  BrainModel model;
};

SensorFrame frame_of(const std::vector<double>& angles) {
  SensorFrame f;
  f.joint_angles = angles;
  return f;
}

TEST(Brain, PropagationTakesOneStepPerSynapse) {
  // sensor(0) -> c2 -> c3 -> effector(1), every weight 1, biases 0.
  proto::Genome g;
  g.nodes.push_back(node_with({neuron(NeuronKind::kComputational), neuron(NeuronKind::kComputational)}));
  auto& net = g.nodes[0].brain;
  connect(net, 2, Scope::kLocal, 0, 1.0);
  connect(net, 3, Scope::kLocal, 2, 1.0);
  connect(net, 1, Scope::kLocal, 3, 1.0);
  Compiled c(g);
  Brain b(c.model);
  const std::vector<double> angles = {0.5};

  b.step(frame_of(angles), 0.01);  // sensor reads 0.5; the rest read zeros
  EXPECT_EQ(b.output(0), 0.5);
  EXPECT_EQ(b.output(2), 0.0);
  EXPECT_EQ(b.output(3), 0.0);
  EXPECT_EQ(b.effector(0), 0.0);

  b.step(frame_of(angles), 0.01);  // c2 = tanh(0.5)
  EXPECT_DOUBLE_EQ(b.output(2), std::tanh(0.5));
  EXPECT_EQ(b.output(3), 0.0);
  EXPECT_EQ(b.effector(0), 0.0);

  b.step(frame_of(angles), 0.01);  // c3 = tanh(tanh(0.5))
  EXPECT_DOUBLE_EQ(b.output(3), std::tanh(std::tanh(0.5)));
  EXPECT_EQ(b.effector(0), 0.0);

  b.step(frame_of(angles), 0.01);  // effector = tanh(tanh(tanh(0.5)))
  EXPECT_DOUBLE_EQ(b.effector(0), std::tanh(std::tanh(std::tanh(0.5))));
  EXPECT_DOUBLE_EQ(b.time(), 0.04);
}

TEST(Brain, ComputationalAddsBiasAndWeightsInputs) {
  // c2 = tanh(0.8 * sensor - 1.5 * c3 + 0.25), c3 = tanh(-0.7) (bias only).
  proto::Genome g;
  g.nodes.push_back(node_with({neuron(NeuronKind::kComputational, 0.25),
                               neuron(NeuronKind::kComputational, -0.7)}));
  connect(g.nodes[0].brain, 2, Scope::kLocal, 0, 0.8);
  connect(g.nodes[0].brain, 2, Scope::kLocal, 3, -1.5);
  Compiled c(g);
  Brain b(c.model);
  const std::vector<double> angles = {0.4};
  b.step(frame_of(angles), 0.01);
  EXPECT_DOUBLE_EQ(b.output(2), std::tanh(0.25));
  EXPECT_DOUBLE_EQ(b.output(3), std::tanh(-0.7));
  b.step(frame_of(angles), 0.01);
  EXPECT_DOUBLE_EQ(b.output(2), std::tanh(0.8 * 0.4 - 1.5 * std::tanh(-0.7) + 0.25));
}

TEST(Brain, OscillatorStartsAtAmplitudeTimesSinPhaseAndFollowsFormula) {
  // Global: oscillator 0 (A 0.7, f 2 Hz, phase 0.3) modulated by computational
  // neuron 1 (bias 0.4, no inputs) with weight 1.2.
  proto::Genome g;
  g.nodes.push_back(node_with());
  g.global.neurons = {oscillator(0.7, 2.0, 0.3), neuron(NeuronKind::kComputational, 0.4)};
  connect(g.global, 0, Scope::kGlobal, 1, 1.2);
  Compiled c(g);
  const int osc = 2;  // after the root's two neurons
  Brain b(c.model);
  const std::vector<double> angles = {0.0};
  const double dt = 0.01;

  b.step(frame_of(angles), dt);  // t = 0, input still 0
  EXPECT_DOUBLE_EQ(b.output(osc), 0.7 * std::sin(0.3));
  b.step(frame_of(angles), dt);  // t = dt, input = tanh(0.4)
  const double mod = std::numbers::pi * std::tanh(1.2 * std::tanh(0.4));
  EXPECT_DOUBLE_EQ(b.output(osc), 0.7 * std::sin(2.0 * std::numbers::pi * 2.0 * dt + 0.3 + mod));
  for (int i = 0; i < 10; ++i) b.step(frame_of(angles), dt);
  // 12 steps taken; the last computed at t = 11 dt.
  const double t = b.time() - dt;
  EXPECT_NEAR(b.output(osc), 0.7 * std::sin(2.0 * std::numbers::pi * 2.0 * t + 0.3 + mod), 1e-12);

  b.reset();
  EXPECT_EQ(b.time(), 0.0);
  EXPECT_EQ(b.output(osc), 0.0);
  b.step(frame_of(angles), dt);
  EXPECT_DOUBLE_EQ(b.output(osc), 0.7 * std::sin(0.3));
}

TEST(Brain, UnmodulatedOscillatorIsAPureSine) {
  proto::Genome g;
  g.nodes.push_back(node_with({oscillator(1.0, 0.5, -1.0)}));
  Compiled c(g);
  Brain b(c.model);
  const std::vector<double> angles = {0.0};
  for (int i = 0; i < 50; ++i) {
    const double t = b.time();
    b.step(frame_of(angles), 0.02);
    ASSERT_NEAR(b.output(2), std::sin(2.0 * std::numbers::pi * 0.5 * t - 1.0), 1e-12) << "step " << i;
  }
}

TEST(Brain, OutputsStayInUnitRangeWithExtremeWeights) {
  // Dense network at the weight and bias limits, fed out-of-range and NaN readings.
  proto::Genome g;
  g.nodes.push_back(node_with({neuron(NeuronKind::kComputational, 5.0),
                               neuron(NeuronKind::kComputational, -5.0), oscillator(1.0, 5.0, 3.0),
                               neuron(NeuronKind::kVisionAlpha),
                               neuron(NeuronKind::kVisionSignedDistance),
                               neuron(NeuronKind::kVisionBeta)},
                              3));
  add_body_link(g, 0, 0);
  Rng rng(42);
  auto& net = g.nodes[0].brain;
  for (int target : {1, 2, 3, 4}) {
    for (int source = 0; source < 8; ++source) {
      connect(net, target, source % 2 ? Scope::kLocal : Scope::kParent, source,
              rng.bernoulli(0.5) ? 5.0 : -5.0);
    }
  }
  connect(net, 2, Scope::kChild, 1, 5.0, 0);
  Compiled c(g);
  Brain b(c.model);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> angles = {7.0, -3.0, nan};
  SensorFrame f = frame_of(angles);
  f.sva = 4.0;
  f.svd = -9.0;
  f.svaz = nan;
  for (int i = 0; i < 500; ++i) {
    b.step(f, 0.01);
    for (double out : b.outputs()) {
      ASSERT_GE(out, -1.0);
      ASSERT_LE(out, 1.0);
    }
  }
  EXPECT_EQ(b.output(0), 1.0);   // 7 clamped
  EXPECT_EQ(b.output(8), -1.0);  // part 1's sensor, -3 clamped
  EXPECT_EQ(b.output(16), 0.0);  // part 2's sensor, NaN reads 0
  EXPECT_EQ(b.output(5), 1.0);   // sva 4 clamped
  EXPECT_EQ(b.output(6), -1.0);  // svd -9 clamped
  EXPECT_EQ(b.output(7), 0.0);   // svaz NaN
}

TEST(Brain, VisionNeuronsReadTheFrame) {
  proto::Genome g;
  g.nodes.push_back(node_with({neuron(NeuronKind::kVisionBeta), neuron(NeuronKind::kVisionAlpha),
                               neuron(NeuronKind::kVisionSignedDistance)}));
  Compiled c(g);
  Brain b(c.model);
  std::vector<double> angles = {0.0};
  SensorFrame f = frame_of(angles);
  f.sva = 0.25;
  f.svd = -0.5;
  f.svaz = 0.75;
  b.step(f, 0.01);
  EXPECT_EQ(b.output(2), 0.75);
  EXPECT_EQ(b.output(3), 0.25);
  EXPECT_EQ(b.output(4), -0.5);
}

TEST(Brain, DanglingInputsAreDropped) {
  // root (limit 2, no self-loop, so its terminal-only link to node 1 grows
  // nothing) -> node 2 through link 1.
  proto::Genome g;
  g.nodes.push_back(node_with({neuron(NeuronKind::kComputational)}, 2));
  g.nodes.push_back(node_with());
  g.nodes.push_back(node_with());
  add_body_link(g, 0, 1);
  g.nodes[0].links[0].terminal_only = true;
  add_body_link(g, 0, 2);
  auto& root = g.nodes[0].brain;
  connect(root, 2, Scope::kParent, 0, 1.0);    // the root has no parent
  connect(root, 2, Scope::kChild, 0, 1.0, 0);  // link 0 grew no part
  connect(root, 2, Scope::kChild, 5, 1.0, 1);  // node 2 has 2 neurons, not 6
  connect(root, 2, Scope::kChild, 0, 0.5, 1);  // kept: node 2's sensor
  connect(root, 2, Scope::kChild, 0, 1.0, 4);  // no link 4
  connect(root, 2, Scope::kGlobal, 0, 1.0);    // no global neurons
  auto& leaf = g.nodes[2].brain;
  connect(leaf, 1, Scope::kParent, 9, 1.0);  // parent has 3 neurons
  connect(leaf, 1, Scope::kParent, 2, 2.0);  // kept: root's c2
  connect(leaf, 1, Scope::kChild, 0, 1.0, 0);  // leaf has no links
  Compiled c(g);
  ASSERT_EQ(c.parts.size(), 2u);
  const BrainModel& m = c.model;
  ASSERT_EQ(m.neurons.size(), 5u);  // root: 3, node-2 part: 2
  const NeuronModel& c2 = m.neurons[2];
  ASSERT_EQ(c2.input_end - c2.input_begin, 1u);
  EXPECT_EQ(m.inputs[c2.input_begin].source, 3u);  // part 1's sensor
  EXPECT_EQ(m.inputs[c2.input_begin].weight, 0.5);
  const NeuronModel& leaf_effector = m.neurons[4];
  ASSERT_EQ(leaf_effector.input_end - leaf_effector.input_begin, 1u);
  EXPECT_EQ(m.inputs[leaf_effector.input_begin].source, 2u);
  EXPECT_EQ(m.inputs[leaf_effector.input_begin].weight, 2.0);
  EXPECT_EQ(m.inputs.size(), 2u);
}

TEST(Brain, ParentAndChildInputsReachTheNeighbourPart) {
  // root -> child; child's effector <- root's sensor; root's effector <- child's sensor.
  proto::Genome g;
  g.nodes.push_back(node_with());
  g.nodes.push_back(node_with());
  add_body_link(g, 0, 1);
  connect(g.nodes[0].brain, 1, Scope::kChild, 0, 1.0, 0);
  connect(g.nodes[1].brain, 1, Scope::kParent, 0, -1.0);
  Compiled c(g);
  Brain b(c.model);
  const std::vector<double> angles = {0.3, -0.6};
  b.step(frame_of(angles), 0.01);
  b.step(frame_of(angles), 0.01);
  EXPECT_DOUBLE_EQ(b.effector(0), std::tanh(-0.6));
  EXPECT_DOUBLE_EQ(b.effector(1), std::tanh(-0.3));
}

TEST(Brain, NodeInputAveragesOverEveryPartOfTheNode) {
  // root -> node 1 three times; global neuron 0 <- kNode(1) sensor, weight 0.9;
  // global neuron 1 <- kNode(2) (node 2 grows no part): dropped.
  proto::Genome g;
  g.nodes.push_back(node_with());
  g.nodes.push_back(node_with());
  g.nodes.push_back(node_with());
  for (int i = 0; i < 3; ++i) add_body_link(g, 0, 1);
  g.global.neurons = {neuron(NeuronKind::kComputational), neuron(NeuronKind::kComputational)};
  connect(g.global, 0, Scope::kNode, 0, 0.9, 1);
  connect(g.global, 1, Scope::kNode, 0, 0.9, 2);
  Compiled c(g);
  const BrainModel& m = c.model;
  ASSERT_EQ(m.neurons.size(), 10u);  // 4 parts x 2, then 2 global
  const NeuronModel& avg = m.neurons[8];
  EXPECT_EQ(avg.part, -1);
  ASSERT_EQ(avg.input_end - avg.input_begin, 3u);
  for (std::uint32_t k = avg.input_begin; k < avg.input_end; ++k) {
    EXPECT_DOUBLE_EQ(m.inputs[k].weight, 0.3);
  }
  EXPECT_EQ(m.neurons[9].input_end, m.neurons[9].input_begin);

  Brain b(m);
  const std::vector<double> angles = {0.0, 0.2, 0.4, 0.6};
  b.step(frame_of(angles), 0.01);
  b.step(frame_of(angles), 0.01);
  // tanh(0.9 * mean(0.2, 0.4, 0.6)) = tanh(0.36)
  EXPECT_NEAR(b.output(8), std::tanh(0.36), 1e-15);
}

TEST(Brain, EachPartHasItsOwnCopyOfTheNodeNetwork) {
  // Root self-loop, limit 3: three parts; effector <- own sensor (weight 1).
  proto::Genome g;
  g.nodes.push_back(node_with({}, 3));
  add_body_link(g, 0, 0);
  connect(g.nodes[0].brain, 1, Scope::kLocal, 0, 1.0);
  Compiled c(g);
  ASSERT_EQ(c.model.neurons.size(), 6u);
  EXPECT_EQ(c.model.part_sensor, (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(c.model.part_effector, (std::vector<int>{1, 3, 5}));
  for (int p = 0; p < 3; ++p) {
    EXPECT_EQ(c.model.neurons[static_cast<std::size_t>(2 * p)].part, p);
  }
  Brain b(c.model);
  const std::vector<double> angles = {0.1, 0.2, 0.3};
  b.step(frame_of(angles), 0.01);
  b.step(frame_of(angles), 0.01);
  EXPECT_DOUBLE_EQ(b.effector(0), std::tanh(0.1));
  EXPECT_DOUBLE_EQ(b.effector(1), std::tanh(0.2));
  EXPECT_DOUBLE_EQ(b.effector(2), std::tanh(0.3));
}

TEST(Brain, EffectorMapsToThePartsEffectorNeuronWhereverItSits) {
  // Neuron order [computational (bias 0.6), effector (bias -0.2), sensor].
  proto::Genome g;
  proto::Node n;
  n.brain.neurons = {neuron(NeuronKind::kComputational, 0.6), neuron(NeuronKind::kEffector, -0.2),
                     neuron(NeuronKind::kJointSensor)};
  g.nodes.push_back(n);
  proto::Node child = node_with();
  g.nodes.push_back(child);
  add_body_link(g, 0, 1);
  Compiled c(g);
  EXPECT_EQ(c.model.part_effector, (std::vector<int>{1, 4}));
  EXPECT_EQ(c.model.part_sensor, (std::vector<int>{2, 3}));
  Brain b(c.model);
  const std::vector<double> angles = {0.0, 0.0};
  b.step(frame_of(angles), 0.01);
  EXPECT_DOUBLE_EQ(b.effector(0), std::tanh(-0.2));
  EXPECT_EQ(b.effector(0), b.output(1));
  EXPECT_EQ(b.effector(1), 0.0);
}

TEST(Brain, PartsReadGlobalNeurons) {
  proto::Genome g;
  g.nodes.push_back(node_with());
  g.global.neurons = {neuron(NeuronKind::kComputational, 0.5)};
  connect(g.nodes[0].brain, 1, Scope::kGlobal, 0, 2.0);
  Compiled c(g);
  ASSERT_EQ(c.model.neurons.size(), 3u);
  EXPECT_EQ(c.model.neurons[2].part, -1);
  Brain b(c.model);
  const std::vector<double> angles = {0.0};
  b.step(frame_of(angles), 0.01);
  b.step(frame_of(angles), 0.01);
  EXPECT_DOUBLE_EQ(b.effector(0), std::tanh(2.0 * std::tanh(0.5)));
}

TEST(Brain, SameInputsGiveBitIdenticalOutputs) {
  proto::Genome g;
  g.nodes.push_back(node_with({oscillator(0.9, 1.3, 0.2), neuron(NeuronKind::kComputational, 0.1)}, 2));
  add_body_link(g, 0, 0);
  connect(g.nodes[0].brain, 3, Scope::kLocal, 2, 1.7);
  connect(g.nodes[0].brain, 2, Scope::kParent, 3, -2.1);
  connect(g.nodes[0].brain, 1, Scope::kLocal, 3, 3.0);
  Compiled c(g);
  Brain a(c.model), b(c.model);
  std::vector<double> angles = {0.0, 0.0};
  for (int i = 0; i < 200; ++i) {
    angles[1] = a.effector(0);
    a.step(frame_of(angles), 0.01);
    b.step(frame_of(angles), 0.01);
  }
  for (std::size_t i = 0; i < c.model.neurons.size(); ++i) {
    EXPECT_EQ(a.output(static_cast<int>(i)), b.output(static_cast<int>(i)));
  }
}

}  // namespace
}  // namespace mg::worker
