#include "worker/brain/brain.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "proto/assert.h"

namespace mg::worker {
namespace {

using proto::NeuronKind;
using proto::Scope;

constexpr int kNoNeuron = -1;

// Where each part's neurons start, and which part grows through each link.
struct BodyIndex {
  std::vector<int> neuron_base;        // per part
  int global_base = 0;                 // first global neuron
  std::vector<int> link_base;          // per part: offset into child_through
  std::vector<int> child_through;      // part grown through (part, link), or -1
  std::vector<std::vector<int>> node_parts;  // per node: parts grown from it, in part order
};

BodyIndex index_body(const proto::Genome& genome, const std::vector<proto::UnrolledPart>& parts) {
  BodyIndex ix;
  ix.neuron_base.resize(parts.size());
  ix.link_base.resize(parts.size());
  ix.node_parts.resize(genome.nodes.size());
  int neurons = 0;
  int links = 0;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const proto::Node& node = genome.nodes[static_cast<std::size_t>(parts[p].node)];
    ix.neuron_base[p] = neurons;
    ix.link_base[p] = links;
    neurons += static_cast<int>(node.brain.neurons.size());
    links += static_cast<int>(node.links.size());
    ix.node_parts[static_cast<std::size_t>(parts[p].node)].push_back(static_cast<int>(p));
  }
  ix.global_base = neurons;
  ix.child_through.assign(static_cast<std::size_t>(links), -1);
  for (std::size_t p = 1; p < parts.size(); ++p) {
    const std::size_t parent = static_cast<std::size_t>(parts[p].parent);
    ix.child_through[static_cast<std::size_t>(ix.link_base[parent] + parts[p].parent_link)] =
        static_cast<int>(p);
  }
  return ix;
}

int neuron_count(const proto::Genome& genome, const std::vector<proto::UnrolledPart>& parts,
                 int part) {
  const auto node = static_cast<std::size_t>(parts[static_cast<std::size_t>(part)].node);
  return static_cast<int>(genome.nodes[node].brain.neurons.size());
}

// The body neuron a part-subnetwork input refers to, or kNoNeuron.
int resolve_part_source(const proto::Genome& genome, const std::vector<proto::UnrolledPart>& parts,
                        const BodyIndex& ix, int part, const proto::NeuronRef& ref) {
  const int neuron = ref.neuron;
  int source_part = kNoNeuron;
  switch (ref.scope) {
    case Scope::kLocal:
      source_part = part;
      break;
    case Scope::kParent:
      source_part = parts[static_cast<std::size_t>(part)].parent;
      break;
    case Scope::kChild: {
      const auto& node = genome.nodes[static_cast<std::size_t>(parts[static_cast<std::size_t>(part)].node)];
      if (ref.index >= node.links.size()) return kNoNeuron;
      source_part = ix.child_through[static_cast<std::size_t>(
          ix.link_base[static_cast<std::size_t>(part)] + ref.index)];
      break;
    }
    case Scope::kGlobal:
      return neuron < static_cast<int>(genome.global.neurons.size()) ? ix.global_base + neuron
                                                                     : kNoNeuron;
    case Scope::kNode:
      return kNoNeuron;  // global subnetwork only
  }
  if (source_part < 0 || neuron >= neuron_count(genome, parts, source_part)) return kNoNeuron;
  return ix.neuron_base[static_cast<std::size_t>(source_part)] + neuron;
}

// Appends the inputs of one neuron (local index `target` of `net`) to the model.
template <typename Resolve>
void compile_inputs(const proto::Subnetwork& net, int target, NeuronModel& nm, BrainModel& model,
                    Resolve&& resolve) {
  nm.input_begin = static_cast<std::uint32_t>(model.inputs.size());
  if (!proto::is_sensor(nm.kind)) {
    for (const proto::NeuralLink& link : net.links) {
      if (link.target != target) continue;
      resolve(link, model.inputs);
    }
  }
  nm.input_end = static_cast<std::uint32_t>(model.inputs.size());
}

NeuronModel model_of(const proto::Neuron& n, int part) {
  NeuronModel m;
  m.kind = n.kind;
  m.bias = n.bias;
  m.frequency = n.frequency;
  m.phase = n.phase;
  m.amplitude = n.amplitude;
  m.part = part;
  return m;
}

// Sensor readings are clamped into the output range; NaN reads as 0.
double unit_range(double x) {
  if (std::isnan(x)) return 0.0;
  return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x);
}

}  // namespace

