// The Tier-2 operator (docs/model.md, "Operators"): topology-preserving
// mutation of neural link weights only.
//
// Law: each neural link weight (every node subnetwork and the global one)
// independently, with probability `probability`, becomes
//   w' = clamp(w + sigma * N(0, 1), -kMaxWeight, kMaxWeight)
// and nothing else in the genome changes (structure_digest() is unchanged).
#pragma once

#include "proto/genome/genome.h"
#include "proto/rng.h"

namespace mg::coordinator {

struct WeightMutationSettings {
  double probability = 0.10;  // per weight
  double sigma = 0.5;         // Gaussian step, in weight units
};

// Returns the number of weights drawn for mutation (each of them moved unless
// clamped back onto the same value).
int mutate_weights(proto::Genome& genome, Rng& rng, const WeightMutationSettings& settings);

}  // namespace mg::coordinator
