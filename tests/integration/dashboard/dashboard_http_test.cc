// The dashboard's HTTP endpoints (coordinator/dashboard/dashboard.h) on a
// database from a finished `morphogrid run` of the two-tier smoke
// topology: the page and its assets, the status model, the grouped view
// (groups, a group's replicas, its curve), curves, replays
// (through a replay source that this test supplies), workers replaced by
// a live snapshot, and JSON 4xx errors for every kind of bad request.
#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "coordinator/dashboard/dashboard.h"
#include "coordinator/store/store.h"
#include "tests/integration/runtime/child_process.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

using nlohmann::json;

class DashboardHttp : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TestDir("dashboard-http");
    const std::string topology = source_dir() + "/experiments/smoke.toml";
    Child run({"run", topology, "--db", db(), "--quiet"}, dir_->path(), "run");
    const auto status = run.wait(180.0);
    ASSERT_EQ(status, std::optional<int>(0)) << run.err();
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string db() { return dir_->file("smoke.db"); }

  // A dashboard on the run's database; replays are {"individual": id} for
  // the ids the store knows.
  std::unique_ptr<coordinator::Dashboard> start(std::function<json()> live_workers = {}, bool with_replay = true) {
    coordinator::DashboardSources sources;
    sources.db_path = db();
    sources.live_workers = std::move(live_workers);
    if (with_replay) {
      sources.replay_json = [path = db()](std::int64_t id) -> Result<std::string> {
        auto store = coordinator::Store::open(path, coordinator::Store::Mode::kReadOnly);
        if (!store.ok()) return store.status();
        auto ref = (*store)->individual_by_id(id);
        if (!ref.ok()) return ref.status();
        return json{{"individual", id}, {"ground", ref->ground_id}}.dump();
      };
    }
    auto d = coordinator::Dashboard::start("127.0.0.1", 0, std::move(sources));
    EXPECT_TRUE(d.ok()) << d.status().to_string();
    return d.ok() ? std::move(d).value() : nullptr;
  }

  static json body_json(const httplib::Result& r) {
    if (!r) return json();
    return json::parse(r->body, nullptr, false);
  }

  // Expects a JSON error with this status whose message mentions `needle`.
  static void expect_error(httplib::Client& c, const std::string& path, int status, const std::string& needle) {
    auto r = c.Get(path.c_str());
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, status) << path << ": " << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json") << path;
    const json j = body_json(r);
    ASSERT_TRUE(j.is_object() && j.contains("error")) << path << ": " << r->body;
    EXPECT_NE(j["error"].get<std::string>().find(needle), std::string::npos) << path << ": " << r->body;
  }

  static TestDir* dir_;
};

TestDir* DashboardHttp::dir_ = nullptr;

TEST_F(DashboardHttp, ServesThePageAndItsAssets) {
  auto d = start();
  ASSERT_NE(d, nullptr);
  EXPECT_GT(d->port(), 0);
  httplib::Client c("127.0.0.1", d->port());
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->get_header_value("Content-Type").find("text/html"), std::string::npos);
  EXPECT_NE(page->body.find("/assets/dashboard.js"), std::string::npos);
  EXPECT_EQ(page->body.find("http://"), std::string::npos) << "the page must load nothing from elsewhere";
  EXPECT_EQ(page->body.find("https://"), std::string::npos);
  for (const char* name : {"dashboard.js", "dashboard.css", "chart.min.js", "three.min.js"}) {
    auto r = c.Get((std::string("/assets/") + name).c_str());
    ASSERT_TRUE(r) << name;
    EXPECT_EQ(r->status, 200) << name;
    EXPECT_GT(r->body.size(), 1000u) << name;
  }
  EXPECT_NE(c.Get("/assets/dashboard.js")->get_header_value("Content-Type").find("javascript"), std::string::npos);
  EXPECT_NE(c.Get("/assets/dashboard.css")->get_header_value("Content-Type").find("text/css"), std::string::npos);
  expect_error(c, "/assets/no-such.js", 404, "no-such.js");
  auto escape = c.Get("/assets/..%2F..%2Fetc%2Fpasswd");
  ASSERT_TRUE(escape);
  EXPECT_GE(escape->status, 400);
  EXPECT_LT(escape->status, 500);
  EXPECT_EQ(escape->body.find("root:"), std::string::npos);
  expect_error(c, "/no/such/path", 404, "/no/such/path");
}

