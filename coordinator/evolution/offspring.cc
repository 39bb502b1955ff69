#include "coordinator/evolution/offspring.h"

#include <algorithm>

#include "coordinator/evolution/mating.h"
#include "proto/assert.h"
#include "proto/genome/validate.h"

namespace mg::coordinator {

std::string_view operator_name(Operator op) {
  switch (op) {
    case Operator::kRandom: return "random";
    case Operator::kClone: return "clone";
    case Operator::kMutation: return "mutation";
    case Operator::kCrossover: return "crossover";
    case Operator::kGraft: return "graft";
    case Operator::kWeightMutation: return "weight_mutation";
  }
  return "";
}

bool try_operator(Operator op, const proto::Genome& a, const proto::Genome& b, Rng& rng,
                  const OperatorSettings& settings, const proto::GenomeBudget& budget,
                  const proto::RandomGenomeSettings& random_settings, proto::Genome& out,
                  int& attempts) {
  attempts = 0;
  for (int attempt = 0; attempt < std::max(1, settings.max_attempts); ++attempt) {
    ++attempts;
    proto::Genome child;
    switch (op) {
      case Operator::kMutation:
        child = a;
        mutate(child, rng, settings.mutation, budget, random_settings);
        break;
      case Operator::kCrossover:
      case Operator::kGraft:
        child = op == Operator::kCrossover ? crossover(a, b, rng, budget) : graft(a, b, rng, budget);
        if (settings.mating_mutation_scale > 0.0) {
          mutate(child, rng, settings.mutation, budget, random_settings, settings.mating_mutation_scale);
        }
        break;
      case Operator::kWeightMutation:
        child = a;
        mutate_weights(child, rng, settings.weights);
        break;
      default:
        MG_ASSERT(false, "try_operator: not an offspring operator");
    }
    if (child == a && op == Operator::kMutation) continue;
    if (!proto::validate_genome(child, budget).is_ok()) continue;
    out = std::move(child);
    return true;
  }
  return false;
}

Offspring make_offspring(const proto::Genome& a, const proto::Genome& b, Rng& rng,
                         const OperatorSettings& settings, const proto::GenomeBudget& budget,
                         const proto::RandomGenomeSettings& random_settings) {
  Offspring result;
  if (settings.weights_only) {
    result.genome = a;
    mutate_weights(result.genome, rng, settings.weights);
    result.op = Operator::kWeightMutation;
    result.attempts = 1;
    return result;
  }
  const double pm = std::max(0.0, settings.p_mutation);
  const double pc = std::max(0.0, settings.p_crossover);
  const double pg = std::max(0.0, settings.p_graft);
  const double total = pm + pc + pg;
  Operator op = Operator::kMutation;
  if (total > 0.0) {
    const double pick = rng.uniform(0.0, total);
    op = pick < pm ? Operator::kMutation : pick < pm + pc ? Operator::kCrossover : Operator::kGraft;
  }
  int attempts = 0;
  if (try_operator(op, a, b, rng, settings, budget, random_settings, result.genome, attempts)) {
    result.op = op;
    result.two_parents = op != Operator::kMutation;
    result.attempts = attempts;
    return result;
  }
  result.fell_back = true;
  result.attempts = attempts;
  if (op != Operator::kMutation &&
      try_operator(Operator::kMutation, a, b, rng, settings, budget, random_settings,
                   result.genome, attempts)) {
    result.op = Operator::kMutation;
    result.attempts += attempts;
    return result;
  }
  result.genome = a;
  mutate_weights(result.genome, rng, settings.weights);
  result.op = Operator::kWeightMutation;
  result.attempts += 1;
  return result;
}

}  // namespace mg::coordinator
