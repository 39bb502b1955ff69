// The parts of `morphogrid run` that need no processes: the embedded DDS
// configuration against deploy/dds/loopback.xml, the session's domain and
// tag, the live-workers snapshot over a scheduler, and the ETA text.
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "cli/progress.h"
#include "coordinator/scheduler/scheduler.h"
#include "coordinator/service/live_workers.h"
#include "coordinator/service/local_workers.h"

namespace mg::cli {
namespace {

using coordinator::kRunDomainCount;
using coordinator::kRunFirstDomain;
using coordinator::LiveWorkers;
using coordinator::LocalSession;
using coordinator::loopback_dds_config;
using coordinator::make_local_session;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The XML without comments, the <?xml?> declaration and blank space
// between elements.
std::string normalized(std::string xml) {
  xml = std::regex_replace(xml, std::regex("<!--[\\s\\S]*?-->"), "");
  xml = std::regex_replace(xml, std::regex("<\\?xml[^>]*\\?>"), "");
  xml = std::regex_replace(xml, std::regex(">\\s+<"), "><");
  xml = std::regex_replace(xml, std::regex("^\\s+|\\s+$"), "");
  return xml;
}

TEST(RunConfig, EmbeddedDdsConfigurationIsTheLoopbackFilePlusATag) {
  const std::string file = read_file(std::string(MG_SOURCE_DIR) + "/deploy/dds/loopback.xml");
  ASSERT_FALSE(file.empty());
  const std::string embedded = loopback_dds_config("mg-run-0123456789abcdef");
  const std::string tag = "<Tag>mg-run-0123456789abcdef</Tag>";
  const std::size_t at = normalized(embedded).find(tag);
  ASSERT_NE(at, std::string::npos) << embedded;
  std::string without = normalized(embedded);
  without.erase(at, tag.size());
  EXPECT_EQ(without, normalized(file));
  // The tag sits in <Discovery>, and nothing but loopback is named.
  EXPECT_NE(normalized(embedded).find("<Discovery>" + tag), std::string::npos);
  EXPECT_NE(embedded.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
}

TEST(RunConfig, SessionsGetDomainsInTheDocumentedRangeAndTheirOwnTag) {
  std::set<std::uint32_t> domains;
  std::set<std::string> tags;
  for (std::uint64_t s = 0; s < 200; ++s) {
    const LocalSession session = make_local_session(s * 0x9E3779B97F4A7C15ULL);
    EXPECT_GE(session.domain, kRunFirstDomain);
    EXPECT_LT(session.domain, kRunFirstDomain + kRunDomainCount);
    EXPECT_TRUE(std::regex_match(session.tag, std::regex("mg-run-[0-9a-f]{16}"))) << session.tag;
    EXPECT_NE(session.config.find("<Tag>" + session.tag + "</Tag>"), std::string::npos);
    domains.insert(session.domain);
    tags.insert(session.tag);
  }
  EXPECT_EQ(tags.size(), 200u);
  EXPECT_EQ(domains.size(), kRunDomainCount);  // every id of the range is used
}

proto::WorkerStatus status(const std::string& id, const std::string& name, std::uint64_t done,
                           std::vector<std::uint64_t> in_hand = {}) {
  proto::WorkerStatus s;
  s.worker_id = id;
  s.name = name;
  s.processes = 1;
  s.capacity = 2;
  s.free_capacity = static_cast<std::uint32_t>(2 - in_hand.size());
  s.in_hand = std::move(in_hand);
  s.creatures_done = done;
  return s;
}

TEST(LiveWorkers, ReportsAliveBusyEvaluationsAndRateOverTheWindow) {
  coordinator::Scheduler scheduler({});
  LiveWorkers live;
  const auto t0 = std::chrono::steady_clock::time_point{} + std::chrono::hours(1);
  scheduler.worker_status(status("a-1", "local-1", 0), t0);
  scheduler.worker_status(status("b-1", "local-2", 10), t0);
  live.update(scheduler, t0);
  nlohmann::json j = live.snapshot();
  ASSERT_EQ(j.size(), 2u) << j.dump();
  EXPECT_EQ(j[0]["name"], "local-1");
  EXPECT_EQ(j[0]["alive"], true);
  EXPECT_EQ(j[0]["busy"], false);
  EXPECT_EQ(j[0]["evaluations"], 0);
  EXPECT_EQ(j[0]["evaluations_per_s"], 0.0);  // no window yet

  for (int i = 1; i <= 10; ++i) {
    const auto t = t0 + std::chrono::seconds(i);
    scheduler.worker_status(status("a-1", "local-1", static_cast<std::uint64_t>(i) * 20, {7}), t);
    scheduler.worker_status(status("b-1", "local-2", 10), t);
    live.update(scheduler, t);
  }
  j = live.snapshot();
  EXPECT_EQ(j[0]["evaluations"], 200);
  EXPECT_EQ(j[0]["busy"], true);  // it reports a batch in hand
  EXPECT_NEAR(j[0]["evaluations_per_s"].get<double>(), 20.0, 1e-9);
  EXPECT_EQ(j[1]["evaluations_per_s"], 0.0);

  scheduler.worker_lost("b-1", t0 + std::chrono::seconds(11));
  live.update(scheduler, t0 + std::chrono::seconds(11));
  j = live.snapshot();
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[1]["name"], "local-2");
  EXPECT_EQ(j[1]["alive"], false);
  EXPECT_EQ(j[1]["busy"], false);
  EXPECT_EQ(j[1]["evaluations"], 10);
  // The getter reads the same snapshot.
  EXPECT_EQ(live.getter()(), j);
}

TEST(LiveWorkers, TwoWorkersWithOneNameAreKeptApartByTheirIds) {
  coordinator::Scheduler scheduler({});
  LiveWorkers live;
  const auto t0 = std::chrono::steady_clock::time_point{} + std::chrono::hours(1);
  scheduler.worker_status(status("host-1-a", "host", 1), t0);
  scheduler.worker_status(status("host-2-b", "host", 2), t0);
  live.update(scheduler, t0);
  const nlohmann::json j = live.snapshot();
  ASSERT_EQ(j.size(), 2u) << j.dump();
  EXPECT_EQ(j[0]["name"], "host-1-a");
  EXPECT_EQ(j[1]["name"], "host-2-b");
}

TEST(Progress, DurationTextForTheEta) {
  EXPECT_EQ(Progress::duration_text(0.4), "0 s");
  EXPECT_EQ(Progress::duration_text(59.4), "59 s");
  EXPECT_EQ(Progress::duration_text(65.0), "1:05");
  EXPECT_EQ(Progress::duration_text(3725.0), "1:02:05");
  EXPECT_EQ(Progress::duration_text(-1.0), "?");
  EXPECT_EQ(Progress::duration_text(1e9), "?");
}

}  // namespace
}  // namespace mg::cli