TEST_F(DashboardHttp, StatusHasTheTopologyPromotionsAndBestIndividuals) {
  auto d = start();
  ASSERT_NE(d, nullptr);
  httplib::Client c("127.0.0.1", d->port());
  auto r = c.Get("/api/status");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const json j = body_json(r);
  ASSERT_TRUE(j.is_object()) << r->body;
  ASSERT_EQ(j["experiments"].size(), 1u);
  const json& e = j["experiments"][0];
  EXPECT_EQ(e["name"], "smoke");
  EXPECT_EQ(e["status"], "finished");
  ASSERT_EQ(e["grounds"].size(), 3u);
  ASSERT_EQ(e["pools"].size(), 1u);
  EXPECT_EQ(e["pools"][0]["name"], "walkers");
  EXPECT_EQ(e["pools"][0]["members"].size(), 4u);  // best 2 of each of two replicas
  EXPECT_EQ(e["promotions"].size(), 4u);

  auto store = coordinator::Store::open(db(), coordinator::Store::Mode::kReadOnly);
  ASSERT_TRUE(store.ok());
  int tier2 = 0;
  for (const json& g : e["grounds"]) {
    EXPECT_EQ(g["state"], "finished") << g.dump();
    EXPECT_EQ(g["tournaments_done"], g["tournaments_total"]) << g.dump();
    ASSERT_TRUE(g["best_individual"].is_number_integer()) << g.dump();
    // The best individual is named by its user-facing id, in its own ground.
    auto ref = (*store)->individual_by_id(g["best_individual"].get<std::int64_t>());
    ASSERT_TRUE(ref.ok()) << ref.status().to_string();
    EXPECT_EQ(ref->ground_id, g["id"].get<std::int64_t>());
    if (g["tier"] == 2) {
      ++tier2;
      EXPECT_EQ(g["source_pool"], "walkers");
      ASSERT_TRUE(g["seed_individual"].is_object()) << g.dump();
    } else {
      EXPECT_EQ(g["promotion_pool"], "walkers");
    }
  }
  EXPECT_EQ(tier2, 1);
  EXPECT_TRUE(j["workers"].is_array());

  // One experiment by id; unknown and malformed ids.
  const std::int64_t id = e["id"].get<std::int64_t>();
  auto one = c.Get(("/api/status?experiment=" + std::to_string(id)).c_str());
  ASSERT_TRUE(one);
  EXPECT_EQ(one->status, 200);
  EXPECT_EQ(body_json(one)["experiments"].size(), 1u);
  expect_error(c, "/api/status?experiment=999", 404, "999");
  expect_error(c, "/api/status?experiment=abc", 400, "abc");
}

TEST_F(DashboardHttp, CurveIsTheStoredFitnessCurve) {
  auto d = start();
  ASSERT_NE(d, nullptr);
  httplib::Client c("127.0.0.1", d->port());
  auto store = coordinator::Store::open(db(), coordinator::Store::Mode::kReadOnly);
  ASSERT_TRUE(store.ok());
  auto grounds = (*store)->grounds((*(*store)->experiments())[0].id);
  ASSERT_TRUE(grounds.ok());
  for (const coordinator::GroundRow& g : *grounds) {
    auto r = c.Get(("/api/curve?ground=" + std::to_string(g.id)).c_str());
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    const json j = body_json(r);
    auto curve = (*store)->fitness_curve(g.id);
    ASSERT_TRUE(curve.ok());
    ASSERT_EQ(j["points"].size(), curve->size()) << g.label;
    ASSERT_FALSE(curve->empty());
    EXPECT_EQ(j["label"], g.label);
    EXPECT_EQ(j["points"].back()["tournaments"], curve->back().tournaments);
    EXPECT_EQ(j["points"].back()["tournaments"], g.tournaments_total);
    ASSERT_TRUE(curve->back().best.has_value());
    EXPECT_DOUBLE_EQ(j["points"].back()["best"].get<double>(), *curve->back().best);
  }
}

