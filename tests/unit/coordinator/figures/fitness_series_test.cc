// Grouping grounds into panels, step-wise values on a common grid, and the
// envelope and mean over runs, on hand-made grounds and curves.
#include "coordinator/figures/fitness_series.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace mg::coordinator {
namespace {

GroundRow ground(std::int64_t id, const std::string& name, int replica, int tier, const std::string& task,
                 const std::string& vision = "", std::int64_t total = 24) {
  GroundRow g;
  g.id = id;
  g.name = name;
  g.replica = replica;
  g.label = name + "#" + std::to_string(replica);
  g.tier = tier;
  g.task = task;
  auto list = parse_vision_list(vision);
  EXPECT_TRUE(list.ok()) << list.status().message();
  if (list.ok()) g.vision = *list;
  g.tournaments_total = total;
  return g;
}

CurvePoint point(std::int64_t t, std::optional<double> best, std::optional<double> mean) {
  CurvePoint p;
  p.tournaments = t;
  p.best = best;
  p.mean = mean;
  return p;
}

// The shape of a small study: two walking replicas, then two vision
// settings with replicas, one of them split over two ground names.
std::vector<GroundRow> study_grounds() {
  return {ground(1, "walk", 1, 1, "walk"),          ground(2, "walk", 2, 1, "walk"),
          ground(3, "da", 1, 2, "light", "svd,sva"), ground(4, "da", 2, 2, "light", "svd,sva"),
          ground(5, "ab", 1, 2, "light", "sva,svaz"), ground(6, "da-more", 1, 2, "light", "svd,sva", 30)};
}

TEST(FitnessSeries, AutoGroupingIsVisionWithTier2AndGroundWithout) {
  EXPECT_EQ(resolve_grouping(study_grounds(), PlotGrouping::kAuto), PlotGrouping::kVision);
  EXPECT_EQ(resolve_grouping({ground(1, "walk", 1, 1, "walk")}, PlotGrouping::kAuto), PlotGrouping::kGround);
  EXPECT_EQ(resolve_grouping(study_grounds(), PlotGrouping::kGround), PlotGrouping::kGround);
}

TEST(FitnessSeries, ByVisionOnePanelPerTier2SettingAndTier1LeftOut) {
  auto panels = group_grounds(study_grounds(), PlotGrouping::kVision);
  ASSERT_TRUE(panels.ok()) << panels.status().message();
  ASSERT_EQ(panels->size(), 2u);
  const FitnessPanel& da = (*panels)[0];
  EXPECT_EQ(da.key, "light|sva,svd");  // canonical order, as given "svd,sva"
  EXPECT_EQ(da.title, "signed distance + alpha");
  EXPECT_EQ(da.task, "light");
  EXPECT_EQ(da.tournaments_total, 30);  // the largest target of its grounds
  ASSERT_EQ(da.runs.size(), 3u);        // both "da" replicas and "da-more"
  EXPECT_EQ(da.runs[0].ground_id, 3);
  EXPECT_EQ(da.runs[1].ground_id, 4);
  EXPECT_EQ(da.runs[2].ground_id, 6);
  EXPECT_EQ(da.runs[2].label, "da-more#1");
  const FitnessPanel& ab = (*panels)[1];
  EXPECT_EQ(ab.title, "alpha + beta");
  ASSERT_EQ(ab.runs.size(), 1u);
  EXPECT_EQ(ab.runs[0].ground_id, 5);
}

TEST(FitnessSeries, ByGroundOnePanelPerNameWithItsReplicas) {
  auto panels = group_grounds(study_grounds(), PlotGrouping::kGround);
  ASSERT_TRUE(panels.ok());
  ASSERT_EQ(panels->size(), 4u);
  EXPECT_EQ((*panels)[0].key, "walk");
  EXPECT_EQ((*panels)[0].title, "walk (tier 1, walk)");
  EXPECT_EQ((*panels)[0].runs.size(), 2u);
  EXPECT_EQ((*panels)[1].key, "da");
  EXPECT_EQ((*panels)[1].runs.size(), 2u);
  EXPECT_EQ((*panels)[2].key, "ab");
  EXPECT_EQ((*panels)[3].key, "da-more");
}

TEST(FitnessSeries, VisionPanelsNameTheTaskWhenTier2HasSeveral) {
  std::vector<GroundRow> g = {ground(1, "l", 1, 2, "light", "svd"), ground(2, "w", 1, 2, "walk", "svd")};
  auto panels = group_grounds(g, PlotGrouping::kVision);
  ASSERT_TRUE(panels.ok());
  ASSERT_EQ(panels->size(), 2u);  // same vision, different tasks: separate panels
  EXPECT_EQ((*panels)[0].title, "signed distance (light)");
  EXPECT_EQ((*panels)[1].title, "signed distance (walk)");
}

TEST(FitnessSeries, NothingToPlotIsAnInputError) {
  auto none = group_grounds({}, PlotGrouping::kGround);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().code(), Status::Code::kInvalidArgument);
  auto tier1 = group_grounds({ground(1, "walk", 1, 1, "walk")}, PlotGrouping::kVision);
  ASSERT_FALSE(tier1.ok());
  EXPECT_EQ(tier1.status().code(), Status::Code::kInvalidArgument);
  EXPECT_NE(tier1.status().message().find("--by ground"), std::string::npos) << tier1.status().message();
}

