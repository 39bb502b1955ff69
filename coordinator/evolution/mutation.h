// Tier-1 mutation (docs/model.md, "Operators"; after Sims 1994): parameter
// and structural mutation of the whole genome, body graph before the neural
// graphs.
//
// One pass, in this order:
//   1. node parameters (box size, joint axis/limits/strength, recursion limit);
//   2. add a random node (drawn by proto::random_genome, unconnected: it has
//      an effect only if a later step links to it);
//   3. link parameters, retargeting (`child`) included;
//   4. add a random link / remove a random link;
//   5. remove unreachable nodes;
//   6. neuron parameters and neural link parameters (weight, source);
//   7. add / remove a neuron, add / remove a neural link, in a random
//      node's subnetwork or the global one;
//   8. repair neural references made stale by steps 2-7.
//
// Rates: each scalar, discrete or boolean parameter ("site") mutates with
// probability rate * (1 - structural_share) / sites, and each of the seven
// structural events of steps 2, 4 and 7 happens with probability
// rate * structural_share / 7, so a pass makes `rate` changes on average
// whatever the genome's size (`rate` = mutations_per_genome * scale).
//
// Laws: a real parameter moves by a Gaussian step of sigma_fraction times
// its legal range and is clamped to the range; a signed one (bias, weight,
// u, v, angles, phase) is negated instead with probability
// sign_flip_probability; discrete values (axis, face, child, neuron kind
// computational <-> oscillator) are redrawn to a different value; booleans
// flip; the recursion limit steps by +-1 within [1, budget.max_recursion].
// Sensor, effector and vision neurons are never removed or changed in kind.
//
// The result always has coherent references; it may exceed a budget after
// unrolling (more parts, more neurons): the caller validates (offspring.h).
#pragma once

#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/genome/random_genome.h"
#include "proto/rng.h"

namespace mg::coordinator {

struct MutationSettings {
  double mutations_per_genome = 1.0;  // expected changes per pass at scale 1
  double structural_share = 0.3;      // expected share of structural events, in [0, 1]
  double sigma_fraction = 0.1;        // Gaussian step, fraction of the parameter's legal range
  double sign_flip_probability = 0.1; // of a mutating signed parameter
  double new_link_weight = 1.0;       // new neural links draw weights uniformly in +-this
};

struct MutationReport {
  int parameters = 0;  // parameter sites that changed
  int structural = 0;  // structural events that happened (garbage collection not counted)
  int removed_nodes = 0;
  int total() const { return parameters + structural; }
};

// REQUIRES: `genome` passes validate_genome(genome, budget); scale >= 0.
MutationReport mutate(proto::Genome& genome, Rng& rng, const MutationSettings& settings,
                      const proto::GenomeBudget& budget,
                      const proto::RandomGenomeSettings& random_settings, double scale = 1.0);

// Parameter sites counted for the rates above (for tests and docs).
int mutation_sites(const proto::Genome& genome);

}  // namespace mg::coordinator
