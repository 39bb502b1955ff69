// A database at the vision study's scale for the dashboard tests, made in
// seconds: study_scale.toml (620 ground instances in 9 ground names, the
// study's 616 and a failing setting of 3) run by the experiment runner in
// this process with the deterministic fake evaluator of the unit tests
// (no physics, no DDS), and stopped after a commit while the Tier-2
// settings are under way, as a dashboard sees a running study: the seed
// runs and the direct runs finished, the empty pool's setting failed, some
// Tier-2 replicas finished and the rest running. The same database every
// time (the run is deterministic and stops after the same step).
#pragma once

#include <cstdint>
#include <string>

namespace mg::testing {

struct StudyDb {
  std::int64_t experiment = 0;
  int instances = 0;        // ground instances of the topology
  int tier2_finished = 0;   // Tier-2 grounds finished when the run stopped
};

// Makes the database at `path` (which must not exist), stopping right after
// the step that finished the `tier2_finished`-th Tier-2 ground (0: run to
// the end).
// Failures are the calling test's (GoogleTest assertions); the result's
// experiment is then 0.
StudyDb make_study_db(const std::string& path, int tier2_finished);

// The SQL count of the experiment's grounds named `name` in `state`
// ("" any state), from the file itself, independent of the Store.
std::int64_t count_grounds(const std::string& path, std::int64_t experiment, const std::string& name,
                           const std::string& state);

}  // namespace mg::testing
