#include "tests/integration/replay/replay_db.h"

#include <cstdlib>
#include <filesystem>
#include <optional>

#include <gtest/gtest.h>

#include "cli/local_evaluator.h"
#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/topology/topology.h"

namespace mg::testing {
namespace {

constexpr const char* kTopology = R"(
[experiment]
name = "replay-test"
seed = 7

[[pools]]
name = "walkers"

[[grounds]]
name = "walk"
tier = 1
task = "walk"
population = 8
tournaments = 6
eval_seconds = 1.5
promotion = { pool = "walkers", best = 2 }

[[grounds]]
name = "follow"
tier = 2
task = "light"
source = { pool = "walkers" }
vision = ["svd", "sva"]
population = 6
tournaments = 4
eval_seconds = 2.0
light = { start_distance = 3.0, sensing_radius = 10.0, relocation_period = 1.0 }
)";

ReplayDb build() {
  ReplayDb db;
  std::string tmpl = (std::filesystem::temp_directory_path() / "mg-replay-test-XXXXXX").string();
  if (mkdtemp(tmpl.data()) == nullptr) {
    ADD_FAILURE() << "mkdtemp failed";
    return db;
  }
  db.dir = tmpl;
  const std::string path = db.dir + "/replay.db";
  auto topology = coordinator::parse_topology(kTopology, "replay-test.toml");
  if (!topology.ok()) {
    ADD_FAILURE() << topology.status().message();
    return db;
  }
  {
    auto store = coordinator::Store::open(path, coordinator::Store::Mode::kReadWrite,
                                          coordinator::Store::Sync::kNormal);
    if (!store.ok()) {
      ADD_FAILURE() << store.status().message();
      return db;
    }
    cli::LocalEvaluator evaluator;
    coordinator::InProcessBackend backend(evaluator, "local");
    coordinator::Runner runner(**store, backend);
    auto id = runner.submit(*topology);
    if (!id.ok()) {
      ADD_FAILURE() << id.status().message();
      return db;
    }
    if (Status st = runner.run(); !st.is_ok()) {
      ADD_FAILURE() << st.message();
      return db;
    }
    db.experiment = *id;
    auto grounds = (*store)->grounds(*id);
    if (!grounds.ok() || grounds->size() != 2) {
      ADD_FAILURE() << "expected two grounds";
      return db;
    }
    db.walk_ground = (*grounds)[0].id;
    db.light_ground = (*grounds)[1].id;
    for (const coordinator::GroundRow& g : *grounds) {
      if (g.status != coordinator::GroundStage::kFinished) ADD_FAILURE() << g.label << " did not finish: " << g.error;
    }
  }
  db.path = path;
  return db;
}

// Removes the database directory after the last test, unless a test failed.
class CleanupEnvironment : public ::testing::Environment {
 public:
  void TearDown() override;
};

std::optional<ReplayDb>& storage() {
  static std::optional<ReplayDb> db;
  return db;
}

void CleanupEnvironment::TearDown() {
  const std::optional<ReplayDb>& db = storage();
  if (!db || db->dir.empty() || !::testing::UnitTest::GetInstance()->Passed()) return;
  std::error_code ec;
  std::filesystem::remove_all(db->dir, ec);
}

[[maybe_unused]] const ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new CleanupEnvironment);

}  // namespace

const ReplayDb& replay_db() {
  if (!storage()) storage() = build();
  return *storage();
}

BestIndividual best_individual(const coordinator::Store& store, std::int64_t ground_id) {
  BestIndividual out;
  auto best = store.best_evaluation(ground_id);
  if (!best.ok() || !best->has_value()) {
    ADD_FAILURE() << "ground " << ground_id << " has no valid evaluation";
    return out;
  }
  auto ref = store.individual_ref(ground_id, (*best)->individual);
  auto evals = store.evaluations_of(ground_id, (*best)->individual);
  if (!ref.ok() || !evals.ok()) {
    ADD_FAILURE() << "cannot read individual " << (*best)->individual;
    return out;
  }
  out.id = ref->id;
  out.fitness = (*best)->fitness;
  for (const coordinator::EvaluationRow& e : *evals) {
    if (e.step == (*best)->step && e.valid && e.fitness == (*best)->fitness) {
      out.seed = e.env_seed;
      break;
    }
  }
  return out;
}

}  // namespace mg::testing
