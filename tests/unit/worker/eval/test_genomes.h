// Hand-built genomes for the evaluator's tests. Each states the body it
// grows; all pass validate_genome with the default budget.
#pragma once

#include <array>
#include <cstdint>

#include "proto/genome/genome.h"

namespace mg::worker::testing {

using proto::NeuronKind;
using proto::Scope;

inline proto::NeuralLink link_from(Scope scope, int neuron, int target, double weight, int index = 0) {
  return {{scope, static_cast<std::uint16_t>(index), static_cast<std::uint16_t>(neuron)},
          static_cast<std::uint16_t>(target), weight};
}

// Neuron 0 the joint sensor, 1 the effector (tanh(bias) with no inputs).
inline proto::Subnetwork sensor_and_effector(double effector_bias = 0.0) {
  proto::Subnetwork net;
  net.neurons.push_back({NeuronKind::kJointSensor});
  proto::Neuron e{NeuronKind::kEffector};
  e.bias = effector_bias;
  net.neurons.push_back(e);
  return net;
}

// sensor_and_effector plus neuron 2, an oscillator driving the effector.
inline proto::Subnetwork oscillator_driven(double frequency, double phase, double weight = 3.0) {
  proto::Subnetwork net = sensor_and_effector();
  proto::Neuron o{NeuronKind::kOscillator};
  o.frequency = frequency;
  o.phase = phase;
  net.neurons.push_back(o);
  net.links.push_back(link_from(Scope::kLocal, 2, 1, weight));
  return net;
}

inline proto::Node box_node(std::array<double, 3> size, proto::Subnetwork brain) {
  proto::Node n;
  n.size = size;
  n.brain = std::move(brain);
  return n;
}

inline proto::Link attach(int child, proto::Face face, double u = 0.0, double v = 0.0) {
  proto::Link l;
  l.child = static_cast<std::uint16_t>(child);
  l.face = face;
  l.u = u;
  l.v = v;
  return l;
}

// A flat body with four oscillator-driven legs (two mirrored pairs on +-y):
// 5 parts; every effector depends only on its oscillator.
inline proto::Genome walker() {
  proto::Genome g;
  g.nodes.push_back(box_node({0.4, 0.25, 0.12}, sensor_and_effector()));
  proto::Node front = box_node({0.1, 0.1, 0.3}, oscillator_driven(1.0, 0.0));
  front.joint.axis = proto::Axis::kX;
  front.joint.strength = 1.0;
  proto::Node back = box_node({0.1, 0.1, 0.3}, oscillator_driven(1.0, 1.5));
  back.joint = front.joint;
  g.nodes.push_back(front);
  g.nodes.push_back(back);
  for (int side = 0; side < 2; ++side) {
    for (int node = 1; node <= 2; ++node) {
      proto::Link l = attach(node, proto::Face::kPosY, 0.0, node == 1 ? 0.7 : -0.7);
      l.pitch = -0.6;
      l.reflect = side == 1;
      g.nodes[0].links.push_back(l);
    }
  }
  return g;
}

// A tall, top-heavy, asymmetric tower: a heavy block (the root, 90 kg) on
// a column of two segments (1.2 m) standing off-centre under it. Every
// effector is fixed at 0, so the motors only hold (strong enough to keep
// the column straight); the tower topples while settling.
inline proto::Genome falling_tower() {
  proto::Genome g;
  g.nodes.push_back(box_node({0.6, 0.5, 0.3}, sensor_and_effector()));
  proto::Node segment = box_node({0.25, 0.25, 0.6}, sensor_and_effector());
  segment.recursion_limit = 2;
  segment.joint.strength = 1.0;
  segment.links.push_back(attach(1, proto::Face::kPosZ));
  g.nodes.push_back(segment);
  g.nodes[0].links.push_back(attach(1, proto::Face::kNegZ, 0.4, 0.8));
  return g;
}

// walker() with the three vision neurons in the root (neurons 2-4: sva,
// svd, svaz) feeding the root's legs' effectors through their parent
// links, and a global neuron reading them.
inline proto::Genome vision_walker() {
  proto::Genome g = walker();
  proto::Subnetwork& root = g.nodes[0].brain;
  root.neurons.push_back({NeuronKind::kVisionAlpha});
  root.neurons.push_back({NeuronKind::kVisionSignedDistance});
  root.neurons.push_back({NeuronKind::kVisionBeta});
  for (int node = 1; node <= 2; ++node) {
    proto::Subnetwork& leg = g.nodes[static_cast<std::size_t>(node)].brain;
    leg.links.push_back(link_from(Scope::kParent, 2, 1, 2.0));
    leg.links.push_back(link_from(Scope::kParent, 3, 1, -2.0));
    leg.links.push_back(link_from(Scope::kParent, 4, 1, 1.0));
  }
  return g;
}

}  // namespace mg::worker::testing
