// Random Tier-1 genotypes drawn from bounded distributions (docs/model.md,
// "Creatures and genome"). The same generator serves `morphogrid
// random-genome` and the evolution engine's initial populations.
//
// Every genome returned passes validate_genome(genome, budget): the
// generator draws within limits.h, respects every budget and re-draws
// (a bounded number of times, then falls back to a smaller body) when the
// unrolled body would be over budget.
#pragma once

#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/rng.h"

namespace mg::proto {

struct RandomGenomeSettings {
  int min_nodes = 1;
  int max_nodes = 5;            // also capped by the budget
  int max_links_per_node = 3;
  int max_recursion = 3;
  int max_extra_neurons = 3;    // computational/oscillator neurons per node beyond sensor+effector
  int max_global_neurons = 2;
  double neural_link_density = 0.5;  // expected inputs per neuron ~ density * candidates, capped
  double oscillator_fraction = 0.5;  // of the extra neurons
};

Genome random_genome(Rng& rng, const GenomeBudget& budget = {},
                     const RandomGenomeSettings& settings = {});

}  // namespace mg::proto
