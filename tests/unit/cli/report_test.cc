// The pure parts of `morphogrid report` (cli/report.h) on hand-made rows:
// grouping of light grounds by name, the choice of a run's assessment, the
// paired design, losses in the rank samples, the measure of a comparison,
// the families of comparisons and Holm across them.
#include "cli/report.h"

#include <sstream>

#include "cli/report_output.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace mg::cli::report {
namespace {

using coordinator::AssessmentRow;
using coordinator::GroundRow;
using coordinator::GroundStage;
using coordinator::VisionNeuron;

GroundRow ground(std::int64_t id, const std::string& name, int tier, const std::string& task, int replica,
                 GroundStage stage = GroundStage::kFinished) {
  GroundRow g;
  g.id = id;
  g.name = name;
  g.label = name + "#" + std::to_string(replica);
  g.tier = tier;
  g.task = task;
  g.replica = replica;
  g.status = stage;
  if (tier == 2) g.vision = {VisionNeuron::kSva};
  return g;
}

coordinator::Topology topology_of(std::vector<std::tuple<std::string, bool, std::string>> defs) {
  coordinator::Topology t;
  for (const auto& [name, paired, pool] : defs) {
    coordinator::GroundDef d;
    d.name = name;
    d.paired = paired;
    d.source_pool = pool;
    t.grounds.push_back(d);
  }
  return t;
}

TEST(ReportGrouping, LightGroundsGroupByNameTierTwoSettingsTierOneBaselines) {
  const std::vector<GroundRow> rows = {ground(1, "walk", 1, "walk", 0), ground(2, "follow", 2, "light", 1),
                                       ground(3, "follow", 2, "light", 0), ground(4, "direct", 1, "light", 0),
                                       ground(5, "other", 2, "light", 0)};
  const auto topo = topology_of({{"walk", false, ""}, {"follow", true, "walkers"}, {"direct", false, ""},
                                 {"other", false, "walkers"}});
  auto groups = group_light_grounds(rows, topo);
  ASSERT_TRUE(groups.ok()) << groups.status().message();
  ASSERT_EQ(groups->size(), 3u);
  EXPECT_EQ((*groups)[0].name, "follow");
  EXPECT_EQ((*groups)[0].kind, GroupKind::kSetting);
  EXPECT_TRUE((*groups)[0].paired);
  EXPECT_EQ((*groups)[0].source_pool, "walkers");
  ASSERT_EQ((*groups)[0].runs.size(), 2u);
  EXPECT_EQ((*groups)[0].runs[0].ground_id, 3);  // by replica
  EXPECT_EQ((*groups)[1].name, "direct");
  EXPECT_EQ((*groups)[1].kind, GroupKind::kBaseline);
  EXPECT_EQ(group_label((*groups)[1]), "direct (tier 1)");
  EXPECT_EQ(group_label((*groups)[0]), "follow (sva)");
  EXPECT_FALSE((*groups)[2].paired);
}

TEST(ReportGrouping, AnExperimentWithoutLightGroundsIsRefused) {
  auto groups = group_light_grounds({ground(1, "walk", 1, "walk", 0)}, topology_of({{"walk", false, ""}}));
  ASSERT_FALSE(groups.ok());
  EXPECT_NE(groups.status().message().find("no light-following grounds"), std::string::npos);
}

TEST(ReportGrouping, GroupsSelectsByNameInFileOrderAndNamesWhatIsUnknown) {
  const std::vector<GroundRow> rows = {ground(1, "a", 2, "light", 0), ground(2, "b", 2, "light", 0),
                                       ground(3, "c", 2, "light", 0), ground(4, "direct", 1, "light", 0)};
  const auto topo = topology_of({{"a", true, "p"}, {"b", true, "p"}, {"c", true, "p"}, {"direct", false, ""}});
  auto all = group_light_grounds(rows, topo);
  ASSERT_TRUE(all.ok()) << all.status().message();
  auto some = select_groups(*all, {"direct", "a"});
  ASSERT_TRUE(some.ok()) << some.status().message();
  ASSERT_EQ(some->size(), 2u);
  EXPECT_EQ((*some)[0].name, "a");
  EXPECT_EQ((*some)[1].name, "direct");
  EXPECT_EQ(select_groups(*all, {})->size(), 4u);
  auto unknown = select_groups(*all, {"a", "walk"});
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().message(),
            "--groups: no light-following ground named \"walk\" (there are: a, b, c, direct)");
  auto twice = select_groups(*all, {"b", "b"});
  ASSERT_FALSE(twice.ok());
  EXPECT_EQ(twice.status().message(), "--groups: \"b\" is given twice");
}

