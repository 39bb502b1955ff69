// A database at the vision study's scale for the dashboard tests, made in
// seconds: tests/data/study_scale.toml (620 ground instances in 9 ground
// names: the study's 616, a ground that fills a pool with nobody and a
// setting of 3 that fails on it) run by the experiment runner in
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

// The tournaments of every study ground: $MG_STUDY_TOURNAMENTS (1 ..
// 1000; the slow form of the tests uses the study's length of curves,
// about 100 points), else 4.
int study_tournaments();

struct StudyDb {
  std::int64_t experiment = 0;
  int instances = 0;        // ground instances of the topology
  int tier2_finished = 0;   // Tier-2 grounds finished when the run stopped
};

// Makes the database at `path` (which must not exist), every ground with
// `tournaments` tournaments of one per round, stopping right after the step
// that finished the `tier2_finished`-th Tier-2 ground (0: run to the end).
// Failures are the calling test's (GoogleTest assertions); the result's
// experiment is then 0.
StudyDb make_study_db(const std::string& path, int tier2_finished, int tournaments);

// The SQL count of the experiment's grounds named `name` in `state`
// ("" any state), from the file itself, independent of the Store.
std::int64_t count_grounds(const std::string& path, std::int64_t experiment, const std::string& name,
                           const std::string& state);

}  // namespace mg::testing