BrainModel compile_brain(const proto::Genome& genome, const std::vector<proto::UnrolledPart>& parts) {
  MG_ASSERT(!parts.empty(), "compile_brain needs the unrolled parts");
  const BodyIndex ix = index_body(genome, parts);
  BrainModel model;
  model.neurons.reserve(static_cast<std::size_t>(ix.global_base) + genome.global.neurons.size());
  model.part_sensor.assign(parts.size(), kNoNeuron);
  model.part_effector.assign(parts.size(), kNoNeuron);

  for (std::size_t p = 0; p < parts.size(); ++p) {
    const int part = static_cast<int>(p);
    const proto::Subnetwork& net = genome.nodes[static_cast<std::size_t>(parts[p].node)].brain;
    for (std::size_t k = 0; k < net.neurons.size(); ++k) {
      const int index = static_cast<int>(model.neurons.size());
      NeuronModel nm = model_of(net.neurons[k], part);
      if (nm.kind == NeuronKind::kJointSensor && model.part_sensor[p] == kNoNeuron) {
        model.part_sensor[p] = index;
      }
      if (nm.kind == NeuronKind::kEffector && model.part_effector[p] == kNoNeuron) {
        model.part_effector[p] = index;
      }
      compile_inputs(net, static_cast<int>(k), nm, model,
                     [&](const proto::NeuralLink& link, std::vector<BrainInput>& out) {
                       const int src = resolve_part_source(genome, parts, ix, part, link.source);
                       if (src != kNoNeuron) {
                         out.push_back({static_cast<std::uint32_t>(src), link.weight});
                       }
                     });
      model.neurons.push_back(nm);
    }
    MG_ASSERT(model.part_sensor[p] != kNoNeuron && model.part_effector[p] != kNoNeuron,
              "every node needs a joint sensor and an effector (validate first)");
  }

  const int global_count = static_cast<int>(genome.global.neurons.size());
  for (int k = 0; k < global_count; ++k) {
    NeuronModel nm = model_of(genome.global.neurons[static_cast<std::size_t>(k)], -1);
    compile_inputs(genome.global, k, nm, model,
                   [&](const proto::NeuralLink& link, std::vector<BrainInput>& out) {
                     const proto::NeuronRef& ref = link.source;
                     switch (ref.scope) {
                       case Scope::kLocal:
                       case Scope::kGlobal:
                         if (ref.neuron < global_count) {
                           out.push_back({static_cast<std::uint32_t>(ix.global_base + ref.neuron),
                                          link.weight});
                         }
                         return;
                       case Scope::kNode: {
                         if (ref.index >= ix.node_parts.size()) return;
                         const std::vector<int>& grown = ix.node_parts[ref.index];
                         const auto& node_net = genome.nodes[ref.index].brain;
                         if (grown.empty() || ref.neuron >= node_net.neurons.size()) return;
                         const double w = link.weight / static_cast<double>(grown.size());
                         for (int part : grown) {
                           out.push_back({static_cast<std::uint32_t>(
                                              ix.neuron_base[static_cast<std::size_t>(part)] +
                                              ref.neuron),
                                          w});
                         }
                         return;
                       }
                       case Scope::kParent:
                       case Scope::kChild:
                         return;  // the global subnetwork has no parent or children
                     }
                   });
    model.neurons.push_back(nm);
  }
  return model;
}

Brain::Brain(const BrainModel& model)
    : model_(&model), out_(model.neurons.size(), 0.0), next_(model.neurons.size(), 0.0) {}

void Brain::reset() {
  std::fill(out_.begin(), out_.end(), 0.0);
  std::fill(next_.begin(), next_.end(), 0.0);
  time_ = 0.0;
}

void Brain::step(const SensorFrame& frame, double dt) {
  MG_ASSERT(frame.joint_angles.size() == model_->part_sensor.size(),
            "one joint angle per part expected");
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  const NeuronModel* neurons = model_->neurons.data();
  const BrainInput* inputs = model_->inputs.data();
  const double* prev = out_.data();
  double* next = next_.data();
  const std::size_t count = model_->neurons.size();

  for (std::size_t i = 0; i < count; ++i) {
    const NeuronModel& m = neurons[i];
    double sum = 0.0;
    for (std::uint32_t k = m.input_begin; k < m.input_end; ++k) {
      sum += inputs[k].weight * prev[inputs[k].source];
    }
    switch (m.kind) {
      case NeuronKind::kComputational:
      case NeuronKind::kEffector:
        next[i] = std::tanh(sum + m.bias);
        break;
      case NeuronKind::kOscillator: {
        const double modulation = m.input_begin == m.input_end ? 0.0 : std::numbers::pi * std::tanh(sum);
        next[i] = m.amplitude * std::sin(kTwoPi * m.frequency * time_ + m.phase + modulation);
        break;
      }
      case NeuronKind::kJointSensor:
        next[i] = unit_range(frame.joint_angles[static_cast<std::size_t>(m.part)]);
        break;
      case NeuronKind::kVisionAlpha:
        next[i] = unit_range(frame.sva);
        break;
      case NeuronKind::kVisionSignedDistance:
        next[i] = unit_range(frame.svd);
        break;
      case NeuronKind::kVisionBeta:
        next[i] = unit_range(frame.svaz);
        break;
    }
  }
  out_.swap(next_);
  time_ += dt;
}

}  // namespace mg::worker
