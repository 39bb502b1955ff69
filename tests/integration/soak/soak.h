// A soak of the distributed runtime: one two-tier experiment
// (tests/data/two_tier.toml) run by `morphogrid coordinator` on
// `morphogrid worker` processes while a seeded plan of faults is carried
// out: workers SIGKILLed at random moments (each replaced), workers added
// and removed (SIGTERM), the coordinator SIGKILLed and started again on the
// same database. Each fault waits for the run to have published a random
// number of further batches (state, never a fixed time). The run must end
// with the digest of an undisturbed `morphogrid run --workers 0` of the
// same topology, a database that passes PRAGMA integrity_check, and no
// process of the soak left behind.
#pragma once

#include <cstdint>

namespace mg::testing {

struct SoakPlan {
  int domain = 165;
  int workers = 3;            // running at the start, kept by replacing each killed one
  int worker_kills = 4;       // SIGKILL of a random worker's whole process group
  int worker_adds = 1;        // one more worker
  int worker_removes = 1;     // SIGTERM of a random worker (never the last)
  int coordinator_kills = 1;  // SIGKILL, then started again
  int walk_replicas = 3;      // the topology's size
  int population = 24;
  int tournaments = 48;
  std::uint64_t seed = 1;     // of the plan's order and moments
};

// Runs the soak; failures are gtest failures.
void run_soak(const SoakPlan& plan);

}  // namespace mg::testing
