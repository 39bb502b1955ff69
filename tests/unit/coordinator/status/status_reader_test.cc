// DdsStatusReader on its own DDS domain (loopback configuration): the
// coordinator's ground statuses and promotion events and a worker's status,
// written by real writers, become a cluster StatusReport; a worker that
// leaves is no longer alive; malformed samples are counted, not trusted.
#include <cstdlib>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "coordinator/transport/dds_coordinator_transport.h"
#include "coordinator/transport/dds_status_reader.h"
#include "proto/idl/dds_handle.h"
#include "proto/idl/wire.h"

namespace mg::coordinator {
namespace {

constexpr std::uint32_t kDomain = 185;  // this test's own domain id

class StatusReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string uri = std::string("file://") + MG_SOURCE_DIR +
                            "/deploy/dds/loopback.xml,<Discovery><Tag>mg-status-reader-" + std::to_string(getpid()) +
                            "</Tag></Discovery>";
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  }
};

// Polls the reader until `cond(report)` holds or about 10 s passed.
template <typename Cond>
StatusReport wait_report(DdsStatusReader& reader, Cond cond) {
  StatusReport r;
  for (int i = 0; i < 100; ++i) {
    EXPECT_TRUE(reader.update(std::chrono::milliseconds(100)).is_ok());
    r = reader.report();
    if (cond(r)) break;
  }
  return r;
}

proto::GroundStatus ground(const std::string& label, proto::GroundState state, std::int64_t done, std::int32_t valid) {
  proto::GroundStatus g;
  g.experiment = 4;
  g.experiment_name = "live";
  g.ground = label;
  g.state = state;
  g.tournaments = done;
  g.tournaments_total = 10;
  g.evaluated = 8;
  g.valid = valid;
  g.best = 2.5;
  g.mean = 1.25;
  return g;
}

