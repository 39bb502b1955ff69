// `morphogrid assess` (cli/assess.h) on a copy of the trials experiment of
// replay_db.h (its light ground scores each evaluation over 3 trials):
// the final best is assessed on K held-out placements, each one trial,
// whose fitness is what a replay of trial 0 at that placement's seed
// gives; the summary is the statistics library's on those values; the
// placements are none of the tournaments'; the numbers do not depend on
// the evaluator processes; assessing again replaces the row; the digest
// does not change; bad input exits 2 naming it.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "analysis/statistics.h"
#include "cli/assess.h"
#include "coordinator/store/store.h"
#include "replay/replay.h"
#include "tests/integration/replay/replay_db.h"
#include "tests/integration/store/db_query.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_dir.h"

namespace mg::testing {
namespace {

constexpr int kPlacements = 5;

std::string copy_db(const TestDir& dir) {
  const std::string path = dir.file("assess.db");
  std::filesystem::copy_file(replay_db_with_light_trials().path, path);
  return path;
}

nlohmann::json assess_json(const std::string& db, const std::vector<std::string>& more = {}) {
  std::vector<std::string> args = {"assess", "--db", db, "--placements", std::to_string(kPlacements), "--json"};
  args.insert(args.end(), more.begin(), more.end());
  const CliResult r = run_cli(args);
  EXPECT_EQ(r.status, 0) << r.err;
  return r.status == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

TEST(Assess, TheFinalBestOnHeldOutPlacementsEachAReplayableTrial) {
  const TestDir dir("assess");
  const std::string db = copy_db(dir);
  const std::string digest_before = run_cli({"digest", "--db", db}).out;
  const nlohmann::json j = assess_json(db, {"--procs", "2"});
  ASSERT_EQ(j["assessments"].size(), 1u) << j.dump(2);  // the one light ground
  const nlohmann::json& a = j["assessments"][0];
  EXPECT_EQ(a["placements"], kPlacements);

  auto store = coordinator::Store::open(db, coordinator::Store::Mode::kReadOnly);
  ASSERT_TRUE(store.ok());
  const std::int64_t light = replay_db_with_light_trials().light_ground;
  // The final best: the fittest valid member of the final population.
  auto state = (*store)->ground_state(light);
  ASSERT_TRUE(state.ok() && state->has_value());
  double best = -1e300;
  for (const auto& ind : (*state)->state.population) {
    if (ind.valid && ind.fitness > best) best = ind.fitness;
  }
  auto rows = (*store)->assessments(replay_db_with_light_trials().experiment);
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 1u);
  const coordinator::AssessmentRow& row = rows->front();
  EXPECT_EQ(row.ground_id, light);
  EXPECT_EQ(row.tournament_fitness, std::optional<double>(best));
  EXPECT_EQ(row.seed, j["seed"].get<std::uint64_t>());
  ASSERT_EQ(row.by_placement.size(), static_cast<std::size_t>(kPlacements));

  // Held out: no evaluation of the experiment used these seeds.
  std::string seeds;
  for (const coordinator::AssessmentPlacement& p : row.by_placement) {
    seeds += (seeds.empty() ? "" : ", ") + std::to_string(static_cast<std::int64_t>(p.env_seed));
  }
  EXPECT_GT(query_int(db, "SELECT count(*) FROM evaluations WHERE ground_id = " + std::to_string(light)).value_or(0), 0);
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM evaluations WHERE env_seed IN (" + seeds + ")"),
            std::optional<std::int64_t>(0));
  std::vector<double> values;
  const std::int64_t id = a["individual"].get<std::int64_t>();
  for (const coordinator::AssessmentPlacement& p : row.by_placement) {
    ASSERT_TRUE(p.valid) << p.failure;
    values.push_back(p.fitness);
    // One trial: what a replay of trial 0 at this seed scores.
    replay::ReplayOptions o;
    o.seed = p.env_seed;
    auto t = replay::replay_individual(**store, id, o);
    ASSERT_TRUE(t.ok()) << t.status().message();
    ASSERT_TRUE(t->trial_fitness.has_value());
    EXPECT_EQ(*t->trial_fitness, p.fitness) << "placement " << p.placement;
    EXPECT_EQ(a["fitness"][static_cast<std::size_t>(p.placement)].get<double>(), p.fitness);
  }
  EXPECT_EQ(row.valid, kPlacements);
  EXPECT_EQ(*row.mean, *analysis::mean(values));
  EXPECT_EQ(*row.sd, *analysis::sample_sd(values));
  const auto ci = analysis::mean_confidence_interval(values, 0.95);
  EXPECT_EQ(*row.ci_low, ci->lower);
  EXPECT_EQ(*row.ci_high, ci->upper);
  EXPECT_EQ(a["mean"].get<double>(), *row.mean);
  store->reset();

  // One evaluator process, and again: the same numbers, one row.
  const nlohmann::json again = assess_json(db, {"--procs", "1"});
  EXPECT_EQ(again["assessments"], j["assessments"]);
  auto reopened = coordinator::Store::open(db, coordinator::Store::Mode::kReadOnly);
  EXPECT_EQ((*reopened)->assessments(replay_db_with_light_trials().experiment)->size(), 1u);
  EXPECT_EQ(*(*reopened)->count_rows("assessment_placements"), kPlacements);
  EXPECT_EQ(run_cli({"digest", "--db", db}).out, digest_before);
}

TEST(Assess, AnotherSeedGivesOtherPlacementsAndBadInputExitsTwo) {
  const TestDir dir("assess-bad");
  const std::string db = copy_db(dir);
  const nlohmann::json a = assess_json(db);
  const nlohmann::json b = assess_json(db, {"--seed", "7"});
  EXPECT_EQ(b["seed"], 7);
  EXPECT_NE(a["assessments"][0]["fitness"], b["assessments"][0]["fitness"]);
  auto store = coordinator::Store::open(db, coordinator::Store::Mode::kReadOnly);
  EXPECT_EQ((*store)->assessments(replay_db_with_light_trials().experiment)->size(), 2u);
  store->reset();

  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"assess", "--db", db, "--placements", "0"}, "--placements: must be in [1, 10000], got 0"},
      {{"assess", "--db", db, "--level", "1"}, "--level: must be in (0, 1)"},
      {{"assess", "--db", db, "--individual", "999999"}, "--individual 999999"},
      {{"assess", "--db", db, "--experiment", "9"}, "9"},
      {{"assess", "--db", dir.file("missing.db"), "--placements", "1"}, "missing.db"},
  };
  for (const Case& c : cases) {
    const CliResult r = run_cli(c.args);
    EXPECT_EQ(r.status, 2) << c.message << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir.file("missing.db")));
}

}  // namespace
}  // namespace mg::testing
