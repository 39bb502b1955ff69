// The soak's short form (soak.h), in the default suite: a few faults of
// every kind on a small two-tier run.
#include <gtest/gtest.h>

#include "tests/integration/soak/soak.h"

namespace mg::testing {
namespace {

TEST(Soak, AFewKillsOfWorkersAndOfTheCoordinatorEndWithTheUndisturbedDigest) {
  SoakPlan plan;
  plan.domain = 165;
  plan.worker_kills = 4;
  plan.worker_adds = 1;
  plan.worker_removes = 1;
  plan.coordinator_kills = 1;
  run_soak(plan);
}

}  // namespace
}  // namespace mg::testing