TEST_F(StatusReaderTest, AssemblesGroundsPromotionsAndWorkers) {
  auto coordinator = DdsCoordinatorTransport::create(kDomain);
  ASSERT_TRUE(coordinator.ok()) << coordinator.status().message();
  // Published before the reader exists: TRANSIENT_LOCAL brings them.
  ASSERT_TRUE((*coordinator)->publish_ground_status(ground("walk#0", proto::GroundState::kFinished, 10, 8)).is_ok());
  ASSERT_TRUE((*coordinator)->publish_ground_status(ground("follow", proto::GroundState::kRunning, 3, 0)).is_ok());
  proto::PromotionEvent ev;
  ev.experiment = 4;
  ev.pool = "walkers";
  ev.ground = "walk#0";
  ev.creatures.push_back({41, 2.5, {1, 2, 3}});
  ev.creatures.push_back({17, 2.0, {4, 5, 6}});
  ASSERT_TRUE((*coordinator)->publish_promotion(ev).is_ok());

  // A worker's status writer, as the worker service makes it.
  auto participant = proto::dds::make_entity(dds_create_participant(kDomain, nullptr, nullptr), "participant");
  ASSERT_TRUE(participant.ok());
  const dds_entity_t topic =
      dds_create_topic(participant->get(), &mg_idl_WorkerStatus_desc, proto::kWorkerStatusTopic, nullptr, nullptr);
  ASSERT_GT(topic, 0);
  proto::dds::Qos qos;
  proto::dds::set_status_qos(qos);
  const dds_entity_t writer = dds_create_writer(participant->get(), topic, qos.get(), nullptr);
  ASSERT_GT(writer, 0);
  proto::WorkerStatus w;
  w.worker_id = "w1.host.42.abcd";
  w.name = "w1";
  w.host = "host";
  w.pid = 42;
  w.version = "0.1.0";
  w.processes = 1;
  w.capacity = 2;
  w.free_capacity = 1;
  w.in_hand = {7};
  w.creatures_done = 100;
  {
    const proto::wire::WorkerStatusView view(w);
    ASSERT_EQ(dds_write(writer, view.sample()), DDS_RETCODE_OK);
  }

  auto reader = DdsStatusReader::create(kDomain);
  ASSERT_TRUE(reader.ok()) << reader.status().message();
  StatusReport r = wait_report(**reader, [](const StatusReport& x) {
    return !x.workers.empty() && !x.experiments.empty() && x.experiments[0].grounds.size() == 2 &&
           !x.experiments[0].promotions.empty();
  });
  EXPECT_EQ(r.source, "cluster");
  EXPECT_FALSE(r.database.has_value());
  ASSERT_EQ(r.experiments.size(), 1u);
  const ExperimentStatus& e = r.experiments[0];
  EXPECT_EQ(e.id, 4);
  EXPECT_EQ(e.name, "live");
  EXPECT_EQ(e.status, "running");  // follow is running
  ASSERT_EQ(e.grounds.size(), 2u);
  // By label: follow, walk#0.
  EXPECT_EQ(e.grounds[0].label, "follow");
  EXPECT_EQ(e.grounds[0].state, "running");
  EXPECT_FALSE(e.grounds[0].best.has_value());  // nothing valid yet
  EXPECT_FALSE(e.grounds[0].tier.has_value());
  EXPECT_EQ(e.grounds[1].label, "walk#0");
  EXPECT_EQ(e.grounds[1].name, "walk");
  EXPECT_EQ(e.grounds[1].replica, 0);
  EXPECT_EQ(e.grounds[1].tournaments_done, 10);
  EXPECT_EQ(e.grounds[1].best, std::optional<double>(2.5));
  EXPECT_EQ(e.grounds[1].promotion_pool, std::optional<std::string>("walkers"));
  ASSERT_EQ(e.promotions.size(), 2u);
  EXPECT_EQ(e.promotions[0].individual, 41);
  EXPECT_EQ(e.promotions[0].rank, 0);
  EXPECT_EQ(e.promotions[1].individual, 17);
  EXPECT_EQ(e.promotions[1].rank, 1);
  EXPECT_FALSE(e.promotions[0].number.has_value());
  ASSERT_EQ(e.pools.size(), 1u);
  EXPECT_EQ(e.pools[0].members.size(), 2u);
  ASSERT_EQ(r.workers.size(), 1u);
  EXPECT_EQ(r.workers[0].name, "w1");
  EXPECT_EQ(r.workers[0].id, std::optional<std::string>("w1.host.42.abcd"));
  EXPECT_EQ(r.workers[0].alive, std::optional<bool>(true));
  EXPECT_EQ(r.workers[0].busy, std::optional<bool>(true));
  EXPECT_EQ(r.workers[0].evaluations, 100);

  // The worker does 50 more creatures: a rate over the time listened.
  w.creatures_done = 150;
  w.in_hand.clear();
  {
    const proto::wire::WorkerStatusView view(w);
    ASSERT_EQ(dds_write(writer, view.sample()), DDS_RETCODE_OK);
  }
  r = wait_report(**reader, [](const StatusReport& x) {
    return !x.workers.empty() && x.workers[0].evaluations == 150 && x.workers[0].evaluations_per_s.has_value();
  });
  ASSERT_EQ(r.workers.size(), 1u);
  EXPECT_EQ(r.workers[0].busy, std::optional<bool>(false));
  ASSERT_TRUE(r.workers[0].evaluations_per_s.has_value());
  EXPECT_GT(*r.workers[0].evaluations_per_s, 0.0);
  EXPECT_LE(*r.workers[0].evaluations_per_s, 50.0 / 0.5);

  // The follow ground ends: the experiment is derived finished.
  ASSERT_TRUE((*coordinator)->publish_ground_status(ground("follow", proto::GroundState::kFinished, 10, 8)).is_ok());
  r = wait_report(**reader, [](const StatusReport& x) { return x.experiments.at(0).status == "finished"; });
  EXPECT_EQ(r.experiments.at(0).status, "finished");
  EXPECT_TRUE(all_ended(r));

  // The worker leaves cleanly (disposes its instance): not alive.
  {
    const proto::wire::WorkerStatusView view(w);
    ASSERT_EQ(dds_writedispose(writer, view.sample()), DDS_RETCODE_OK);
  }
  r = wait_report(**reader, [](const StatusReport& x) { return x.workers.at(0).alive == std::optional<bool>(false); });
  EXPECT_EQ(r.workers.at(0).alive, std::optional<bool>(false));
  EXPECT_EQ(r.workers.at(0).evaluations, 150);  // its last status is kept

  // A worker whose writer goes away without a word (killed): not alive.
  const dds_entity_t second = dds_create_writer(participant->get(), topic, qos.get(), nullptr);
  ASSERT_GT(second, 0);
  proto::WorkerStatus x = w;
  x.worker_id = "x.host.43.ef01";
  x.name = "x";
  {
    const proto::wire::WorkerStatusView view(x);
    ASSERT_EQ(dds_write(second, view.sample()), DDS_RETCODE_OK);
  }
  r = wait_report(**reader, [](const StatusReport& y) { return y.workers.size() == 2; });
  ASSERT_EQ(r.workers.size(), 2u);
  EXPECT_EQ(r.workers[1].name, "x");
  EXPECT_EQ(r.workers[1].alive, std::optional<bool>(true));
  ASSERT_EQ(dds_delete(second), DDS_RETCODE_OK);
  r = wait_report(**reader, [](const StatusReport& y) { return y.workers.at(1).alive == std::optional<bool>(false); });
  EXPECT_EQ(r.workers.at(1).alive, std::optional<bool>(false));
  EXPECT_EQ((*reader)->rejected(), 0u);
}

TEST_F(StatusReaderTest, MalformedSamplesAreCountedAndSkipped) {
  auto participant = proto::dds::make_entity(dds_create_participant(kDomain + 1, nullptr, nullptr), "participant");
  ASSERT_TRUE(participant.ok());
  const dds_entity_t topic =
      dds_create_topic(participant->get(), &mg_idl_GroundStatus_desc, proto::kGroundStatusTopic, nullptr, nullptr);
  ASSERT_GT(topic, 0);
  proto::dds::Qos qos;
  proto::dds::set_status_qos(qos);
  const dds_entity_t writer = dds_create_writer(participant->get(), topic, qos.get(), nullptr);
  ASSERT_GT(writer, 0);
  auto reader = DdsStatusReader::create(kDomain + 1);
  ASSERT_TRUE(reader.ok()) << reader.status().message();

  proto::GroundStatus bad = ground("walk", proto::GroundState::kRunning, 1, 1);
  proto::wire::GroundStatusView view(bad);
  mg_idl_GroundStatus sample = *view.sample();
  sample.state = 9;  // no such state
  for (int i = 0; i < 100 && (*reader)->rejected() == 0; ++i) {
    ASSERT_EQ(dds_write(writer, &sample), DDS_RETCODE_OK);
    ASSERT_TRUE((*reader)->update(std::chrono::milliseconds(100)).is_ok());
  }
  EXPECT_GE((*reader)->rejected(), 1u);
  EXPECT_TRUE((*reader)->report().experiments.empty());
}

}  // namespace
}  // namespace mg::coordinator
