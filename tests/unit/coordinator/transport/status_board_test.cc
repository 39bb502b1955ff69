// The StatusBoard behind `morphogrid status` / `watch` on a cluster: what a
// report holds after the messages the status topics carry.
#include <gtest/gtest.h>

#include "coordinator/status/status_text.h"
#include "coordinator/transport/status_board.h"

namespace mg::coordinator {
namespace {

constexpr std::int64_t kNow = 1'700'000'000'000'000'000;

proto::GroundStatus ground(const std::string& label, proto::GroundState state) {
  proto::GroundStatus g;
  g.experiment = 3;
  g.ground = label;
  g.experiment_name = "study";
  g.state = state;
  g.tournaments = 4;
  g.tournaments_total = 10;
  g.evaluated = 6;
  g.valid = 5;
  g.best = 2.0;
  g.mean = 1.0;
  return g;
}

TEST(StatusBoard, AssemblesGroundsAndTheirPromotions) {
  StatusBoard b;
  b.ground(ground("walk#1", proto::GroundState::kFinished));
  b.ground(ground("light", proto::GroundState::kRunning));
  b.promotion({3, "walkers", "walk#1", {{11, 2.0, {1}}, {12, 1.5, {1}}}});
  const StatusReport r = b.report(kNow);
  ASSERT_EQ(r.experiments.size(), 1u);
  const ExperimentStatus& e = r.experiments[0];
  EXPECT_EQ(e.name, "study");
  EXPECT_EQ(e.status, "running");
  ASSERT_EQ(e.grounds.size(), 2u);
  const GroundStatusRow& walk = e.grounds[1].label == "walk#1" ? e.grounds[1] : e.grounds[0];
  EXPECT_EQ(walk.name, "walk");
  EXPECT_EQ(walk.replica, 1);
  EXPECT_EQ(walk.promotion_pool, "walkers");
  ASSERT_EQ(e.pools.size(), 1u);
  EXPECT_EQ(e.pools[0].members.size(), 2u);
  EXPECT_EQ(e.promotions.size(), 2u);
}

TEST(StatusBoard, AWorkerWhoseInstanceGoesIsShownDead) {
  StatusBoard b;
  proto::WorkerStatus w;
  w.worker_id = "w.h.1.01";
  w.name = "w";
  w.creatures_done = 10;
  b.worker(w, 7, kNow, kNow);
  ASSERT_EQ(b.report(kNow).workers.size(), 1u);
  EXPECT_EQ(b.report(kNow).workers[0].alive, true);
  b.worker_gone(7);
  EXPECT_EQ(b.report(kNow).workers[0].alive, false);
  EXPECT_EQ(b.report(kNow).workers[0].last_seen, "2023-11-14T22:13:20.000Z");
}

TEST(StatusBoard, ACoordinatorThatLeftIsForgotten) {
  StatusBoard b;
  proto::CoordinatorStatus c;
  c.session = 0xab;
  c.host = "h";
  b.coordinator(c);
  ASSERT_EQ(b.report(kNow).coordinators.size(), 1u);
  EXPECT_EQ(b.report(kNow).coordinators[0].session, "00000000000000ab");
  b.coordinator_gone(0xab);
  EXPECT_TRUE(b.report(kNow).coordinators.empty());
}

TEST(StatusBoard, ACoordinatorsRejectedMessagesAreShownByKindInTextAndJson) {
  StatusBoard b;
  proto::CoordinatorStatus c;
  c.session = 0xab;
  c.host = "node0";
  c.pid = 17;
  c.rejected = {{"worker_status", "protocol", 2}, {"batch_result", "late", 5}, {"cancel", "unknown_experiment", 1}};
  b.coordinator(c);
  const StatusReport r = b.report(kNow);
  const std::string text = status_text(r);
  EXPECT_NE(text.find("messages rejected"), std::string::npos) << text;
  // The coordinators table has the sum; the rejected table one line per kind.
  EXPECT_NE(text.find("rejected messages"), std::string::npos) << text;
  EXPECT_NE(text.find("  node0:17     off       -        0            0        0          0             8\n"),
            std::string::npos) << text;
  for (const char* line : {"node0:17     worker_status  protocol            2",
                           "node0:17     batch_result   late                5",
                           "node0:17     cancel         unknown_experiment  1"}) {
    EXPECT_NE(text.find(line), std::string::npos) << line << "\n" << text;
  }
  const nlohmann::json j = status_json(r);
  const nlohmann::json& rejected = j["coordinators"][0]["rejected"];
  ASSERT_EQ(rejected.size(), 3u);
  EXPECT_EQ(rejected[1], (nlohmann::json{{"message", "batch_result"}, {"kind", "late"}, {"count", 5}}));
}

TEST(StatusBoard, ACoordinatorWithoutRejectionsHasNoRejectedTable) {
  StatusBoard b;
  proto::CoordinatorStatus c;
  c.session = 0xab;
  c.host = "node0";
  b.coordinator(c);
  const std::string text = status_text(b.report(kNow));
  EXPECT_NE(text.find("messages rejected"), std::string::npos) << text;
  EXPECT_EQ(text.find("rejected messages"), std::string::npos) << text;
}

}  // namespace
}  // namespace mg::coordinator
