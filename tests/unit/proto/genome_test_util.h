// Shared fixtures for the genome tests.
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "proto/genome/genome.h"
#include "proto/status.h"

namespace mg::proto::testing {

inline Neuron neuron(NeuronKind kind) {
  Neuron n;
  n.kind = kind;
  return n;
}

// A small valid genome: a root with three neurons (sensor, effector,
// oscillator) and two links to a limb node, which has a self-loop and
// neurons (sensor, effector, computational); one global oscillator. Every
// scope is used once.
inline Genome small_genome() {
  Genome g;
  Node root;
  root.size = {0.4, 0.3, 0.2};
  root.links.push_back(Link{.child = 1, .face = Face::kPosY, .u = 0.5});
  Link twin = root.links[0];
  twin.reflect = true;
  root.links.push_back(twin);
  root.brain.neurons = {neuron(NeuronKind::kJointSensor), neuron(NeuronKind::kEffector),
                        neuron(NeuronKind::kOscillator)};
  root.brain.links = {
      NeuralLink{NeuronRef{Scope::kLocal, 0, 2}, 1, 1.5},
      NeuralLink{NeuronRef{Scope::kChild, 1, 0}, 1, -0.5},
  };
  Node limb;
  limb.size = {0.1, 0.1, 0.5};
  limb.joint = Joint{Axis::kY, -0.8, 0.9, 0.7};
  limb.recursion_limit = 2;
  limb.links.push_back(Link{.child = 1, .face = Face::kPosZ, .scale = 0.8});
  limb.brain.neurons = {neuron(NeuronKind::kJointSensor), neuron(NeuronKind::kEffector),
                        neuron(NeuronKind::kComputational)};
  limb.brain.links = {
      NeuralLink{NeuronRef{Scope::kParent, 0, 2}, 2, 1.0},
      NeuralLink{NeuronRef{Scope::kGlobal, 0, 0}, 1, 2.0},
      NeuralLink{NeuronRef{Scope::kLocal, 0, 2}, 1, 0.5},
  };
  g.nodes = {root, limb};
  g.global.neurons = {neuron(NeuronKind::kOscillator)};
  g.global.links = {NeuralLink{NeuronRef{Scope::kNode, 1, 0}, 0, 0.25}};
  return g;
}

// Expects `status` to have `code` and a message starting with `prefix`.
inline void expect_error(const Status& status, Status::Code code, const std::string& prefix) {
  EXPECT_EQ(status.code(), code) << status.to_string();
  EXPECT_EQ(status.message().substr(0, prefix.size()), prefix) << status.to_string();
}

}  // namespace mg::proto::testing