TEST_F(DashboardHttp, GroupsOfTheSmokeRunAgreeWithItsStatus) {
  auto d = start([] { return json::array({{{"name", "w1"}, {"alive", true}}}); });
  ASSERT_NE(d, nullptr);
  httplib::Client c("127.0.0.1", d->port());
  const json status = body_json(c.Get("/api/status"));
  auto r = c.Get("/api/groups");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Cache-Control"), "no-store");
  const json j = body_json(r);
  ASSERT_EQ(j["experiments"].size(), 1u) << r->body;
  EXPECT_EQ(j["workers"], status["workers"]) << "the live workers, as in /api/status";
  const json& e = j["experiments"][0];
  const json& full = status["experiments"][0];
  for (const char* key : {"id", "name", "status", "seed", "evaluation", "note", "pools"}) {
    EXPECT_EQ(e[key], full[key]) << key;
  }
  EXPECT_EQ(e["grounds"], 3);
  ASSERT_EQ(e["groups"].size(), 2u);

  const json& walk = e["groups"][0];
  EXPECT_EQ(walk["name"], "walk");
  EXPECT_EQ(walk["instances"], 2);
  EXPECT_EQ(walk["states"]["finished"], 2);
  EXPECT_EQ(walk["state"], "finished");
  EXPECT_EQ(walk["promotion_pool"], "walkers");
  EXPECT_EQ(walk["promotions"], 4);
  EXPECT_EQ(walk["tournaments_done"], 48);
  EXPECT_TRUE(walk["ground"].is_null());
  const double best0 = full["grounds"][0]["best"].get<double>(), best1 = full["grounds"][1]["best"].get<double>();
  EXPECT_DOUBLE_EQ(walk["best"].get<double>(), std::max(best0, best1));
  EXPECT_DOUBLE_EQ(walk["median"].get<double>(), (best0 + best1) / 2.0);
  EXPECT_EQ(walk["best_label"], best0 >= best1 ? "walk#0" : "walk#1");

  // A ground name with one instance carries that ground as /api/status has it.
  const json& follow = e["groups"][1];
  EXPECT_EQ(follow["instances"], 1);
  EXPECT_EQ(follow["source_pool"], "walkers");
  EXPECT_EQ(follow["seeded"], 1);
  EXPECT_EQ(follow["ground"], full["grounds"][2]);

  const std::string id = std::to_string(e["id"].get<std::int64_t>());
  const json group = body_json(c.Get(("/api/group?experiment=" + id + "&name=walk").c_str()));
  EXPECT_EQ(group["group"], walk);
  ASSERT_EQ(group["replicas"].size(), 2u);
  EXPECT_EQ(group["replicas"][0], full["grounds"][0]);
  EXPECT_EQ(group["replicas"][1], full["grounds"][1]);

  // The group curve of one replica is that replica's curve.
  const json one = body_json(c.Get(("/api/group-curve?experiment=" + id + "&name=follow").c_str()));
  const json curve = body_json(c.Get(("/api/curve?ground=" + std::to_string(full["grounds"][2]["id"].get<int>())).c_str()));
  ASSERT_EQ(one["points"].size(), curve["points"].size());
  ASSERT_FALSE(curve["points"].empty());
  for (std::size_t i = 0; i < curve["points"].size(); ++i) {
    EXPECT_EQ(one["points"][i]["tournaments"], curve["points"][i]["tournaments"]);
    EXPECT_EQ(one["points"][i]["best_median"], curve["points"][i]["best"]);
    EXPECT_EQ(one["points"][i]["best_min"], curve["points"][i]["best"]);
    EXPECT_EQ(one["points"][i]["mean_median"], curve["points"][i]["mean"]);
    EXPECT_EQ(one["points"][i]["replicas"], 1);
  }
  EXPECT_EQ(one["tournaments_total"], 24);
}