TEST(FitnessSeries, VisionTitlesAndUnits) {
  using V = VisionNeuron;
  EXPECT_EQ(vision_title({V::kSva, V::kSvd, V::kSvaz}), "signed distance + alpha + beta");
  EXPECT_EQ(vision_title({V::kSvd, V::kSvaz}), "signed distance + beta");
  EXPECT_EQ(vision_title({}), "no vision");
  EXPECT_EQ(vision_title({V::kSva, V::kSvd}), "signed distance + alpha");  // the study's order
  EXPECT_EQ(vision_title({V::kSvaz}), "beta");
  EXPECT_EQ(fitness_unit("walk"), "m");
  EXPECT_EQ(fitness_unit("jump"), "m");
  EXPECT_EQ(fitness_unit("light"), "m/s");
  EXPECT_EQ(fitness_unit("swim"), "");
}

TEST(FitnessSeries, ValueAtHoldsTheLastPointAndIsEmptyOutsideTheRun) {
  FitnessRun run{1, "a#1", {point(0, 1.0, 0.5), point(2, 3.0, 1.5), point(6, std::nullopt, std::nullopt),
                            point(8, 4.0, 2.0)}};
  EXPECT_EQ(value_at(run, FitnessMeasure::kBest, 0), 1.0);
  EXPECT_EQ(value_at(run, FitnessMeasure::kBest, 1), 1.0);
  EXPECT_EQ(value_at(run, FitnessMeasure::kBest, 2), 3.0);
  EXPECT_EQ(value_at(run, FitnessMeasure::kMean, 5), 1.5);
  EXPECT_EQ(value_at(run, FitnessMeasure::kBest, 6), std::nullopt);  // no valid individual then
  EXPECT_EQ(value_at(run, FitnessMeasure::kBest, 7), std::nullopt);
  EXPECT_EQ(value_at(run, FitnessMeasure::kMean, 8), 2.0);
  EXPECT_EQ(value_at(run, FitnessMeasure::kBest, 9), std::nullopt);   // past its last point
  EXPECT_EQ(value_at(run, FitnessMeasure::kBest, -1), std::nullopt);  // before its first
  EXPECT_EQ(value_at(FitnessRun{}, FitnessMeasure::kBest, 0), std::nullopt);
}

TEST(FitnessSeries, CommonGridIsTheSortedUnion) {
  std::vector<FitnessRun> runs = {{1, "a", {point(0, 1, 1), point(4, 1, 1), point(8, 1, 1)}},
                                  {2, "b", {point(0, 1, 1), point(3, 1, 1)}},
                                  {3, "c", {}}};
  EXPECT_EQ(common_grid(runs), (std::vector<std::int64_t>{0, 3, 4, 8}));
}

