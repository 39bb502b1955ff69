#include "tests/integration/replay/replay_db.h"

#include <memory>
#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "cli/local_evaluator.h"
#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/topology/topology.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"

namespace mg::testing {
namespace {

// tests/data/two_tier.toml: a walking ground promotes into a pool; a
// light-following ground with svd+sva vision and a light that relocates
// every second starts from it; `extra_light` adds keys to its light table.
std::string topology_text(const std::string& extra_light) {
  return fill_test_data("two_tier.toml",
                        {{"name", "replay-test"},
                         {"seed", "7"},
                         {"walk", "population = 8\ntournaments = 6\neval_seconds = 1.5"},
                         {"more_grounds", ""},
                         {"vision", "\"svd\", \"sva\""},
                         {"follow", "population = 6\ntournaments = 4\neval_seconds = 2.0"},
                         {"light", "start_distance = 3.0, sensing_radius = 10.0, relocation_period = 1.0" +
                                       extra_light}});
}

// The directories of the databases, for the whole test process.
std::unique_ptr<TestDir>& dir_storage(int which) {
  static std::unique_ptr<TestDir> dirs[2];
  return dirs[which];
}

ReplayDb build(int which, const std::string& extra_light) {
  ReplayDb db;
  dir_storage(which) = std::make_unique<TestDir>(which == 0 ? "replay-db" : "replay-db-trials");
  db.dir = dir_storage(which)->path();
  const std::string path = db.dir + "/replay.db";
  auto topology = coordinator::parse_topology(topology_text(extra_light), "replay-test.toml");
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

std::optional<ReplayDb>& storage(int which) {
  static std::optional<ReplayDb> dbs[2];
  return dbs[which];
}

}  // namespace

const ReplayDb& replay_db() {
  if (!storage(0)) storage(0) = build(0, "");
  return *storage(0);
}

const ReplayDb& replay_db_with_light_trials() {
  if (!storage(1)) storage(1) = build(1, ", trials = " + std::to_string(kLightTrials));
  return *storage(1);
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
