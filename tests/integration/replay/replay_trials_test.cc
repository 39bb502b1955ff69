// Replaying an individual of a light ground with trials = 3 (replay/replay.h,
// "Light trials"): every trial replays the whole evaluation (the stored
// fitness, bit for bit), draws its own light, and the trials' scores average
// to the fitness; a trial past the last is refused. The commands: `eval
// --light-trials` repeats the stored evaluation, `replay --trial` says
// which trial it drew.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "replay/replay.h"
#include "tests/integration/replay/replay_db.h"
#include "tests/support/run_cli.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"

namespace mg::testing {
namespace {

using coordinator::Store;

std::unique_ptr<Store> open_db() {
  const ReplayDb& db = replay_db_with_light_trials();
  auto store = Store::open(db.path, Store::Mode::kReadOnly);
  EXPECT_TRUE(store.ok()) << (store.ok() ? "" : store.status().message());
  return store.ok() ? std::move(store).value() : nullptr;
}

// The light's bearing seen from the settled root (frame 0).
double bearing(const replay::Trajectory& t) {
  const auto& root = t.frames.front().bodies.front().p;
  return std::atan2((*t.light)[1] - root[1], (*t.light)[0] - root[0]);
}

TEST(ReplayTrials, EachTrialReplaysTheStoredMeanAndDrawsItsOwnLight) {
  auto store = open_db();
  ASSERT_TRUE(store);
  const BestIndividual best = best_individual(*store, replay_db_with_light_trials().light_ground);
  std::vector<replay::Trajectory> trials;
  for (int k = 0; k < kLightTrials; ++k) {
    replay::ReplayOptions options;
    options.seed = best.seed;
    options.trial = k;
    auto t = replay::replay_individual(*store, best.id, options);
    ASSERT_TRUE(t.ok()) << t.status().message();
    ASSERT_TRUE(t->valid) << t->detail;
    EXPECT_EQ(t->fitness, best.fitness) << k;  // the evaluation's mean, bit for bit
    ASSERT_TRUE(t->stored_fitness.has_value());
    EXPECT_EQ(*t->stored_fitness, best.fitness);
    EXPECT_EQ(t->trial, k);
    EXPECT_EQ(t->trials, kLightTrials);
    ASSERT_TRUE(t->trial_fitness.has_value());
    ASSERT_TRUE(t->light.has_value());
    ASSERT_FALSE(t->frames.empty());
    trials.push_back(std::move(*t));
  }
  // Mean of the trial scores, in trial order as the evaluation sums them.
  double sum = 0.0;
  for (const replay::Trajectory& t : trials) sum += *t.trial_fitness;
  EXPECT_EQ(sum / kLightTrials, best.fitness);
  // Same settled start, lights 2 pi / 3 apart.
  for (int k = 1; k < kLightTrials; ++k) {
    EXPECT_EQ(trials[static_cast<std::size_t>(k)].frames.front().bodies.front().p,
              trials[0].frames.front().bodies.front().p);
    const double turn = std::remainder(bearing(trials[static_cast<std::size_t>(k)]) - bearing(trials[0]) -
                                           2.0 * std::numbers::pi * k / kLightTrials,
                                       2.0 * std::numbers::pi);
    EXPECT_NEAR(turn, 0.0, 1e-9) << k;  // the library's positions are not rounded (only the JSON's are)
  }
  const nlohmann::json j = nlohmann::json::parse(replay::trajectory_json(trials[1]));
  EXPECT_EQ(j["trial"], 1);
  EXPECT_EQ(j["trials"], kLightTrials);
  EXPECT_EQ(j["trial_fitness"].get<double>(), *trials[1].trial_fitness);
}

TEST(ReplayTrials, ATrialOutsideTheEvaluationIsRefused) {
  auto store = open_db();
  ASSERT_TRUE(store);
  const BestIndividual best = best_individual(*store, replay_db_with_light_trials().light_ground);
  replay::ReplayOptions options;
  options.trial = kLightTrials;
  auto t = replay::replay_individual(*store, best.id, options);
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(t.status().message(), "trial: must lie in [0, 2], got 3 (the evaluation has 3 trials)");
  options.trial = -1;
  EXPECT_FALSE(replay::replay_individual(*store, best.id, options).ok());
  // Light off: no light, one trial.
  options.light = false;
  options.trial = 1;
  auto dark = replay::replay_individual(*store, best.id, options);
  ASSERT_FALSE(dark.ok());
  EXPECT_EQ(dark.status().message(), "trial: must lie in [0, 0], got 1 (the evaluation has 1 trial)");
}

TEST(ReplayTrialsCli, EvalWithTheGroundsTrialsGivesTheStoredFitness) {
  auto store = open_db();
  ASSERT_TRUE(store);
  const BestIndividual best = best_individual(*store, replay_db_with_light_trials().light_ground);
  const std::string& db = replay_db_with_light_trials().path;
  const TestDir dir;
  const CliResult ex = run_cli({"export", "--db", db, "--individual", std::to_string(best.id)});
  ASSERT_EQ(ex.status, 0) << ex.err;
  write_file(dir.file("genome.json"), ex.out);
  // replay_db.cc: light = { start_distance = 3.0, sensing_radius = 10.0, relocation_period = 1.0, trials = 3 }
  const std::vector<std::string> eval = {"eval", dir.file("genome.json"), "--task", "light", "--eval-seconds", "2",
                                         "--seed", std::to_string(best.seed), "--json", "--light-start-distance", "3",
                                         "--light-sensing-radius", "10", "--light-relocation-period", "1"};
  std::vector<std::string> three = eval;
  three.insert(three.end(), {"--light-trials", "3"});
  const CliResult r = run_cli(three);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["fitness"].get<double>(), best.fitness);  // bit for bit
  EXPECT_EQ(j["light"]["trials"], 3);
  // One trial is another score.
  const CliResult one = run_cli(eval);
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(nlohmann::json::parse(one.out)["fitness"].get<double>(), best.fitness);
  // Out of range and unknown readings exit 2 naming the option.
  std::vector<std::string> bad = eval;
  bad.insert(bad.end(), {"--light-trials", "65"});
  const CliResult too_many = run_cli(bad);
  EXPECT_EQ(too_many.status, 2);
  EXPECT_NE(too_many.err.find("--light-trials: must lie in 1..64, got 65"), std::string::npos) << too_many.err;
  bad = eval;
  bad.insert(bad.end(), {"--light-distance", "near"});
  const CliResult near = run_cli(bad);
  EXPECT_EQ(near.status, 2);
  EXPECT_NE(near.err.find("--light-distance: must be \"log\" or \"inverse\", got \"near\""), std::string::npos)
      << near.err;

  const CliResult replay = run_cli({"replay", "--db", db, "--individual", std::to_string(best.id), "--out",
                                    dir.file("r.json"), "--trial", "2"});
  ASSERT_EQ(replay.status, 0) << replay.err;
  EXPECT_NE(replay.out.find(", trial 2 of 3 drawn (its fitness "), std::string::npos) << replay.out;
  const CliResult past = run_cli({"replay", "--db", db, "--individual", std::to_string(best.id), "--out",
                                  dir.file("r.json"), "--trial", "3"});
  EXPECT_EQ(past.status, 2);
  EXPECT_NE(past.err.find("trial: must lie in [0, 2], got 3"), std::string::npos) << past.err;
}

}  // namespace
}  // namespace mg::testing
