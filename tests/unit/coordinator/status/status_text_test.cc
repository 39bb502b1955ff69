// The text forms of a status report: tables, progress bars, the changes
// `watch` prints, and its screen.
#include <gtest/gtest.h>

#include "coordinator/status/status.h"
#include "coordinator/status/status_text.h"

namespace mg::coordinator {
namespace {

StatusReport report_with(const std::string& walk_state, std::int64_t done, bool promoted) {
  StatusReport r;
  r.source = "database";
  r.database = "x.db";
  ExperimentStatus e;
  e.id = 3;
  e.name = "demo";
  e.status = walk_state == "finished" ? "finished" : "running";
  GroundStatusRow walk;
  walk.name = "walk";
  walk.label = "walk";
  walk.tier = 1;
  walk.task = "walk";
  walk.vision = VisionList{};
  walk.state = walk_state;
  walk.tournaments_done = done;
  walk.tournaments_total = 40;
  walk.best = 1.5;
  walk.mean = 0.25;
  walk.promotion_pool = "walkers";
  e.grounds.push_back(walk);
  GroundStatusRow follow;
  follow.name = "follow";
  follow.label = "follow#1";
  follow.replica = 1;
  follow.tier = 2;
  follow.task = "light";
  follow.vision = VisionList{VisionNeuron::kSvd, VisionNeuron::kSvaz};
  follow.state = promoted ? "running" : "waiting";
  follow.tournaments_total = 30;
  if (promoted) follow.seed_individual = SeedIndividual{311, "walk", "walkers"};
  e.grounds.push_back(follow);
  PoolStatus pool{"walkers", {}};
  if (promoted) {
    pool.members.push_back({311, "walk", 0, 1.5});
    e.promotions.push_back({311, 77, "walk", "walkers", 0, 1.5});
  }
  e.pools.push_back(pool);
  r.experiments.push_back(e);
  WorkerStatusRow w;
  w.name = "local";
  w.evaluations = 120;
  w.last_seen = "2026-12-13T11:19:24.806Z";
  r.workers.push_back(w);
  return r;
}

TEST(StatusText, TablesNameEveryGroundSeedPromotionAndWorker) {
  const std::string text = status_text(report_with("finished", 40, true));
  for (const char* needle : {"experiment 3 \"demo\": finished", "tier 1", "tier 2", "walk ", "follow#1", "40/40",
                             "0/30", "1.5000", "0.2500", "#311 of walk (walkers)", "walkers: 1 members", "promotions: 1",
                             "local", "120", "svd,svaz"}) {
    EXPECT_NE(text.find(needle), std::string::npos) << needle << "\n" << text;
  }
  // Unknown values are "?", missing fitness "-".
  EXPECT_NE(text.find("  ?  "), std::string::npos) << text;  // the worker's alive/busy from a database
}

TEST(StatusText, ProgressBarFillsInProportion) {
  EXPECT_EQ(progress_bar(0, 10, 10), "[----------]   0%");
  EXPECT_EQ(progress_bar(5, 10, 10), "[#####-----]  50%");
  EXPECT_EQ(progress_bar(10, 10, 4), "[####] 100%");
  EXPECT_EQ(progress_bar(12, 10, 4), "[####] 100%");  // clamped
  EXPECT_EQ(progress_bar(3, 0, 4), "[----]   0%");
  EXPECT_EQ(progress_bar(-3, 10, 4), "[----]   0%");
}

TEST(StatusText, ChangesAreNewPromotionsStateChangesAndEndedExperiments) {
  const StatusReport empty;
  const StatusReport running = report_with("running", 12, false);
  const StatusReport done = report_with("finished", 40, true);

  // The first view: every ground appears.
  auto first = status_changes(empty, running);
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].text, "[demo] walk: running, 12/40 tournaments, best 1.5000");
  EXPECT_EQ(first[1].text, "[demo] follow#1: waiting, 0/30 tournaments, best -");

  // Progress alone is no change.
  EXPECT_TRUE(status_changes(running, report_with("running", 20, false)).empty());

  auto later = status_changes(running, done);
  ASSERT_EQ(later.size(), 4u);
  EXPECT_EQ(later[0].kind, StatusChange::Kind::kGround);
  EXPECT_EQ(later[0].text, "[demo] walk: running -> finished, 40/40 tournaments, best 1.5000");
  EXPECT_EQ(later[1].text, "[demo] follow#1: waiting -> running, 0/30 tournaments, best -");
  EXPECT_EQ(later[2].kind, StatusChange::Kind::kPromotion);
  EXPECT_EQ(later[2].text, "promotion [demo] walk -> pool walkers: individual #311 rank 0 fitness 1.5000");
  EXPECT_EQ(later[3].kind, StatusChange::Kind::kExperiment);
  EXPECT_EQ(later[3].text, "[demo] experiment finished");

  // Seen once, a promotion is not new again.
  EXPECT_TRUE(status_changes(done, done).empty());
}

TEST(StatusText, WatchScreenShowsBarsAndMarksNewPromotions) {
  const std::deque<std::string> recent = {"old one", "new one"};
  const std::string screen = watch_screen(report_with("running", 20, true), recent, 1, 100);
  EXPECT_NE(screen.find("walk"), std::string::npos);
  EXPECT_NE(screen.find("follow#1"), std::string::npos);
  EXPECT_NE(screen.find("[##########"), std::string::npos) << screen;  // half of the walk bar
  EXPECT_NE(screen.find(" 50%"), std::string::npos) << screen;
  EXPECT_NE(screen.find("      old one"), std::string::npos) << screen;
  EXPECT_NE(screen.find("  NEW new one"), std::string::npos) << screen;
  EXPECT_EQ(screen.find("NEW old one"), std::string::npos) << screen;
  // Narrow terminals still get a bar, and no line is longer than needed.
  const std::string narrow = watch_screen(report_with("running", 20, true), {}, 0, 10);
  EXPECT_NE(narrow.find("(none yet)"), std::string::npos);
  EXPECT_NE(narrow.find("[#####-----]"), std::string::npos) << narrow;
}

}  // namespace
}  // namespace mg::coordinator
