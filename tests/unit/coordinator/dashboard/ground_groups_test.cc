// The dashboard's grouped view (coordinator/dashboard/ground_groups.h):
// medians, one state per group, grounds grouped by name with their sums
// and bests, and group curves (alignment, replicas that are behind,
// thinning to a bounded number of points).
#include "coordinator/dashboard/ground_groups.h"

#include <gtest/gtest.h>

namespace mg::coordinator {
namespace {

TEST(GroundGroups, MedianOfOddEvenAndNoValues) {
  EXPECT_FALSE(median_of({}).has_value());
  EXPECT_EQ(median_of({4.0}), std::optional<double>(4.0));
  EXPECT_EQ(median_of({3.0, 1.0, 2.0}), std::optional<double>(2.0));
  EXPECT_EQ(median_of({4.0, 1.0, 3.0, 2.0}), std::optional<double>(2.5));
  EXPECT_EQ(median_of({-1.0, 5.0}), std::optional<double>(2.0));
}

GroundGroup with_states(std::map<std::string, int> states) {
  GroundGroup g;
  g.states = std::move(states);
  return g;
}

TEST(GroundGroups, AGroupIsFinishedOnlyWhenEveryReplicaIs) {
  EXPECT_EQ(group_state(with_states({{"finished", 3}})), "finished");
  EXPECT_EQ(group_state(with_states({{"finished", 3}, {"running", 1}, {"failed", 1}})), "running");
  EXPECT_EQ(group_state(with_states({{"finished", 3}, {"waiting", 2}})), "waiting");
  EXPECT_EQ(group_state(with_states({{"finished", 3}, {"failed", 1}, {"cancelled", 1}})), "failed");
  EXPECT_EQ(group_state(with_states({{"finished", 3}, {"cancelled", 1}, {"running", 0}})), "cancelled");
}

GroundStatusRow ground(const std::string& name, int replica, const std::string& state, std::int64_t done,
                       std::optional<double> best) {
  GroundStatusRow g;
  g.id = 100 + replica;
  g.name = name;
  g.label = name + "#" + std::to_string(replica);
  g.replica = replica;
  g.tier = name == "walk" ? 1 : 2;
  g.task = name == "walk" ? "walk" : "light";
  g.state = state;
  g.tournaments_done = done;
  g.tournaments_total = 10;
  g.evaluations = done * 2;
  g.best = best;
  if (name != "walk") {
    g.source_pool = "seeds";
    g.seed_individual = SeedIndividual{7, "walk#0", "seeds"};
  } else {
    g.promotion_pool = "seeds";
  }
  return g;
}

TEST(GroundGroups, GroupsByNameInFirstInstanceOrderWithSumsBestAndMedian) {
  ExperimentStatus e;
  e.grounds = {ground("walk", 0, "finished", 10, 2.0), ground("walk", 1, "finished", 10, 5.0),
               ground("follow", 0, "running", 4, 1.0), ground("follow", 1, "waiting", 0, std::nullopt),
               ground("follow", 2, "running", 6, 3.0), ground("follow", 3, "failed", 2, 8.0)};
  e.promotions = {{11, 1, "walk#0", "seeds", 0, 2.0}, {12, 1, "walk#1", "seeds", 0, 5.0},
                  {13, 2, "walk#1", "seeds", 1, 4.0}};
  const std::vector<GroundGroup> groups = group_grounds(e);
  ASSERT_EQ(groups.size(), 2u);

  const GroundGroup& walk = groups[0];
  EXPECT_EQ(walk.name, "walk");
  EXPECT_EQ(walk.members, (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(walk.tier, 1);
  EXPECT_EQ(walk.promotion_pool, "seeds");
  EXPECT_EQ(walk.states.at("finished"), 2);
  EXPECT_EQ(walk.states.at("running"), 0);
  EXPECT_EQ(walk.states.size(), 5u) << "every state is listed, counted or not";
  EXPECT_EQ(walk.tournaments_done, 20);
  EXPECT_EQ(walk.tournaments_total, 20);
  EXPECT_EQ(walk.evaluations, 40);
  EXPECT_EQ(walk.promotions, 3);
  EXPECT_EQ(walk.best, 5.0);
  EXPECT_EQ(walk.best_label, "walk#1");
  EXPECT_EQ(walk.median, 3.5);
  EXPECT_EQ(group_state(walk), "finished");

  const GroundGroup& follow = groups[1];
  EXPECT_EQ(follow.members, (std::vector<std::size_t>{2, 3, 4, 5}));
  EXPECT_EQ(follow.states.at("running"), 2);
  EXPECT_EQ(follow.states.at("waiting"), 1);
  EXPECT_EQ(follow.states.at("failed"), 1);
  EXPECT_EQ(follow.tournaments_done, 12);
  EXPECT_EQ(follow.with_best, 3) << "the waiting replica has no best yet";
  EXPECT_EQ(follow.best, 8.0);
  EXPECT_EQ(follow.best_label, "follow#3");
  EXPECT_EQ(follow.median, 3.0);
  EXPECT_EQ(follow.seeded, 4);
  EXPECT_EQ(follow.promotions, 0);
  EXPECT_EQ(follow.source_pool, "seeds");
  EXPECT_EQ(group_state(follow), "running");
}

TEST(GroundGroups, InterleavedNamesStillMakeOneGroupEach) {
  ExperimentStatus e;
  e.grounds = {ground("walk", 0, "running", 1, 1.0), ground("follow", 0, "running", 1, 1.0),
               ground("walk", 1, "running", 1, 3.0)};
  const auto groups = group_grounds(e);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_EQ(groups[0].members, (std::vector<std::size_t>{0, 2}));
  EXPECT_EQ(groups[0].median, 2.0);
  EXPECT_TRUE(group_grounds(ExperimentStatus{}).empty());
}

CurvePoint point(std::int64_t t, std::optional<double> best, std::optional<double> mean) {
  CurvePoint p;
  p.tournaments = t;
  p.evaluated = 4;
  p.valid = best ? 4 : 0;
  p.best = best;
  p.mean = mean;
  return p;
}

TEST(GroundGroups, GroupCurveSummarisesTheReplicasThatReachedEachPoint) {
  const std::vector<std::vector<CurvePoint>> curves = {
      {point(0, 1.0, 0.5), point(2, 2.0, 1.0), point(4, 3.0, 1.5)},
      {point(0, 3.0, 1.5), point(2, std::nullopt, std::nullopt)},  // behind, and nothing valid at 2
      {point(0, 2.0, 1.0), point(2, 4.0, 2.0), point(4, 5.0, 2.5)},
      {}};  // not started
  const std::vector<GroupCurvePoint> c = group_curve(curves);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].tournaments, 0);
  EXPECT_EQ(c[0].replicas, 3);
  EXPECT_EQ(c[0].valid, 3);
  EXPECT_EQ(c[0].best_min, 1.0);
  EXPECT_EQ(c[0].best_median, 2.0);
  EXPECT_EQ(c[0].best_max, 3.0);
  EXPECT_EQ(c[0].mean_median, 1.0);
  EXPECT_EQ(c[1].tournaments, 2);
  EXPECT_EQ(c[1].replicas, 3);
  EXPECT_EQ(c[1].valid, 2);
  EXPECT_EQ(c[1].best_median, 3.0);
  EXPECT_EQ(c[2].tournaments, 4);
  EXPECT_EQ(c[2].replicas, 2);
  EXPECT_EQ(c[2].best_min, 3.0);
  EXPECT_EQ(c[2].best_max, 5.0);

  const auto none = group_curve({{point(0, std::nullopt, std::nullopt)}});
  ASSERT_EQ(none.size(), 1u);
  EXPECT_EQ(none[0].replicas, 1);
  EXPECT_EQ(none[0].valid, 0);
  EXPECT_FALSE(none[0].best_median.has_value());
  EXPECT_FALSE(none[0].best_min.has_value());
  EXPECT_TRUE(group_curve({}).empty());
}

TEST(GroundGroups, LongGroupCurvesAreThinnedEvenlyKeepingTheEnds) {
  for (const std::int64_t n : {2, 10, 399, 400, 401, 1000, 3001}) {
    std::vector<CurvePoint> curve;
    for (std::int64_t t = 0; t < n; ++t) curve.push_back(point(t * 3, static_cast<double>(t), 0.0));
    const auto c = group_curve({curve, curve});
    ASSERT_FALSE(c.empty());
    EXPECT_LE(c.size(), kMaxGroupCurvePoints) << n;
    if (static_cast<std::size_t>(n) <= kMaxGroupCurvePoints) {
      EXPECT_EQ(c.size(), static_cast<std::size_t>(n)) << n << ": short curves are whole";
    } else {
      EXPECT_EQ(c.size(), kMaxGroupCurvePoints) << n;
      // Evenly: neighbouring points are never more than one step apart
      // beyond the even spacing.
      const std::int64_t spacing = 3 * ((n - 1) / static_cast<std::int64_t>(kMaxGroupCurvePoints - 1));
      for (std::size_t i = 1; i < c.size(); ++i) {
        EXPECT_LE(c[i].tournaments - c[i - 1].tournaments, spacing + 3) << n;
      }
    }
    EXPECT_EQ(c.front().tournaments, 0) << n;
    EXPECT_EQ(c.back().tournaments, (n - 1) * 3) << n;
    for (std::size_t i = 1; i < c.size(); ++i) EXPECT_LT(c[i - 1].tournaments, c[i].tournaments) << n;
    for (const GroupCurvePoint& p : c) EXPECT_EQ(p.replicas, 2);
  }
  const std::vector<CurvePoint> four = {point(0, 1.0, 1.0), point(5, 1.0, 1.0), point(7, 1.0, 1.0), point(9, 1.0, 1.0)};
  const auto two = group_curve({four}, 2);
  ASSERT_EQ(two.size(), 2u);
  EXPECT_EQ(two.front().tournaments, 0);
  EXPECT_EQ(two.back().tournaments, 9);
  const auto three = group_curve({four}, 3);
  ASSERT_EQ(three.size(), 3u);
  EXPECT_EQ(three.front().tournaments, 0);
  EXPECT_EQ(three.back().tournaments, 9);
}

}  // namespace
}  // namespace mg::coordinator
