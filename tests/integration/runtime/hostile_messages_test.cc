// Hostile messages against a real `morphogrid coordinator --serve --http`
// on the loopback DDS configuration (domain 148): worker statuses and batch
// results that are malformed, oversized, of another protocol or of another
// session, and submissions that do not parse or have no request id, all
// written by this test's own DDS writers, and a cancel of an unknown
// experiment from `morphogrid cancel`.
// Every one is refused and counted by message type and kind, the same
// counts reach the dashboard (/api/status "rejected") and `morphogrid
// status` (the coordinator's status topic), and the coordinator's log has
// one line per kind, however many of that kind came.
//
// Every wait is for state: a writer matched, a count reached, a process
// ended; each has a deadline only a fault reaches.
#include <httplib.h>
#include <signal.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <dds/dds.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "coordinator/transport/dds_submission.h"
#include "proto/idl/dds_handle.h"
#include "proto/idl/submission.h"
#include "proto/idl/wire.h"
#include "tests/integration/runtime/child_process.h"
#include "worker/transport/dds_worker_transport.h"

namespace mg::testing {
namespace {

using nlohmann::json;
namespace dds = proto::dds;

constexpr int kDomain = 148;
constexpr double kDeadline = 90.0;  // generous: a loaded 2-core machine

enum class Qos { kEvent, kRequest };

// A writer of `desc` on `topic` that has matched the coordinator's reader.
dds_entity_t matched_writer(dds_entity_t participant, const dds_topic_descriptor_t* desc, const char* topic, Qos kind) {
  const dds_entity_t t = dds_create_topic(participant, desc, topic, nullptr, nullptr);
  EXPECT_GT(t, 0) << dds_strretcode(t);
  dds::Qos qos;
  if (kind == Qos::kEvent) {
    dds::set_event_qos(qos);
  } else {  // as dds_submission.cc's requests
    dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_durability(qos.get(), DDS_DURABILITY_VOLATILE);
  }
  const dds_entity_t w = dds_create_writer(participant, t, qos.get(), nullptr);
  EXPECT_GT(w, 0) << dds_strretcode(w);
  EXPECT_TRUE(wait_for([&] {
    dds_publication_matched_status_t s{};
    return dds_get_publication_matched_status(w, &s) == DDS_RETCODE_OK && s.current_count > 0;
  }, kDeadline)) << "the coordinator's reader of " << topic << " never matched";
  return w;
}

proto::BatchResult stray_result(std::uint64_t batch_id) {
  proto::BatchResult r;
  r.worker_id = "stray.nowhere.1.0000000000000001";
  r.session = 1;  // not the coordinator's (a random 64-bit nonce)
  r.batch_id = batch_id;
  r.attempt = 1;
  r.ok = true;
  return r;
}

// A worker transport (status writer, batch reader) that published one
// status as `name` of `protocol`; nullptr (and a test failure) when it
// could not.
std::unique_ptr<worker::DdsWorkerTransport> announce(const std::string& name, std::uint32_t protocol) {
  proto::WorkerStatus s;
  static int announced = 0;
  s.worker_id = name + ".host.1.00000000000000" + std::to_string(10 + announced++);
  s.name = name;
  s.host = "host";
  s.protocol = protocol;
  s.capacity = 1;
  auto t = worker::DdsWorkerTransport::create(s.worker_id, kDomain);
  EXPECT_TRUE(t.ok()) << t.status().to_string();
  if (!t.ok()) return nullptr;
  const Status published = (*t)->publish_status(s);
  EXPECT_TRUE(published.is_ok()) << published.to_string();
  return published.is_ok() ? std::move(t).value() : nullptr;
}

const json kExpected = json::parse(R"([
  {"message": "worker_status", "kind": "malformed", "count": 1},
  {"message": "worker_status", "kind": "protocol", "count": 1},
  {"message": "batch_result", "kind": "malformed", "count": 1},
  {"message": "batch_result", "kind": "oversized", "count": 1},
  {"message": "batch_result", "kind": "protocol", "count": 1},
  {"message": "batch_result", "kind": "foreign_session", "count": 3},
  {"message": "submission", "kind": "no_request_id", "count": 1},
  {"message": "submission", "kind": "invalid_topology", "count": 2},
  {"message": "cancel", "kind": "unknown_experiment", "count": 1}
])");

TEST(HostileMessages, AreRefusedCountedByKindInStatusAndDashboardAndLoggedOncePerKind) {
  const TestDir tmp("hostile");
  const std::string& dir = tmp.path();
  const std::string domain = std::to_string(kDomain);
  Child coordinator({"coordinator", "--db", dir + "/c.db", "--domain", domain, "--serve", "--http", "127.0.0.1:0",
                     "--sync", "normal"},
                    dir, "coordinator");
  const std::string url = dashboard_url(coordinator, kDeadline);
  ASSERT_FALSE(url.empty()) << coordinator.err();
  httplib::Client http("127.0.0.1", port_of(url));

  setenv("CYCLONEDDS_URI", loopback_config_uri().c_str(), 1);
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(kDomain), nullptr, nullptr);
  ASSERT_GT(participant, 0) << dds_strretcode(participant);
  const dds::Entity owner(participant);
  const dds_entity_t results = matched_writer(participant, &mg_idl_BatchResult_desc, proto::kBatchResultTopic, Qos::kEvent);
  for (std::uint64_t id = 1; id <= 3; ++id) {
    // The view points into the result's strings: the result outlives it.
    const proto::BatchResult stray = stray_result(id);
    const proto::wire::BatchResultView v(stray);
    ASSERT_EQ(dds_write(results, v.sample()), DDS_RETCODE_OK);
  }
  proto::BatchResult newer = stray_result(4);
  newer.protocol = proto::kRuntimeProtocol + 1;
  proto::BatchResult huge = stray_result(5);
  huge.creatures.resize(proto::kMaxBatchCreatures + 1);
  proto::BatchResult garbled = stray_result(6);
  garbled.ok = false;
  garbled.error = "\xff\xfe not text";
  for (const proto::BatchResult& r : {newer, huge, garbled}) {
    const proto::wire::BatchResultView v(r);
    ASSERT_EQ(dds_write(results, v.sample()), DDS_RETCODE_OK);
  }

