#include "coordinator/evolution/weight_mutation.h"

#include <algorithm>

#include "proto/genome/limits.h"

namespace mg::coordinator {

int mutate_weights(proto::Genome& genome, Rng& rng, const WeightMutationSettings& settings) {
  int drawn = 0;
  auto mutate_net = [&](proto::Subnetwork& net) {
    for (proto::NeuralLink& l : net.links) {
      if (!rng.bernoulli(settings.probability)) continue;
      l.weight = std::clamp(l.weight + settings.sigma * rng.normal(), -proto::kMaxWeight,
                            proto::kMaxWeight);
      ++drawn;
    }
  };
  for (proto::Node& n : genome.nodes) mutate_net(n.brain);
  mutate_net(genome.global);
  return drawn;
}

}  // namespace mg::coordinator
