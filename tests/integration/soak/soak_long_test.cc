// The soak's long form (soak.h), label `slow`: 20 worker kills, workers
// added and removed, 3 coordinator kills, on a larger two-tier run.
#include <gtest/gtest.h>

#include "tests/integration/soak/soak.h"

namespace mg::testing {
namespace {

TEST(Soak, TwentyWorkerKillsAndThreeCoordinatorKillsEndWithTheUndisturbedDigest) {
  SoakPlan plan;
  plan.domain = 166;
  plan.workers = 3;
  plan.worker_kills = 20;
  plan.worker_adds = 4;
  plan.worker_removes = 4;
  plan.coordinator_kills = 3;
  plan.walk_replicas = 4;
  plan.population = 30;
  plan.tournaments = 150;
  plan.seed = 7;
  run_soak(plan);
}

}  // namespace
}  // namespace mg::testing
