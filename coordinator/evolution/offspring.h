// Making one offspring from the winners of a tournament: the operator is
// drawn, applied, and the result checked with validate_genome() against the
// ground's budget, so every genome that enters a population is valid and
// within every budget after unrolling.
//
// Tier 1 (weights_only = false): mutation with probability p_mutation,
// crossover with p_crossover, grafting with p_graft (normalised). Mating
// offspring are then mutated at mating_mutation_scale times the normal rate
// ("sometimes also mutated, at a lower rate"). A mutation offspring must
// differ from its parent. An attempt that gives an invalid or over-budget
// genome (or an unchanged mutant) is retried with the stream's next draws,
// up to max_attempts; then the offspring falls back to a copy of the first
// parent plus one pass of mutation (for mating operators), and finally to a
// copy plus weight mutation, which cannot leave the budget. The operator
// recorded is the one that made the genome.
//
// Tier 2 (weights_only = true): weight mutation (weight_mutation.h) of the
// first parent, nothing else.
#pragma once

#include <cstdint>
#include <string_view>

#include "coordinator/evolution/mutation.h"
#include "coordinator/evolution/weight_mutation.h"
#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/genome/random_genome.h"
#include "proto/rng.h"

namespace mg::coordinator {

// How an individual was made (lineage). Values are stored: never renumber.
enum class Operator : std::uint8_t {
  kRandom = 0,          // fresh random genome (initial population or census top-up)
  kClone = 1,           // clone of a seed genome (Tier 2), after vision infusion
  kMutation = 2,
  kCrossover = 3,
  kGraft = 4,
  kWeightMutation = 5,
};
inline constexpr int kOperatorCount = 6;

// "random", "clone", "mutation", "crossover", "graft", "weight_mutation".
std::string_view operator_name(Operator op);

struct OperatorSettings {
  bool weights_only = false;  // Tier 2
  double p_mutation = 0.4;
  double p_crossover = 0.3;
  double p_graft = 0.3;
  double mating_mutation_scale = 0.5;
  int max_attempts = 8;
  MutationSettings mutation;
  WeightMutationSettings weights;
};

struct Offspring {
  proto::Genome genome;
  Operator op = Operator::kMutation;
  bool two_parents = false;  // crossover and graft use both parents
  bool fell_back = false;    // the drawn operator did not succeed within max_attempts
  int attempts = 0;
};

// REQUIRES: both parents pass validate_genome(parent, budget) (they may be
// the same genome); `a` is the better-ranked parent and gives the root.
Offspring make_offspring(const proto::Genome& a, const proto::Genome& b, Rng& rng,
                         const OperatorSettings& settings, const proto::GenomeBudget& budget,
                         const proto::RandomGenomeSettings& random_settings);

// Runs one operator with the retry rule above but without fallback; false
// if no attempt succeeded. For tests of the individual operators.
bool try_operator(Operator op, const proto::Genome& a, const proto::Genome& b, Rng& rng,
                  const OperatorSettings& settings, const proto::GenomeBudget& budget,
                  const proto::RandomGenomeSettings& random_settings, proto::Genome& out,
                  int& attempts);

}  // namespace mg::coordinator
