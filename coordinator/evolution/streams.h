// The random streams of one Training Ground. Every draw of the GA comes
// from one of these, each derived with Rng::derive from the ground key and
// the counters that identify the draw, never from time or a global
// generator; so the GA state needs no generator state beyond the key and
// its counters (ga_state.h).
//
//   ground key          derive(experiment seed, "ground", {ground index})
//   initial genome      derive(key, "initial-genome", {slot, attempt})
//   Tier-2 infusion     derive(key, "infusion-topology")  one for all clones
//                       derive(key, "infusion-weights", {slot})
//   Tier-1 infusion     children "infusion-topology" and "infusion-weights"
//                       of the stream that drew the genome
//   census environment  derive(key, "census-environment")
//   census top-up       derive(key, "topup-genome", {pass, slot, attempt})
//   round draw          derive(key, "tournaments", {round})
//   tournament env      derive(key, "environment", {tournament})
//   offspring           derive(key, "offspring", {tournament})
#pragma once

#include <cstdint>

#include "proto/rng.h"

namespace mg::coordinator::streams {

inline std::uint64_t ground_key(std::uint64_t experiment_seed, std::uint64_t ground) {
  return Rng::derive(experiment_seed, "ground", {ground});
}
inline Rng initial_genome(std::uint64_t key, std::uint64_t slot, std::uint64_t attempt) {
  return Rng(Rng::derive(key, "initial-genome", {slot, attempt}));
}
inline Rng infusion_topology(std::uint64_t key) { return Rng(Rng::derive(key, "infusion-topology")); }
inline Rng infusion_weights(std::uint64_t key, std::uint64_t slot) {
  return Rng(Rng::derive(key, "infusion-weights", {slot}));
}
inline std::uint64_t census_environment(std::uint64_t key) {
  return Rng::derive(key, "census-environment");
}
inline Rng topup_genome(std::uint64_t key, std::uint64_t pass, std::uint64_t slot,
                        std::uint64_t attempt) {
  return Rng(Rng::derive(key, "topup-genome", {pass, slot, attempt}));
}
inline Rng round_draw(std::uint64_t key, std::uint64_t round) {
  return Rng(Rng::derive(key, "tournaments", {round}));
}
inline std::uint64_t tournament_environment(std::uint64_t key, std::uint64_t tournament) {
  return Rng::derive(key, "environment", {tournament});
}
inline Rng offspring(std::uint64_t key, std::uint64_t tournament) {
  return Rng(Rng::derive(key, "offspring", {tournament}));
}

}  // namespace mg::coordinator::streams