TEST(FitnessSeries, EnvelopeAndMeanOverTheRunsThatHaveAValue) {
  // a: 0 -> 1, 4 -> 3, 8 -> 5;  b: 0 -> 2, 3 -> 6 (ends at 3);  c: 0 -> 0, 4 -> none, 8 -> 1.
  std::vector<FitnessRun> runs = {
      {1, "a", {point(0, 1.0, 0.5), point(4, 3.0, 1.0), point(8, 5.0, 2.0)}},
      {2, "b", {point(0, 2.0, 1.0), point(3, 6.0, 3.0)}},
      {3, "c", {point(0, 0.0, 0.0), point(4, std::nullopt, std::nullopt), point(8, 1.0, 0.5)}}};
  const Envelope best = envelope(runs, FitnessMeasure::kBest);
  ASSERT_EQ(best.tournaments, (std::vector<std::int64_t>{0, 3, 4, 8}));
  EXPECT_EQ(best.runs, (std::vector<int>{3, 3, 1, 2}));
  // t=0: {1,2,0}; t=3: a holds 1, b is 6, c holds 0; t=4: only a (b ended,
  // c has no valid individual); t=8: a 5, c 1.
  EXPECT_EQ(best.min, (std::vector<double>{0.0, 0.0, 3.0, 1.0}));
  EXPECT_EQ(best.max, (std::vector<double>{2.0, 6.0, 3.0, 5.0}));
  EXPECT_DOUBLE_EQ(best.mean[0], 1.0);
  EXPECT_DOUBLE_EQ(best.mean[1], 7.0 / 3.0);
  EXPECT_DOUBLE_EQ(best.mean[2], 3.0);
  EXPECT_DOUBLE_EQ(best.mean[3], 3.0);
  const Envelope mean = envelope(runs, FitnessMeasure::kMean);
  EXPECT_EQ(mean.min, (std::vector<double>{0.0, 0.0, 1.0, 0.5}));
  EXPECT_EQ(mean.max, (std::vector<double>{1.0, 3.0, 1.0, 2.0}));
  EXPECT_DOUBLE_EQ(mean.mean[1], 3.5 / 3.0);
  EXPECT_DOUBLE_EQ(mean.mean[3], 1.25);
}

TEST(FitnessSeries, EnvelopeWithoutAnyValueHasNoRuns) {
  std::vector<FitnessRun> runs = {{1, "a", {point(0, std::nullopt, std::nullopt)}}, {2, "b", {}}};
  const Envelope e = envelope(runs, FitnessMeasure::kBest);
  EXPECT_EQ(e.tournaments, (std::vector<std::int64_t>{0}));
  EXPECT_EQ(e.runs, (std::vector<int>{0}));
  EXPECT_TRUE(envelope({}, FitnessMeasure::kMean).tournaments.empty());
}

TEST(FitnessSeries, NonFiniteStoredValuesCountAsNoValue) {
  const double inf = std::numeric_limits<double>::infinity();
  FitnessRun run{1, "a", {point(0, std::nan(""), 1.0), point(2, 2.0, inf)}};
  EXPECT_EQ(stored_value(run.points[0], FitnessMeasure::kBest), std::nullopt);
  EXPECT_EQ(stored_value(run.points[0], FitnessMeasure::kMean), 1.0);
  EXPECT_EQ(value_at(run, FitnessMeasure::kMean, 3), std::nullopt);
  const Envelope e = envelope({run}, FitnessMeasure::kBest);
  EXPECT_EQ(e.runs, (std::vector<int>{0, 1}));
  FitnessPanel panel{"a", "a", "light", 2, {run}};
  const auto range = value_range({panel}, "m/s");
  ASSERT_TRUE(range.has_value());
  EXPECT_EQ(range->lo, 1.0);
  EXPECT_EQ(range->hi, 2.0);
}

TEST(FitnessSeries, ValueRangeIsSharedByPanelsOfOneUnit) {
  FitnessPanel walk{"walk", "walk", "walk", 8, {{1, "w", {point(0, 4.0, -1.0), point(8, 9.0, 2.0)}}}};
  FitnessPanel light1{"a", "a", "light", 8, {{2, "a", {point(0, 0.2, 0.1)}}}};
  FitnessPanel light2{"b", "b", "light", 8, {{3, "b", {point(0, 0.7, -0.3), point(2, std::nullopt, 0.0)}}}};
  const std::vector<FitnessPanel> panels = {walk, light1, light2};
  const auto m = value_range(panels, "m");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->lo, -1.0);
  EXPECT_EQ(m->hi, 9.0);
  const auto ms = value_range(panels, "m/s");
  ASSERT_TRUE(ms.has_value());
  EXPECT_EQ(ms->lo, -0.3);
  EXPECT_EQ(ms->hi, 0.7);
  EXPECT_FALSE(value_range(panels, "").has_value());
  EXPECT_EQ(runs_with_points(light2), 1);
  EXPECT_EQ(runs_with_points(FitnessPanel{"x", "x", "light", 0, {{4, "x", {}}}}), 0);
}

}  // namespace
}  // namespace mg::coordinator
