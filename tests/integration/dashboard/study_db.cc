// The study-scale database of the dashboard tests (study_db.h).
#include "tests/integration/dashboard/study_db.h"

#include <algorithm>
#include <cstdlib>

#include <gtest/gtest.h>

#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "tests/integration/store/db_query.h"
#include "tests/support/test_data.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::testing {

int study_tournaments() {
  const char* text = std::getenv("MG_STUDY_TOURNAMENTS");
  if (text == nullptr || *text == '\0') return 4;
  const int n = std::atoi(text);
  EXPECT_TRUE(n >= 1 && n <= 1000) << "MG_STUDY_TOURNAMENTS=" << text << ": must be in 1 .. 1000";
  return std::clamp(n, 1, 1000);
}

StudyDb make_study_db(const std::string& path, int tier2_finished, int tournaments) {
  StudyDb out;
  const std::string text = fill_test_data("study_scale.toml", {{"tournaments", std::to_string(tournaments)}});
  auto topology = coordinator::parse_topology(text, "study_scale.toml");
  EXPECT_TRUE(topology.ok()) << topology.status().message();
  if (!topology.ok()) return out;
  out.instances = static_cast<int>(coordinator::expand_instances(*topology).size());

  auto store = coordinator::Store::open(path, coordinator::Store::Mode::kReadWrite, coordinator::Store::Sync::kNormal);
  EXPECT_TRUE(store.ok()) << store.status().message();
  if (!store.ok()) return out;
  coordinator::testing::FakeEvaluator evaluator;
  coordinator::InProcessBackend backend(evaluator, "fake");
  coordinator::RunnerOptions options;
  // Each step committed (and its events sent) inside the poll that made
  // it, so the run stops at exactly the same step every time.
  options.commit_queue = 0;
  // Every ground starts as soon as it can, so at the stop every Tier-2
  // replica has started (seeded) whatever the default bound of running
  // grounds.
  options.max_running_grounds = 0;
  int finished = 0;
  options.on_event = [&](const coordinator::RunnerEvent& e) {
    // Every Tier-2 setting's name starts with "follow-".
    if (e.kind == coordinator::RunnerEvent::Kind::kGroundFinished && e.ground.rfind("follow-", 0) == 0) ++finished;
  };
  coordinator::Runner runner(**store, backend, options);
  auto id = runner.submit(*topology);
  EXPECT_TRUE(id.ok()) << id.status().message();
  if (!id.ok()) return out;
  const Status run = runner.run([&] { return tier2_finished > 0 && finished >= tier2_finished; });
  EXPECT_TRUE(run.is_ok()) << run.to_string();
  if (!run.is_ok()) return out;
  out.experiment = *id;
  out.tier2_finished = finished;
  return out;
}

std::int64_t count_grounds(const std::string& path, std::int64_t experiment, const std::string& name,
                           const std::string& state) {
  // The names and states are the tests' own literals ([A-Za-z0-9_-]).
  std::string sql = "SELECT count(*) FROM grounds WHERE experiment_id = " + std::to_string(experiment);
  if (!name.empty()) sql += " AND name = '" + name + "'";
  if (!state.empty()) sql += " AND status = '" + state + "'";
  return query_int(path, sql).value_or(-1);
}

}  // namespace mg::testing