AssessmentRow row(std::int64_t ground, std::uint64_t individual, double tournament, int placements,
                  const std::string& at, std::uint64_t seed, double mean) {
  AssessmentRow a;
  a.ground_id = ground;
  a.individual = individual;
  a.tournament_fitness = tournament;
  a.placements = placements;
  a.assessed_at = at;
  a.seed = seed;
  a.mean = mean;
  return a;
}

TEST(ReportAssessment, MostPlacementsThenLatestThenHigherSeed) {
  const std::vector<AssessmentRow> rows = {row(1, 5, 0.3, 10, "2026-01-02T00:00:00Z", 1, 1.0),
                                           row(1, 5, 0.3, 20, "2026-01-01T00:00:00Z", 1, 2.0),
                                           row(1, 5, 0.3, 20, "2026-01-03T00:00:00Z", 1, 3.0),
                                           row(1, 5, 0.3, 20, "2026-01-03T00:00:00Z", 4, 4.0),
                                           row(2, 9, 0.3, 50, "2026-01-09T00:00:00Z", 1, 9.0)};
  const auto a = select_assessment(rows, 1);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->mean, 4.0);
  EXPECT_EQ(a->candidates, 4);
  EXPECT_FALSE(select_assessment(rows, 3));
}

TEST(ReportAssessment, OfSeveralIndividualsTheFittestInTheTournaments) {
  const std::vector<AssessmentRow> rows = {row(1, 5, 0.3, 50, "2026-01-09T00:00:00Z", 1, 1.0),
                                           row(1, 7, 0.8, 5, "2026-01-01T00:00:00Z", 1, 2.0),
                                           row(1, 8, 0.8, 5, "2026-01-01T00:00:00Z", 1, 3.0)};
  const auto a = select_assessment(rows, 1);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->individual, 7u);  // ties of fitness: the lower number
}

Group group(const std::string& name, GroupKind kind, bool paired, const std::string& pool,
            std::vector<std::optional<double>> best, std::vector<GroundStage> stages = {}) {
  Group g;
  g.name = name;
  g.kind = kind;
  g.tier = kind == GroupKind::kSetting ? 2 : 1;
  g.paired = paired;
  g.source_pool = pool;
  for (std::size_t i = 0; i < best.size(); ++i) {
    report::Run r;
    r.ground_id = static_cast<std::int64_t>(i + 1);
    r.replica = static_cast<int>(i);
    r.stage = i < stages.size() ? stages[i] : GroundStage::kFinished;
    r.final_best = best[i];
    g.runs.push_back(r);
  }
  return g;
}

TEST(ReportDesign, PairedOnlyForPairedSettingsOfOnePoolWithEqualReplicas) {
  const Group a = group("a", GroupKind::kSetting, true, "p", {1, 2, 3});
  EXPECT_TRUE(paired_design(a, group("b", GroupKind::kSetting, true, "p", {1, 2, 3})));
  EXPECT_FALSE(paired_design(a, group("b", GroupKind::kSetting, false, "p", {1, 2, 3})));
  EXPECT_FALSE(paired_design(a, group("b", GroupKind::kSetting, true, "q", {1, 2, 3})));
  EXPECT_FALSE(paired_design(a, group("b", GroupKind::kSetting, true, "p", {1, 2})));
  EXPECT_FALSE(paired_design(a, group("b", GroupKind::kBaseline, true, "p", {1, 2, 3})));
}

TEST(ReportSample, FailedRunsAndRunsWithoutValueAreLossesUnfinishedAreLeftOut) {
  const Group g = group("a", GroupKind::kSetting, false, "p", {1.0, 2.0, std::nullopt, 4.0, 5.0},
                        {GroundStage::kFinished, GroundStage::kFailed, GroundStage::kFinished,
                         GroundStage::kRunning, GroundStage::kCancelled});
  const RankSample s = rank_sample(g, Measure::kFinalBest);
  EXPECT_EQ(s.values, (std::vector<double>{1.0}));
  EXPECT_EQ(s.losses, 3);
  const auto all = s.with_losses();
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[3], -std::numeric_limits<double>::infinity());
  const Counts c = count_runs(g);
  EXPECT_EQ(c.finished, 2);
  EXPECT_EQ(c.failed, 2);
  EXPECT_EQ(c.unfinished, 1);
}