  // Worker statuses: one whose name holds a separator, one of a newer
  // protocol (from a worker with a batch reader, so the coordinator's link
  // to it matches and the scheduler sees it).
  auto bad_name = announce("a,b", proto::kRuntimeProtocol);
  auto old = announce("old", proto::kRuntimeProtocol + 1);
  ASSERT_TRUE(bad_name && old);

  // Submissions written here (`morphogrid submit` checks a topology before
  // sending it): two that do not parse, one without a request id.
  const dds_entity_t submissions =
      matched_writer(participant, &mg_idl_Submission_desc, coordinator::kSubmissionTopic, Qos::kRequest);
  for (const char* id : {"hostile-1", "hostile-2", ""}) {
    mg_idl_Submission request{};
    request.request_id = const_cast<char*>(id);
    request.submitter = const_cast<char*>("hostile@test");
    request.topology_name = const_cast<char*>("bad.toml");
    request.topology = const_cast<char*>("[experiment]\nname = 3\n");
    ASSERT_EQ(dds_write(submissions, &request), DDS_RETCODE_OK);
  }
  // A cancel through the real client, which gets the refusal as its reply.
  const CliResult c = run_cli({"cancel", "99", "--domain", domain, "--timeout", "60"}, loopback_cli());
  EXPECT_NE(c.status, 0) << c.out << c.err;
  EXPECT_NE(c.err.find("no experiment with id 99"), std::string::npos) << c.err;

  json rejected;
  EXPECT_TRUE(wait_for([&] {
    const auto r = http.Get("/api/status");
    if (!r || r->status != 200) return false;
    rejected = json::parse(r->body, nullptr, false).value("rejected", json());
    return rejected == kExpected;
  }, kDeadline)) << "dashboard: " << rejected.dump() << "\n" << coordinator.err();

  json heard;
  EXPECT_TRUE(wait_for([&] {
    const CliResult s = run_cli({"status", "--domain", domain, "--json", "--wait", "1"}, loopback_cli());
    const json j = json::parse(s.out, nullptr, false);
    if (j.is_discarded() || !j.contains("coordinators") || j["coordinators"].size() != 1) return false;
    heard = j["coordinators"][0].value("rejected", json());
    return heard == kExpected;
  }, kDeadline)) << "status: " << heard.dump();
  const CliResult text = run_cli({"status", "--domain", domain, "--wait", "1"}, loopback_cli());
  EXPECT_NE(text.out.find("batch_result   foreign_session     3"), std::string::npos) << text.out;

  const std::string log = coordinator.err();
  for (const json& k : kExpected) {
    const std::string line =
        "rejected " + k["message"].get<std::string>() + " (" + k["kind"].get<std::string>() + ")";
    EXPECT_EQ(lines_with(log, line).size(), 1u) << line << "\n" << log;
  }
  EXPECT_EQ(lines_with(log, "further rejections of this kind are counted, not logged").size(), kExpected.size());
  EXPECT_EQ(lines_with(log, "rejected batch_result (oversized): creatures: 4097 results, more than 4096").size(), 1u)
      << log;

  coordinator.signal(SIGTERM);
  const auto exit_status = coordinator.wait(kDeadline);
  EXPECT_TRUE(exit_status == std::optional<int>(0) || exit_status == std::optional<int>(130)) << coordinator.err();
}

}  // namespace
}  // namespace mg::testing
