// Topology files: parsing, defaults, replicas and derived seeds, and every
// class of error with its file:line:column and key path.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "coordinator/topology/topology.h"
#include "tests/support/test_data.h"

namespace mg::coordinator {
namespace {

using mg::testing::replace_once;

// A valid two-tier topology (tests/data/two_tier.toml); tests edit it line
// by line, and the positions in the expected errors are its lines.
const std::string& base() {
  static const std::string text = mg::testing::fill_test_data(
      "two_tier.toml", {{"name", "t"},
                        {"seed", "5"},
                        {"walk", "population = 12\ntournaments = 6\neval_seconds = 1.5\nreplicas = 3"},
                        {"more_grounds", ""},
                        {"vision", "\"svd\", \"sva\""},
                        {"follow", "population = 9\ntournaments = 6\neval_seconds = 1"},
                        {"light", "start_distance = 5.0, sensing_radius = 10.0"}});
  return text;
}

std::string error_of(const std::string& text) {
  auto t = parse_topology(text, "t.toml");
  if (t.ok()) return "(parsed)";
  EXPECT_EQ(t.status().code(), Status::Code::kInvalidArgument);
  return t.status().message();
}

TEST(Topology, ParsesTheBaseExample) {
  auto t = parse_topology(base(), "t.toml");
  ASSERT_TRUE(t.ok()) << t.status().message();
  EXPECT_EQ(t->name, "t");
  EXPECT_EQ(t->seed, 5u);
  ASSERT_EQ(t->pools.size(), 1u);
  EXPECT_EQ(t->pools[0].min_members, 0);
  ASSERT_EQ(t->grounds.size(), 2u);
  const GroundDef& walk = t->grounds[0];
  EXPECT_EQ(walk.tier, 1);
  EXPECT_EQ(walk.replicas, 3);
  EXPECT_EQ(walk.spec.population, 12);
  EXPECT_EQ(walk.spec.tournaments, 6);
  EXPECT_DOUBLE_EQ(walk.spec.task.eval_seconds, 1.5);
  EXPECT_EQ(walk.promotion.pool, "walkers");
  ASSERT_TRUE(walk.promotion.best.has_value());
  EXPECT_EQ(*walk.promotion.best, 2);
  EXPECT_FALSE(walk.promotion.threshold.has_value());
  EXPECT_TRUE(walk.source_pool.empty());
  EXPECT_FALSE(walk.spec.operators.weights_only);
  const GroundDef& follow = t->grounds[1];
  EXPECT_EQ(follow.source_pool, "walkers");
  EXPECT_TRUE(follow.spec.operators.weights_only);
  EXPECT_EQ(follow.spec.task.kind, proto::TaskKind::kLight);
  EXPECT_EQ(follow.spec.vision, (VisionList{VisionNeuron::kSva, VisionNeuron::kSvd}));  // canonical order
  EXPECT_DOUBLE_EQ(follow.spec.task.light.start_distance_m, 5.0);
  EXPECT_DOUBLE_EQ(follow.spec.task.eval_seconds, 1.0);  // integer accepted for a float
  EXPECT_EQ(t->text, base());
}

TEST(Topology, ParsesTheShippedSmokeTopology) {
  auto t = load_topology_file(std::string(MG_SOURCE_DIR) + "/experiments/smoke.toml");
  ASSERT_TRUE(t.ok()) << t.status().message();
  ASSERT_EQ(t->grounds.size(), 2u);
  EXPECT_EQ(t->grounds[0].tier, 1);
  EXPECT_EQ(t->grounds[1].tier, 2);
  EXPECT_EQ(t->grounds[1].source_pool, t->grounds[0].promotion.pool);
}

TEST(Topology, ReplicasGetDistinctDerivedSeeds) {
  auto t = parse_topology(base(), "t.toml");
  ASSERT_TRUE(t.ok());
  const auto instances = expand_instances(*t);
  ASSERT_EQ(instances.size(), 4u);
  EXPECT_EQ(instances[0].label, "walk#0");
  EXPECT_EQ(instances[2].label, "walk#2");
  EXPECT_EQ(instances[3].label, "follow");
  std::set<std::uint64_t> seeds;
  std::set<std::uint64_t> keys;
  for (const GroundInstance& i : instances) {
    EXPECT_EQ(i.seed, instance_seed(5, i.ground, i.replica));
    seeds.insert(i.seed);
    const GroundSpec spec = instance_spec(*t, i);
    EXPECT_EQ(spec.experiment_seed, i.seed);
    EXPECT_EQ(spec.ground, static_cast<std::uint64_t>(i.ground));
    keys.insert(Rng::derive(spec.experiment_seed, "ground", {spec.ground}));
  }
  EXPECT_EQ(seeds.size(), 4u);
  EXPECT_EQ(keys.size(), 4u);
  // Derived from the experiment seed only: another seed, other instance seeds.
  EXPECT_NE(instance_seed(6, 0, 0), instance_seed(5, 0, 0));
  EXPECT_EQ(instance_seed(5, 0, 1), instances[1].seed);
}

TEST(Topology, ReportsSyntaxErrorsWithPosition) {
  EXPECT_EQ(error_of("[experiment]\nname = \"t\"\nseed = = 5\n").substr(0, 18), "t.toml:3:8: toml: ");
}

TEST(Topology, ReportsUnknownKeysAtTheKey) {
  EXPECT_EQ(error_of(replace_once(base(), "population = 12", "popluation = 12")),
            "t.toml:13:1: grounds[0].popluation: unknown key (allowed here: name, tier, task, population, "
            "tournaments, tournament_size, round_size, eval_seconds, vision, replicas, source, promotion, "
            "operators, light, settle, census, budget, infusion)");
  EXPECT_EQ(error_of(replace_once(base(), "best = 2 }", "bset = 2 }")).substr(0, 41),
            "t.toml:17:33: grounds[0].promotion.bset: ");
  EXPECT_EQ(error_of(base() + "[extra]\n").substr(0, 22), "t.toml:29:2: extra: un");
}

TEST(Topology, ReportsWrongTypes) {
  EXPECT_EQ(error_of(replace_once(base(), "population = 12", "population = \"ten\"")),
            "t.toml:13:14: grounds[0].population: must be an integer, got a string");
  EXPECT_EQ(error_of(replace_once(base(), "seed = 5", "seed = 5.5")),
            "t.toml:4:8: experiment.seed: must be an integer, got a float");
  EXPECT_EQ(error_of(replace_once(base(), "vision = [\"svd\", \"sva\"]", "vision = \"svd\"")),
            "t.toml:24:10: grounds[1].vision: must be an array of \"sva\", \"svd\", \"svaz\", got a string");
  EXPECT_EQ(error_of("pools = 3\n" + replace_once(base(), "[[pools]]\nname = \"walkers\"", "")),
            "t.toml:1:9: pools: must be an array of tables ([[pools]])");
}

TEST(Topology, ReportsOutOfRangeValues) {
  EXPECT_EQ(error_of(replace_once(base(), "tournaments = 6\neval_seconds = 1.5", "tournaments = -1\neval_seconds = 1.5")),
            "t.toml:14:15: grounds[0].tournaments: must be in [0, 1000000000], got -1");
  EXPECT_EQ(error_of(replace_once(base(), "eval_seconds = 1.5", "eval_seconds = 0.0")),
            "t.toml:15:16: grounds[0].eval_seconds: must be in (0, 3600], got 0");
  EXPECT_EQ(error_of(replace_once(base(), "eval_seconds = 1.5", "eval_seconds = nan")),
            "t.toml:15:16: grounds[0].eval_seconds: must be in (0, 3600], got nan");
  EXPECT_EQ(error_of(replace_once(base(), "population = 12", "population = 2")),
            "t.toml:13:14: grounds[0].population: population (2) must be at least tournament_size (3)");
  EXPECT_EQ(error_of(replace_once(base(), "replicas = 3", "replicas = 0")),
            "t.toml:16:12: grounds[0].replicas: must be in [1, 10000], got 0");
  EXPECT_EQ(error_of(replace_once(base(), "population = 12", "population = 12\nround_size = 5")),
            "t.toml:14:14: grounds[0].round_size: 5 disjoint tournaments of 3 need 15 individuals, population is 12");
  EXPECT_EQ(error_of(replace_once(base(), "vision = [\"svd\", \"sva\"]", "vision = [\"svd\", \"eye\"]")),
            "t.toml:24:18: grounds[1].vision[1]: unknown vision neuron \"eye\" (sva, svd or svaz)");
  EXPECT_EQ(error_of(replace_once(base(), "name = \"walk\"", "name = \"a walk\"")),
            "t.toml:10:8: grounds[0].name: \"a walk\": only letters, digits, '_' and '-' are allowed");
}

TEST(Topology, ReportsMissingKeysAtTheirTable) {
  EXPECT_EQ(error_of(replace_once(base(), "seed = 5\n", "")),
            "t.toml:2:1: experiment.seed: required key is missing");
  EXPECT_EQ(error_of(replace_once(base(), "task = \"walk\"\n", "")),
            "t.toml:9:1: grounds[0].task: required key is missing");
  EXPECT_EQ(error_of(replace_once(base(), "light = { start_distance = 5.0, sensing_radius = 10.0 }\n", "")),
            "t.toml:19:1: grounds[1].light: required key is missing");
  EXPECT_EQ(error_of(replace_once(base(), ", best = 2 }", " }")),
            "t.toml:17:13: grounds[0].promotion: needs best = K, threshold = X or both");
}

TEST(Topology, RejectsAPoolNobodyFills) {
  EXPECT_EQ(error_of(replace_once(base(), "[[pools]]\nname = \"walkers\"\n", "[[pools]]\nname = \"walkers\"\n\n[[pools]]\nname = \"spare\"\n")),
            "t.toml:10:8: pools[1].name: no ground promotes into pool \"spare\"");
}

TEST(Topology, RejectsReferencesToUndeclaredPools) {
  EXPECT_EQ(error_of(replace_once(base(), "source = { pool = \"walkers\" }", "source = { pool = \"jumpers\" }")),
            "t.toml:23:19: grounds[1].source.pool: no pool named \"jumpers\" (declared: walkers)");
}

TEST(Topology, ReadsPairedSeedsAndRejectsANonBoolean) {
  auto t = parse_topology(replace_once(base(), "source = { pool = \"walkers\" }", "source = { pool = \"walkers\", paired = true }"),
                          "t.toml");
  ASSERT_TRUE(t.ok()) << t.status().message();
  EXPECT_TRUE(t->grounds[1].paired);
  EXPECT_FALSE(parse_topology(base(), "t.toml")->grounds[1].paired);
  EXPECT_EQ(error_of(replace_once(base(), "source = { pool = \"walkers\" }", "source = { pool = \"walkers\", paired = 1 }")),
            "t.toml:23:39: grounds[1].source.paired: must be true or false, got an integer");
}

TEST(Topology, RejectsATier2GroundWithoutASource) {
  EXPECT_EQ(error_of(replace_once(base(), "source = { pool = \"walkers\" }\n", "")),
            "t.toml:19:1: grounds[1].source: a tier-2 ground needs a source pool: source = { pool = \"name\" }");
  EXPECT_EQ(error_of(replace_once(base(), "source = { pool = \"walkers\" }\n", "source = \"random\"\n")),
            "t.toml:23:10: grounds[1].source: a tier-2 ground needs a source pool: source = { pool = \"name\" }");
}

TEST(Topology, RejectsATier1GroundDrawingOnAPool) {
  const std::string text = replace_once(base(), "replicas = 3\n", "replicas = 3\nsource = { pool = \"walkers\" }\n");
  EXPECT_EQ(error_of(text).substr(0, 44), "t.toml:17:19: grounds[0].source.pool: a tier");
}

TEST(Topology, RejectsCycles) {
  // follow draws from walkers and promotes into sprinters; sprint draws
  // from sprinters and promotes back into walkers.
  std::string text = replace_once(base(), "light = { start_distance = 5.0, sensing_radius = 10.0 }\n",
                             "light = { start_distance = 5.0, sensing_radius = 10.0 }\n"
                             "promotion = { pool = \"sprinters\", best = 1 }\n\n"
                             "[[grounds]]\nname = \"sprint\"\ntier = 2\ntask = \"walk\"\n"
                             "source = { pool = \"sprinters\" }\npopulation = 6\ntournaments = 2\n"
                             "eval_seconds = 1\npromotion = { pool = \"walkers\", best = 1 }\n");
  text = replace_once(text, "[[pools]]\nname = \"walkers\"\n", "[[pools]]\nname = \"walkers\"\n\n[[pools]]\nname = \"sprinters\"\n");
  EXPECT_EQ(error_of(text),
            "t.toml:26:19: grounds[1].source.pool: cycle: follow -> pool sprinters -> sprint -> pool walkers -> follow");
}

TEST(Topology, RejectsASelfLoop) {
  const std::string text = replace_once(base(), "light = { start_distance = 5.0, sensing_radius = 10.0 }\n",
                                   "light = { start_distance = 5.0, sensing_radius = 10.0 }\n"
                                   "promotion = { pool = \"walkers\", best = 1 }\n");
  EXPECT_EQ(error_of(text), "t.toml:23:19: grounds[1].source.pool: cycle: follow -> pool walkers -> follow");
}

TEST(Topology, RejectsDuplicateNames) {
  const std::string text = replace_once(base(), "name = \"follow\"", "name = \"walk\"");
  EXPECT_EQ(error_of(text), "t.toml:20:8: grounds[1].name: ground \"walk\" is declared twice");
}

TEST(Topology, RejectsALightOutsideTheLightTask) {
  const std::string text = replace_once(base(), "replicas = 3\n", "replicas = 3\nlight = { start_distance = 5.0, sensing_radius = 10.0 }\n");
  EXPECT_EQ(error_of(text), "t.toml:17:9: grounds[0].light: only a light task has a light (task is \"walk\")");
}

// The base example's light line (line 28) with `extra` keys appended.
std::string with_light_keys(const std::string& extra) {
  return replace_once(base(), "light = { start_distance = 5.0, sensing_radius = 10.0 }",
                      "light = { start_distance = 5.0, sensing_radius = 10.0, " + extra + " }");
}

TEST(Topology, LightTrialsAndReadingsDefaultToTheSingleTrialReadings) {
  auto t = parse_topology(base(), "t.toml");
  ASSERT_TRUE(t.ok()) << t.status().message();
  const proto::LightSpec& l = t->grounds[1].spec.task.light;
  EXPECT_EQ(l.trials, 1);
  EXPECT_EQ(l.distance, proto::DistanceReading::kLog);
  EXPECT_EQ(l.alpha_range, proto::AlphaRange::kHalf);
  EXPECT_TRUE(l.beta_signed);
  EXPECT_TRUE(l.angles_beyond_radius);
}

TEST(Topology, LightTrialsAndReadingsAreRead) {
  auto t = parse_topology(
      with_light_keys("trials = 4, distance = \"inverse\", alpha_range = \"full\", beta_signed = false"), "t.toml");
  ASSERT_TRUE(t.ok()) << t.status().message();
  const proto::LightSpec& l = t->grounds[1].spec.task.light;
  EXPECT_EQ(l.trials, 4);
  EXPECT_EQ(l.distance, proto::DistanceReading::kInverse);
  EXPECT_EQ(l.alpha_range, proto::AlphaRange::kFull);
  EXPECT_FALSE(l.beta_signed);
  // The first values, written out, are the defaults.
  auto d = parse_topology(with_light_keys("trials = 1, distance = \"log\", alpha_range = \"half\", beta_signed = true"),
                          "t.toml");
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d->grounds[1].spec.task.light.trials, 1);
  EXPECT_EQ(d->grounds[1].spec.task.light.distance, proto::DistanceReading::kLog);
  EXPECT_EQ(d->grounds[1].spec.task.light.alpha_range, proto::AlphaRange::kHalf);
  EXPECT_TRUE(d->grounds[1].spec.task.light.beta_signed);
  auto most = parse_topology(with_light_keys("trials = 64"), "t.toml");
  ASSERT_TRUE(most.ok()) << most.status().message();
  EXPECT_EQ(most->grounds[1].spec.task.light.trials, 64);
}

TEST(Topology, BadLightTrialsAndReadingsAreNamedAtTheValue) {
  // Columns: "light = { start_distance = 5.0, sensing_radius = 10.0, " is 55
  // characters, so the appended key starts at column 56 and its value after
  // "key = ": column 56 + length(key) + 3 (distance 67, alpha_range and
  // beta_signed 70, trials 65).
  EXPECT_EQ(error_of(with_light_keys("distance = \"near\"")),
            "t.toml:28:67: grounds[1].light.distance: must be \"log\" or \"inverse\", got \"near\"");
  EXPECT_EQ(error_of(with_light_keys("distance = 1")),
            "t.toml:28:67: grounds[1].light.distance: must be a string, got an integer");
  EXPECT_EQ(error_of(with_light_keys("alpha_range = \"all\"")),
            "t.toml:28:70: grounds[1].light.alpha_range: must be \"half\" or \"full\", got \"all\"");
  EXPECT_EQ(error_of(with_light_keys("beta_signed = \"yes\"")),
            "t.toml:28:70: grounds[1].light.beta_signed: must be true or false, got a string");
  EXPECT_EQ(error_of(with_light_keys("trials = 65")), "t.toml:28:65: grounds[1].light.trials: must be in [1, 64], got 65");
  EXPECT_EQ(error_of(with_light_keys("trials = 0")), "t.toml:28:65: grounds[1].light.trials: must be in [1, 64], got 0");
  EXPECT_EQ(error_of(with_light_keys("trials = 2.5")),
            "t.toml:28:65: grounds[1].light.trials: must be an integer, got a float");
  EXPECT_EQ(error_of(with_light_keys("trails = 2")),
            "t.toml:28:56: grounds[1].light.trails: unknown key (allowed here: start_distance, height, "
            "sensing_radius, angles_beyond_radius, relocation_period, trials, distance, alpha_range, beta_signed)");
}

TEST(Topology, Tier2OperatorsAreWeightsOnly) {
  EXPECT_EQ(error_of(replace_once(base(), "vision = [\"svd\", \"sva\"]", "vision = [\"svd\"]\noperators = { crossover = 0.5 }")).substr(0, 45),
            "t.toml:25:15: grounds[1].operators.crossover:");
  auto t = parse_topology(replace_once(base(), "vision = [\"svd\", \"sva\"]", "operators = { weight_probability = 0.2 }"), "t.toml");
  ASSERT_TRUE(t.ok()) << t.status().message();
  EXPECT_DOUBLE_EQ(t->grounds[1].spec.operators.weights.probability, 0.2);
}

TEST(Topology, ReadsOptionalTables) {
  const std::string text = replace_once(base(), "replicas = 3\n",
                                   "replicas = 3\nround_size = 2\ntournament_size = 2\n"
                                   "operators = { mutation = 1.0, crossover = 0.0, graft = 0.0 }\n"
                                   "census = { min_moving_fraction = 0.25, max_topup_passes = 1 }\n"
                                   "budget = { max_parts = 8 }\nsettle = { max_seconds = 2 }\n");
  auto t = parse_topology(text, "t.toml");
  ASSERT_TRUE(t.ok()) << t.status().message();
  const GroundSpec& s = t->grounds[0].spec;
  EXPECT_EQ(s.round_size, 2);
  EXPECT_EQ(s.tournament_size, 2);
  EXPECT_DOUBLE_EQ(s.operators.p_crossover, 0.0);
  EXPECT_DOUBLE_EQ(s.census.min_moving_fraction, 0.25);
  EXPECT_EQ(s.census.max_topup_passes, 1);
  EXPECT_EQ(s.budget.max_parts, 8);
  EXPECT_DOUBLE_EQ(s.task.settle.max_s, 2.0);
  EXPECT_EQ(error_of(replace_once(text, "graft = 0.0", "graft = 0.0, mutation = 0.0")).substr(0, 6), "t.toml");
}

TEST(Topology, MinMembersAndThreshold) {
  std::string text = replace_once(base(), "name = \"walkers\"\n", "name = \"walkers\"\nmin_members = 3\n");
  text = replace_once(text, "best = 2 }", "threshold = 0.5 }");
  auto t = parse_topology(text, "t.toml");
  ASSERT_TRUE(t.ok()) << t.status().message();
  EXPECT_EQ(t->pools[0].min_members, 3);
  EXPECT_FALSE(t->grounds[0].promotion.best.has_value());
  EXPECT_DOUBLE_EQ(*t->grounds[0].promotion.threshold, 0.5);
}

TEST(Topology, UnreadableFileIsAnIoError) {
  auto t = load_topology_file("/nonexistent/x.toml");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.status().code(), Status::Code::kIoError);
}

}  // namespace
}  // namespace mg::coordinator
