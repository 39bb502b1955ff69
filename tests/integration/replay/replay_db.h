// The database the replay tests read: a small two-tier experiment (a
// walking ground promotes into a pool; a light-following ground with
// svd+sva vision and a light that relocates every second starts from it)
// (tests/data/two_tier.toml) run in this process with the worker library,
// once per test binary, into a TestDir kept until the process exits.
#pragma once

#include <cstdint>
#include <string>

#include "coordinator/store/store.h"

namespace mg::testing {

struct ReplayDb {
  std::string dir;
  std::string path;
  std::int64_t experiment = 0;
  std::int64_t walk_ground = 0;   // grounds row ids
  std::int64_t light_ground = 0;
};

// Builds it on first use; fails the calling test (empty path) if it cannot.
const ReplayDb& replay_db();

// The same experiment with the light ground's `trials = kLightTrials`.
inline constexpr int kLightTrials = 3;
const ReplayDb& replay_db_with_light_trials();

// The user-facing id of a ground's best evaluated individual and that evaluation's seed and fitness.
struct BestIndividual {
  std::int64_t id = 0;
  std::uint64_t seed = 0;
  double fitness = 0.0;
};
BestIndividual best_individual(const coordinator::Store& store, std::int64_t ground_id);

inline constexpr double kWalkEvalSeconds = 1.5;
inline constexpr double kLightEvalSeconds = 2.0;

}  // namespace mg::testing