TEST_F(DashboardHttp, BadQueriesAreJsonErrorsNotCrashes) {
  auto d = start();
  ASSERT_NE(d, nullptr);
  httplib::Client c("127.0.0.1", d->port());
  expect_error(c, "/api/curve", 400, "missing");
  expect_error(c, "/api/curve?ground=", 400, "ground");
  expect_error(c, "/api/curve?ground=-3", 400, "-3");
  expect_error(c, "/api/curve?ground=0", 400, "positive");
  expect_error(c, "/api/curve?ground=7x", 400, "7x");
  expect_error(c, "/api/curve?ground=99999999999999999999999", 400, "9999");
  expect_error(c, "/api/curve?ground=1&ground=2", 400, "more than once");
  expect_error(c, "/api/curve?ground=424242", 404, "424242");
  expect_error(c, "/api/replay", 400, "individual");
  expect_error(c, "/api/replay?individual=%00", 400, "individual");
  expect_error(c, "/api/replay?individual=987654", 404, "987654");
  auto post = c.Post("/api/status", "x", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
  // Still serving after all of that.
  auto r = c.Get("/api/status");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

// Sends raw bytes on a fresh connection; returns the server's answer up to
// the end of its headers, or what came before it closed or 2 s passed.
std::string raw_exchange(int port, const std::string& bytes) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return "socket failed";
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return "connect failed";
  }
  timeval tv{2, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  (void)!write(fd, bytes.data(), bytes.size());
  std::string reply;
  char buf[4096];
  for (ssize_t n; reply.find("\r\n\r\n") == std::string::npos && (n = read(fd, buf, sizeof buf)) > 0;) {
    reply.append(buf, static_cast<std::size_t>(n));
  }
  close(fd);
  return reply;
}

TEST_F(DashboardHttp, MalformedHttpIsAnsweredOrDroppedAndServingGoesOn) {
  auto d = start();
  ASSERT_NE(d, nullptr);
  const std::string garbage = raw_exchange(d->port(), "GARBAGE\r\n\r\n");
  EXPECT_EQ(garbage.rfind("HTTP/1.1 4", 0), 0u) << garbage;
  // Starts with a NUL, so sized by the array (14 bytes), not by strlen.
  static constexpr char kBinary[] = "\x00\xff\x16\x03\x01 TLS?\r\n\r\n";
  const std::string binary = raw_exchange(d->port(), std::string(kBinary, sizeof kBinary - 1));
  EXPECT_TRUE(binary.empty() || binary.rfind("HTTP/1.1 4", 0) == 0) << binary;
  const std::string long_url = raw_exchange(d->port(), "GET /api/curve?ground=" + std::string(20000, '1') +
                                                           " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(long_url.rfind("HTTP/1.1 4", 0), 0u) << long_url.substr(0, 200);
  const std::string ok = raw_exchange(d->port(), "GET /api/status HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(ok.rfind("HTTP/1.1 200", 0), 0u) << ok.substr(0, 200);
}

TEST_F(DashboardHttp, ReplayComesFromTheReplaySource) {
  auto d = start();
  ASSERT_NE(d, nullptr);
  httplib::Client c("127.0.0.1", d->port());
  const json status = body_json(c.Get("/api/status"));
  const std::int64_t id = status["experiments"][0]["promotions"][0]["individual"].get<std::int64_t>();
  auto r = c.Get(("/api/replay?individual=" + std::to_string(id)).c_str());
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/json");
  EXPECT_EQ(body_json(r)["individual"], id);

  auto without = start({}, /*with_replay=*/false);
  ASSERT_NE(without, nullptr);
  httplib::Client c2("127.0.0.1", without->port());
  expect_error(c2, "/api/replay?individual=" + std::to_string(id), 404, "not available");
}

TEST_F(DashboardHttp, LiveWorkersReplaceTheStoredOnes) {
  auto d = start([] { return json::array({{{"name", "w1"}, {"alive", true}, {"busy", false}}}); });
  ASSERT_NE(d, nullptr);
  httplib::Client c("127.0.0.1", d->port());
  const json j = body_json(c.Get("/api/status"));
  ASSERT_EQ(j["workers"].size(), 1u) << j.dump();
  EXPECT_EQ(j["workers"][0]["name"], "w1");
  EXPECT_EQ(j["workers"][0]["alive"], true);
}

TEST_F(DashboardHttp, UnreadableDatabaseIsAServerErrorAndStartRefusesBadInput) {
  coordinator::DashboardSources sources;
  sources.db_path = dir_->file("does-not-exist.db");
  auto d = coordinator::Dashboard::start("127.0.0.1", 0, sources);
  ASSERT_TRUE(d.ok()) << d.status().to_string();
  httplib::Client c("127.0.0.1", (*d)->port());
  expect_error(c, "/api/status", 500, "does-not-exist.db");
  expect_error(c, "/api/curve?ground=1", 500, "does-not-exist.db");
  EXPECT_FALSE(std::filesystem::exists(sources.db_path)) << "a read-only dashboard must not create the file";

  EXPECT_EQ(coordinator::Dashboard::start("127.0.0.1", 70000, sources).status().code(),
            Status::Code::kInvalidArgument);
  EXPECT_EQ(coordinator::Dashboard::start("127.0.0.1", 0, coordinator::DashboardSources{}).status().code(),
            Status::Code::kInvalidArgument);
  // The port is taken by the first dashboard.
  auto second = coordinator::Dashboard::start("127.0.0.1", (*d)->port(), sources);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), Status::Code::kIoError);
  EXPECT_NE(second.status().message().find(std::to_string((*d)->port())), std::string::npos);
}

TEST_F(DashboardHttp, DestroyingTheDashboardStopsServing) {
  auto d = start();
  ASSERT_NE(d, nullptr);
  const int port = d->port();
  {
    httplib::Client c("127.0.0.1", port);
    ASSERT_TRUE(c.Get("/api/status"));
  }
  d.reset();
  httplib::Client c("127.0.0.1", port);
  c.set_connection_timeout(1, 0);
  EXPECT_FALSE(c.Get("/api/status"));
  // Started and destroyed at once: no hang.
  for (int i = 0; i < 5; ++i) start().reset();
}

}  // namespace
}  // namespace mg::testing

