// The study files of experiments/ (docs/study.md): they parse, have the
// structure the study needs (four vision settings paired on one pool of
// seeds, tournaments of 3 in rounds of 3, the direct-evolution baseline at
// the budget of one seed's Tier-1 run plus one Tier-2 run), and the
// evaluation count each file's header states is the one its grounds give.
#include <cstdint>
#include <map>
#include <regex>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "coordinator/topology/topology.h"
#include "tests/support/test_data.h"

namespace mg::coordinator {
namespace {

// Nominal simulated evaluations of one run: the census, then three per
// tournament, each `trials` light placements.
std::int64_t run_evaluations(const GroundDef& g) {
  const int trials = g.spec.task.kind == proto::TaskKind::kLight ? g.spec.task.light.trials : 1;
  return (g.spec.population + g.spec.tournaments * g.spec.tournament_size) * trials;
}

Topology load(const std::string& name) {
  auto t = load_topology_file(mg::testing::source_dir() + "/experiments/" + name);
  EXPECT_TRUE(t.ok()) << t.status().message();
  return t.ok() ? std::move(t).value() : Topology{};
}

// The "in all N" of the file's header comment.
std::int64_t stated_total(const Topology& t) {
  std::smatch m;
  const std::string text = t.text;
  const std::string flat = std::regex_replace(text, std::regex("\n# ?"), " ");
  EXPECT_TRUE(std::regex_search(flat, m, std::regex("in all ([0-9,]+)"))) << t.file;
  return m.empty() ? -1 : std::stoll(std::regex_replace(m[1].str(), std::regex(","), ""));
}

struct Shape {
  std::int64_t evaluations = 0;
  int seeds = 0;  // pool members once Tier 1 is done
  std::map<std::string, const GroundDef*> main_settings;  // vision list -> its main ground
  const GroundDef* direct = nullptr;
};

Shape shape_of(const Topology& t) {
  Shape s;
  for (const GroundDef& g : t.grounds) {
    s.evaluations += run_evaluations(g) * g.replicas;
    if (g.tier == 1 && g.promotion.best) s.seeds += *g.promotion.best * g.replicas;
    if (g.tier == 1 && g.spec.task.kind == proto::TaskKind::kLight) s.direct = &g;
    const bool main = g.tier == 2 && std::regex_match(g.name, std::regex("follow-[a-d](-(svd|sva|svaz))+"));
    if (main) s.main_settings[format_vision_list(g.spec.vision)] = &g;
  }
  return s;
}

void expect_study_shape(const Topology& t, int seeds, int runs, int population) {
  const Shape s = shape_of(t);
  EXPECT_EQ(s.evaluations, stated_total(t)) << t.file;
  EXPECT_EQ(s.seeds, seeds);
  EXPECT_EQ(s.main_settings.size(), 4u);
  const std::set<std::string> settings = {"sva,svd", "sva,svaz", "svd,svaz", "sva,svd,svaz"};
  for (const auto& [vision, g] : s.main_settings) {
    EXPECT_EQ(settings.count(vision), 1u) << vision;
    EXPECT_EQ(g->replicas, runs) << g->name;
    EXPECT_EQ(g->spec.population, population) << g->name;
    EXPECT_GE(g->spec.tournaments, 300) << g->name;
    EXPECT_EQ(g->spec.tournament_size, 3) << g->name;
    EXPECT_EQ(g->spec.round_size, 3) << g->name;
  }
  for (const GroundDef& g : t.grounds) {
    if (g.tier == 2) {
      EXPECT_TRUE(g.paired && g.source_pool == "seeds") << g.name;
    }
  }
  // The direct baseline: every vision neuron, as many runs, and the budget
  // of one Tier-1 run plus one main Tier-2 run.
  ASSERT_NE(s.direct, nullptr);
  EXPECT_EQ(s.direct->replicas, runs);
  EXPECT_EQ(format_vision_list(s.direct->spec.vision), "sva,svd,svaz");
  const GroundDef* walk = nullptr;
  for (const GroundDef& g : t.grounds) {
    if (g.name == "walk") walk = &g;
  }
  ASSERT_NE(walk, nullptr);
  EXPECT_EQ(run_evaluations(*s.direct), run_evaluations(*walk) + run_evaluations(*s.main_settings.begin()->second));
}

TEST(StudyFiles, TheFullStudyHasTheOriginalsShapeAndItsStatedBudget) {
  expect_study_shape(load("vision-study.toml"), 41, 115, 300);
}

TEST(StudyFiles, TheSmallStudyHasTheSameShapeReducedAndItsAblations) {
  const Topology t = load("vision-study-small.toml");
  expect_study_shape(t, 12, 6, 60);
  // Each ablation on every setting it can affect, paired with runs 0-2.
  std::map<std::string, int> ablations;
  for (const GroundDef& g : t.grounds) {
    if (g.tier != 2 || std::regex_match(g.name, std::regex("follow-[a-d](-(svd|sva|svaz))+"))) continue;
    std::smatch m;
    ASSERT_TRUE(std::regex_match(g.name, m, std::regex("follow-[a-d](?:-(?:svd|sva|svaz))+-([a-z0-9-]+)")))
        << g.name;
    ++ablations[m[1].str()];
    EXPECT_EQ(g.replicas, 3) << g.name;
    const proto::LightSpec& light = g.spec.task.light;
    const std::string tag = m[1].str();
    if (tag == "inverse") {
      EXPECT_EQ(light.distance, proto::DistanceReading::kInverse) << g.name;
    }
    if (tag == "alpha-full") {
      EXPECT_EQ(light.alpha_range, proto::AlphaRange::kFull) << g.name;
    }
    if (tag == "beta-unsigned") {
      EXPECT_FALSE(light.beta_signed) << g.name;
    }
    if (tag == "no-angles-beyond") {
      EXPECT_FALSE(light.angles_beyond_radius) << g.name;
    }
    if (tag == "rounds-10") {
      EXPECT_EQ(effective_round_size(g.spec), 10) << g.name;
    }
    if (tag == "trials-3") {
      EXPECT_EQ(light.trials, 3) << g.name;
    }
  }
  EXPECT_EQ(ablations, (std::map<std::string, int>{{"inverse", 3}, {"alpha-full", 3}, {"beta-unsigned", 3},
                                                   {"no-angles-beyond", 4}, {"rounds-10", 4}, {"trials-3", 4}}));
}

}  // namespace
}  // namespace mg::coordinator
