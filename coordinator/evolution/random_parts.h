// Random genome elements for the structural operators: a new node (drawn
// by the shared Tier-1 generator proto::random_genome, so new body parts
// come from the same bounded distributions as fresh genomes), a new
// morphology link, a new hidden neuron.
#pragma once

#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/genome/random_genome.h"
#include "proto/rng.h"

namespace mg::coordinator {

// A node for position `index` of a genome: the root of a one-node random
// genome, its self-links renumbered to `index`, its global references
// dropped (it arrives without the generator's global subnetwork).
proto::Node random_node(Rng& rng, const proto::GenomeBudget& budget,
                        const proto::RandomGenomeSettings& settings, int index);

// A link to node `child`: any face, u and v uniform in [-1, 1], each
// orientation angle uniform in +-pi/2, scale uniform in [0.5, 1.5], no
// reflection, not terminal-only.
proto::Link random_link(Rng& rng, int child);

// A computational or oscillator neuron (oscillator with probability
// settings.oscillator_fraction), parameters uniform: bias in [-1, 1];
// frequency in [kMinFrequency, 2] Hz, phase in +-kMaxPhase, amplitude in [0.2, 1].
proto::Neuron random_hidden_neuron(Rng& rng, const proto::RandomGenomeSettings& settings);

}  // namespace mg::coordinator