namespace mg::testing {
namespace {

// `--http` takes loopback addresses only, and a malformed one is bad input:
// exit status 2 naming the flag, before the coordinator starts.
TEST(DashboardCli, RefusesNonLoopbackAndMalformedAddresses) {
  const TestDir tmp("cli");
  struct Case {
    const char* addr;
    const char* needle;
  };
  for (const Case& c : {Case{"0.0.0.0:8080", "loopback"}, Case{"192.168.1.7:8080", "loopback"},
                        Case{"example.org:80", "IPv4"}, Case{"127.0.0.1", "ADDR:PORT"},
                        Case{"127.0.0.1:http", "port"}, Case{"127.0.0.1:65536", "port"}, Case{":8080", "ADDR:PORT"}}) {
    Child coordinator({"coordinator", "--db", tmp.path() + "/x.db", "--http", c.addr, "--quiet"}, tmp.path(),
                      "coordinator");
    EXPECT_EQ(coordinator.wait(30.0), std::optional<int>(2)) << c.addr << ": " << coordinator.err();
    EXPECT_NE(coordinator.err().find("--http"), std::string::npos) << coordinator.err();
    EXPECT_NE(coordinator.err().find(c.needle), std::string::npos) << c.addr << ": " << coordinator.err();
  }
}

}  // namespace
}  // namespace mg::testing