TEST(ReportMeasure, AssessmentWhenEveryFinishedRunOfBothIsAssessed) {
  Group a = group("a", GroupKind::kSetting, false, "p", {1, 2});
  Group b = group("b", GroupKind::kSetting, false, "p", {1, 2}, {GroundStage::kFinished, GroundStage::kFailed});
  for (report::Run& r : a.runs) r.assessment = RunAssessment{1, 5, 5, 1, 0.5, "t", 1};
  b.runs[0].assessment = RunAssessment{1, 5, 5, 1, 0.25, "t", 1};
  EXPECT_EQ(choose_measure(a, b).first, Measure::kAssessment);  // b's failed run needs none
  a.runs[1].assessment.reset();
  const auto [m, why] = choose_measure(a, b);
  EXPECT_EQ(m, Measure::kFinalBest);
  EXPECT_EQ(why, "a: 1 of 2 finished runs assessed");
}

TEST(ReportCompute, FamiliesOfPairsAndBaselinesEachHolmAdjusted) {
  std::vector<Group> groups = {group("a", GroupKind::kSetting, true, "p", {1, 2, 3, 4, 5}),
                               group("b", GroupKind::kSetting, true, "p", {6, 7, 8, 9, 10}),
                               group("c", GroupKind::kSetting, false, "p", {1, 2, 3, 4, 4.5}),
                               group("base", GroupKind::kBaseline, false, "", {0, 0.1, 0.2})};
  ReportOptions o;
  o.resamples = 500;
  o.seed = 3;
  auto r = compute_report({}, "x.db", groups, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  ASSERT_EQ(r->setting_pairs.size(), 3u);
  ASSERT_EQ(r->baseline_comparisons.size(), 3u);
  std::vector<double> p;
  for (const Comparison& c : r->setting_pairs) {
    EXPECT_EQ(c.paired.has_value(), c.a == 0 && c.b == 1);
    p.push_back(c.independent.mann_whitney->p_value);
  }
  const auto holm = *analysis::holm_adjust(p);
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(*r->setting_pairs[i].independent.p_holm, holm[i]);
  // One paired pair: its Holm p is its own.
  EXPECT_EQ(*r->setting_pairs[0].paired->p_holm, r->setting_pairs[0].paired->wilcoxon->p_value);
  EXPECT_EQ(r->setting_pairs[0].independent.a12, 0.0);
  EXPECT_EQ(r->baseline_comparisons[0].b, 3u);
  o.level = 1.0;
  EXPECT_FALSE(compute_report({}, "x.db", groups, o).ok());
}

TEST(ReportText, LongGroupNamesAreKeyedSoEveryLineFitsHundredColumns) {
  std::vector<Group> groups = {
      group("follow-d-svd-sva-svaz-no-angles-beyond", GroupKind::kSetting, true, "p", {1, 2, 3}),
      group("follow-c-svd-svaz-no-angles-beyond", GroupKind::kSetting, true, "p", {2, 3, 4}),
      group("direct-with-a-long-name", GroupKind::kBaseline, false, "", {0, 1, std::nullopt},
            {GroundStage::kFinished, GroundStage::kFinished, GroundStage::kFailed})};
  for (Group& g : groups) g.vision = {VisionNeuron::kSva, VisionNeuron::kSvd, VisionNeuron::kSvaz};
  ReportOptions o;
  o.resamples = 200;
  auto r = compute_report({}, "x.db", groups, o);
  ASSERT_TRUE(r.ok()) << r.status().message();
  const std::string text = report_text(*r);
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) EXPECT_LE(line.size(), 100u) << line;
  EXPECT_NE(text.find("  G1   follow-d-svd-sva-svaz-no-angles-beyond\n"), std::string::npos) << text;
  EXPECT_NE(text.find("G1 vs G2"), std::string::npos);
  EXPECT_NE(text.find("G2 vs G3"), std::string::npos);
  // Short names are shown as they are.
  groups.resize(2);
  groups[0].name = "a";
  groups[1].name = "b";
  const std::string short_text = report_text(*compute_report({}, "x.db", groups, o));
  EXPECT_NE(short_text.find("a vs b"), std::string::npos);
  EXPECT_EQ(short_text.find("G1"), std::string::npos);
}

}  // namespace
}  // namespace mg::cli::report
