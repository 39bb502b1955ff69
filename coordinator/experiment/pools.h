// The rules that connect tiers (docs/model.md, "Promotion and seed
// pools"), as pure functions so they are tested without a database or an
// evaluator.
//
// Promotion: when a ground finishes, its final population is ranked: the
// individuals that are evaluated and valid (an offspring born in the last
// round has no fitness yet and is not a candidate), fitness descending,
// ties by lower id (older) first. Those with fitness >= threshold (when
// set) are kept, then the first `best` (when set). Rank 0 is the best.
//
// Readiness: a pool's fillers are the ground instances promoting into it,
// in (ground, replica) order. Without min_members the pool is ready when
// every filler has ended (finished, failed or cancelled) and holds all
// their promotions. With min_members = N it is ready as soon as a prefix
// of the fillers has ended whose promotions number N or more (or all have
// ended), and holds the promotions of exactly that prefix. The members and
// their order therefore never depend on which ground finished first.
//
// Seeding: a Tier-2 instance starts from member
//   Rng(seed_choice_key(seed_draw_seed(topology, instance))).below(members)
// of its pool, in the order above: its instance seed's draw, or for a
// paired ground the draw replica r shares with the other paired grounds of
// the pool (topology.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "coordinator/evolution/ga_state.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"

namespace mg::coordinator {

// The promotions of a finished ground into `pool_id` under `rule`.
std::vector<NewPromotion> select_promotions(const GaState& state, const PromotionRule& rule,
                                            std::int64_t pool_id);

struct PoolFiller {
  bool ended = false;                  // finished, failed or cancelled
  std::vector<PromotionRow> members;   // its promotions into the pool, by rank
};

struct PoolReadiness {
  bool ready = false;
  std::vector<PromotionRow> members;  // when ready: the members consumers draw from
};

PoolReadiness pool_readiness(const PoolDef& pool, std::span<const PoolFiller> fillers);

// Index of the member a Tier-2 instance starts from, given its
// seed_draw_seed(). REQUIRES: members > 0.
std::size_t choose_seed_member(std::uint64_t draw_seed, std::size_t members);

}  // namespace mg::coordinator
