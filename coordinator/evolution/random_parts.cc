#include "coordinator/evolution/random_parts.h"

#include <algorithm>
#include <numbers>
#include <vector>

namespace mg::coordinator {

proto::Node random_node(Rng& rng, const proto::GenomeBudget& budget,
                        const proto::RandomGenomeSettings& settings, int index) {
  proto::RandomGenomeSettings one = settings;
  one.min_nodes = 1;
  one.max_nodes = 1;
  one.max_global_neurons = 0;
  proto::Genome g = proto::random_genome(rng, budget, one);
  proto::Node node = std::move(g.nodes[0]);
  for (proto::Link& l : node.links) l.child = static_cast<std::uint16_t>(index);
  std::erase_if(node.brain.links, [](const proto::NeuralLink& l) {
    return l.source.scope == proto::Scope::kGlobal || l.source.scope == proto::Scope::kNode;
  });
  return node;
}

proto::Link random_link(Rng& rng, int child) {
  constexpr double kHalfPi = std::numbers::pi / 2.0;
  proto::Link l;
  l.child = static_cast<std::uint16_t>(child);
  l.face = static_cast<proto::Face>(rng.below(6));
  l.u = rng.uniform(-1.0, 1.0);
  l.v = rng.uniform(-1.0, 1.0);
  l.roll = rng.uniform(-kHalfPi, kHalfPi);
  l.pitch = rng.uniform(-kHalfPi, kHalfPi);
  l.yaw = rng.uniform(-kHalfPi, kHalfPi);
  l.scale = rng.uniform(0.5, 1.5);
  return l;
}

proto::Neuron random_hidden_neuron(Rng& rng, const proto::RandomGenomeSettings& settings) {
  proto::Neuron n;
  if (rng.bernoulli(settings.oscillator_fraction)) {
    n.kind = proto::NeuronKind::kOscillator;
    n.frequency = rng.uniform(proto::kMinFrequency, std::min(2.0, proto::kMaxFrequency));
    n.phase = rng.uniform(-proto::kMaxPhase, proto::kMaxPhase);
    n.amplitude = rng.uniform(0.2, 1.0);
  } else {
    n.kind = proto::NeuronKind::kComputational;
    n.bias = rng.uniform(-1.0, 1.0);
  }
  return n;
}

}  // namespace mg::coordinator
