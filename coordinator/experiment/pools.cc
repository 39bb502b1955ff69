#include "coordinator/experiment/pools.h"

#include <algorithm>

#include "proto/rng.h"

namespace mg::coordinator {

std::vector<NewPromotion> select_promotions(const GaState& state, const PromotionRule& rule,
                                            std::int64_t pool_id) {
  std::vector<const Individual*> ranked;
  for (const Individual& ind : state.population) {
    if (!ind.evaluated || !ind.valid) continue;
    if (rule.threshold && !(ind.fitness >= *rule.threshold)) continue;
    ranked.push_back(&ind);
  }
  std::sort(ranked.begin(), ranked.end(), [](const Individual* a, const Individual* b) {
    if (a->fitness != b->fitness) return a->fitness > b->fitness;
    return a->id < b->id;
  });
  if (rule.best && ranked.size() > static_cast<std::size_t>(*rule.best)) {
    ranked.resize(static_cast<std::size_t>(*rule.best));
  }
  std::vector<NewPromotion> out;
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    out.push_back({pool_id, ranked[i]->id, static_cast<int>(i), ranked[i]->fitness});
  }
  return out;
}

PoolReadiness pool_readiness(const PoolDef& pool, std::span<const PoolFiller> fillers) {
  PoolReadiness out;
  for (const PoolFiller& f : fillers) {
    if (!f.ended) {
      out.members.clear();
      return out;
    }
    out.members.insert(out.members.end(), f.members.begin(), f.members.end());
    if (pool.min_members > 0 && out.members.size() >= static_cast<std::size_t>(pool.min_members)) break;
  }
  out.ready = true;
  return out;
}

std::size_t choose_seed_member(std::uint64_t draw_seed, std::size_t members) {
  MG_ASSERT(members > 0, "choose_seed_member of an empty pool");
  Rng rng(seed_choice_key(draw_seed));
  return static_cast<std::size_t>(rng.below(members));
}

}  // namespace mg::coordinator
