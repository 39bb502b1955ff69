// DDS Security on loopback (docs/security.md): a secured run reaches the
// digest of an unsecured one (and what security costs is measured); a
// stranger without an identity gets no batch and nothing it publishes has
// an effect, and is counted in `status`; each role may do only its part.
// The stranger (mg_test_intruder) is shown to take over an unsecured
// coordinator, so the secured case tests something.
//
// Domains 140-145 are this folder's.
#include <signal.h>

#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/integration/runtime/child_process.h"
#include "tests/integration/security/pki.h"
#include "tests/integration/store/db_query.h"
#include "tests/support/test_data.h"

namespace mg::testing {
namespace {

std::string smoke_path() { return source_dir() + "/experiments/smoke.toml"; }

CliResult cli(const std::vector<std::string>& args) { return run_cli(args, loopback_cli()); }

std::string digest(const std::string& db) {
  const CliResult r = cli({"digest", "--db", db, "--experiment", "1"});
  EXPECT_EQ(r.status, 0) << r.err;
  return r.out;
}

// tests/data/two_tier.toml with 24 tournaments per ground (about 500
// evaluations): long enough for a rate.
std::string two_tier(const TestDir& dir) {
  const std::string sizes = "population = 12\ntournaments = 24\nround_size = 2\neval_seconds = 2.0";
  const std::string path = dir.file("two_tier.toml");
  write_file(path, fill_test_data("two_tier.toml", {{"name", "secured"},
                                                    {"seed", "31"},
                                                    {"walk", "replicas = 2\n" + sizes},
                                                    {"more_grounds", ""},
                                                    {"vision", "\"svd\", \"sva\""},
                                                    {"follow", sizes},
                                                    {"light", "start_distance = 5.0, sensing_radius = 10.0"}}));
  return path;
}

// The smoke topology under another name, for the stranger to submit.
std::string stolen_topology(const TestDir& dir) {
  const std::string path = dir.file("stolen.toml");
  write_file(path, replace_once(read_file(smoke_path()), "name = \"smoke\"", "name = \"stolen\""));
  return path;
}

// mg_test_intruder on `domain` for `seconds`, submitting `topology`.
class Intruder : public Process {
 public:
  Intruder(const std::string& domain, double seconds, const std::string& topology)
      : Process(options(domain, seconds, topology)) {
    EXPECT_TRUE(started()) << start_error();
  }
  // Its last line, "matched status=N ...", once it has ended.
  std::string matched() {
    EXPECT_EQ(finish(60.0).status, 0) << err();
    return out();
  }

 private:
  static ProcessOptions options(const std::string& domain, double seconds, const std::string& topology) {
    ProcessOptions o;
    o.argv = {std::string(MG_BINARY_DIR) + "/tests/integration/security/mg_test_intruder", domain,
              std::to_string(seconds), topology};
    o.env = loopback_env();
    return o;
  }
};

// `status --json` of the cluster on `domain` as `identity` sees it.
std::optional<nlohmann::json> cluster_status(const std::string& domain, const std::string& identity) {
  const CliResult r = cli({"status", "--json", "--domain", domain, "--wait", "1", "--security", identity});
  if (r.status != 0) return std::nullopt;
  return nlohmann::json::parse(r.out, nullptr, false);
}

std::int64_t refused(const std::optional<nlohmann::json>& status) {
  if (!status || status->is_discarded() || (*status)["coordinators"].empty()) return -1;
  return (*status)["coordinators"][0].value("participants_refused", std::int64_t{-1});
}

// The count before `what` in a worker's last line "done: 3 batches, 17
// creatures, 0 rejected, ...".
std::int64_t worker_count(const std::string& err, const std::string& what) {
  const std::vector<std::string> done = lines_with(err, ": done: ");
  if (done.empty()) return -1;
  const std::string& line = done.back();
  const std::size_t at = line.find(" " + what);
  if (at == std::string::npos) return -1;
  const std::size_t start = line.rfind(' ', at - 1);
  return std::stoll(line.substr(start + 1, at - start - 1));
}

// A coordinator and two workers on `domain`, with or without identities:
// the digest, and evaluations per second from `coordinator --json`.
struct Timed {
  std::string digest;
  double rate = 0.0;
};

Timed timed_run(const TestDir& dir, const std::string& domain, const std::string& topology,
                const std::vector<std::string>& coordinator_security, const std::vector<std::string>& w1_security,
                const std::vector<std::string>& w2_security) {
  const std::string db = dir.file("timed-" + domain + ".db");
  auto with = [](std::vector<std::string> args, const std::vector<std::string>& extra) {
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  Child w1(with({"worker", "--domain", domain, "--name", "w1"}, w1_security), dir.path(), "w1-" + domain);
  Child w2(with({"worker", "--domain", domain, "--name", "w2"}, w2_security), dir.path(), "w2-" + domain);
  const CliResult c = cli(with({"coordinator", "--db", db, "--domain", domain, "--min-workers", "2", "--json",
                                "--sync", "normal", "--timeout", "200", topology},
                               coordinator_security));
  EXPECT_EQ(c.status, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out, nullptr, false);
  if (j.is_discarded()) return {};
  return {j.value("digest", std::string()), j.value("evaluations", 0.0) / j.value("seconds", 1.0)};
}

TEST(Security, ASecuredRunReachesTheDigestOfAnUnsecuredOneAndItsCostIsMeasured) {
  const TestDir dir;
  TestPki pki(dir.path(), "pki");
  const std::string topology = two_tier(dir);
  const Timed plain = timed_run(dir, "140", topology, {}, {}, {});
  const Timed secured = timed_run(dir, "141", topology, {"--security", pki.identity("coordinator", "coord")},
                                  {"--security", pki.identity("worker", "w1")},
                                  {"--security", pki.identity("worker", "w2")});
  ASSERT_FALSE(plain.digest.empty());
  EXPECT_EQ(secured.digest, plain.digest);
  char line[160];
  std::snprintf(line, sizeof line, "evaluations/s: unsecured %.1f, secured %.1f, ratio secured/unsecured %.3f",
                plain.rate, secured.rate, plain.rate > 0 ? secured.rate / plain.rate : 0.0);
  std::cout << line << "\n";
  RecordProperty("security_cost", line);
  EXPECT_GT(secured.rate, 0.0);
}

TEST(Security, AStrangerWithoutIdentityTakesOverAnUnsecuredCoordinator) {
  const TestDir dir;
  const std::string domain = "142";
  const std::string db = dir.file("open.db");
  Child coordinator({"coordinator", "--db", db, "--serve", "--domain", domain, "--sync", "normal", smoke_path()},
                    dir.path(), "coordinator");
  Child worker({"worker", "--domain", domain, "--name", "w1"}, dir.path(), "w1");
  Intruder intruder(domain, 4.0, stolen_topology(dir));
  const std::string matched = intruder.matched();
  EXPECT_EQ(matched.find("submission=0"), std::string::npos) << matched;
  // Its cancel and its submission took effect; its batches reached the worker.
  ASSERT_TRUE(wait_for([&] { return query_int(db, "SELECT count(*) FROM experiments").value_or(0) >= 2; }, 60.0))
      << coordinator.err();
  EXPECT_TRUE(wait_for(
      [&] { return query_int(db, "SELECT count(*) FROM experiments WHERE id = 1 AND status = 'cancelled'").value_or(0) == 1; },
      60.0));
  worker.signal(SIGTERM);
  ASSERT_TRUE(worker.wait(60.0).has_value());
  EXPECT_GE(worker_count(worker.err(), "rejected"), 1) << worker.err();
}

TEST(Security, StrangersGetNoBatchChangeNothingAndAreCountedInStatus) {
  const TestDir dir;
  TestPki pki(dir.path(), "pki");
  TestPki foreign(dir.path(), "foreign");  // another cluster's CA
  const std::string domain = "143";
  ASSERT_EQ(cli({"run", smoke_path(), "--db", dir.file("alone.db"), "--workers", "0", "--quiet", "--no-figures"}).status, 0);
  const std::string db = dir.file("secured.db");
  const std::string observer = pki.identity("observer", "obs");
  Child coordinator({"coordinator", "--db", db, "--serve", "--domain", domain, "--sync", "normal", "--security",
                     pki.identity("coordinator", "coord"), smoke_path()},
                    dir.path(), "coordinator");
  // Three strangers: no identity at all (a raw participant, and a plain
  // worker), and a worker whose identity another CA signed.
  Intruder intruder(domain, 12.0, stolen_topology(dir));
  Child stranger({"worker", "--domain", domain, "--name", "stranger"}, dir.path(), "stranger");
  Child impostor({"worker", "--domain", domain, "--security", foreign.identity("worker", "w1")}, dir.path(),
                 "impostor");
  ASSERT_TRUE(wait_for([&] { return lines_with(impostor.err(), "serving with").size() == 1; }, 60.0))
      << impostor.err();
  // The cluster's own worker, while the strangers keep trying.
  Child worker({"worker", "--domain", domain, "--security", pki.identity("worker", "w1")}, dir.path(), "w1");
  ASSERT_TRUE(wait_for(
      [&] { return query_int(db, "SELECT count(*) FROM experiments WHERE status = 'finished'").value_or(0) == 1; },
      120.0))
      << coordinator.err();
  // No reader of the cluster matched it (its batch writer did match the
  // plain stranger worker: strangers meet each other, not the cluster).
  const std::string matched = intruder.matched();
  EXPECT_EQ(matched.rfind("matched status=0 result=0 submission=0 cancel=0 batch=", 0), 0u) << matched;

  // Counted: each of the three once the grace has passed.
  std::optional<nlohmann::json> status;
  ASSERT_TRUE(wait_for(
      [&] {
        status = cluster_status(domain, observer);
        return refused(status) >= 3;
      },
      90.0))
      << (status ? status->dump() : "no status");
  const nlohmann::json& c = (*status)["coordinators"][0];
  EXPECT_TRUE(c.value("secured", false));
  EXPECT_EQ(c.value("participants_refused", 0), 3) << c.dump();
  EXPECT_EQ(c.value("results_ignored", 1), 0) << c.dump();
  EXPECT_EQ(c.value("rejected", nlohmann::json()), nlohmann::json::array()) << c.dump();
  EXPECT_EQ(c.value("workers_seen", 0), 1) << c.dump();

  // Nothing they did took effect: one experiment, finished, the digest of
  // a run without them; no batch reached a stranger, no forged batch the worker.
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM experiments").value_or(0), 1);
  EXPECT_EQ(digest(db), digest(dir.file("alone.db")));
  for (Child* w : {&stranger, &impostor, &worker}) w->signal(SIGTERM);
  for (Child* w : {&stranger, &impostor, &worker}) ASSERT_TRUE(w->wait(60.0).has_value());
  EXPECT_EQ(worker_count(stranger.err(), "creatures"), 0) << stranger.err();
  EXPECT_EQ(worker_count(impostor.err(), "batches"), 0) << impostor.err();
  EXPECT_GE(worker_count(worker.err(), "batches"), 1) << worker.err();
  EXPECT_EQ(worker_count(worker.err(), "rejected"), 0) << worker.err();
}

// A participant that holds an identity allowed to read worker statuses and
// publish results (a coordinator's) learns the worker's id and the
// session, and publishes results in the worker's name: the coordinator
// takes results only from the participant that announced the worker.
TEST(Security, AnIdentityThatMayPublishResultsCannotAnswerForAnotherWorker) {
  const TestDir dir;
  TestPki pki(dir.path(), "pki");
  const std::string domain = "145";
  ASSERT_EQ(cli({"run", smoke_path(), "--db", dir.file("alone.db"), "--workers", "0", "--quiet", "--no-figures"}).status, 0);
  const std::string db = dir.file("impersonated.db");
  const std::string coord = pki.identity("coordinator", "coord");
  Child coordinator({"coordinator", "--db", db, "--serve", "--domain", domain, "--sync", "normal", "--security", coord,
                     smoke_path()},
                    dir.path(), "coordinator");
  ProcessOptions o;
  o.argv = {std::string(MG_BINARY_DIR) + "/tests/integration/security/mg_test_intruder", "--impersonate", coord, domain,
            "8"};
  o.env = loopback_env();
  Process forger(o);
  ASSERT_TRUE(forger.started()) << forger.start_error();
  Child worker({"worker", "--domain", domain, "--security", pki.identity("worker", "w1")}, dir.path(), "w1");
  const Process::Finished forged = forger.finish(120.0);
  ASSERT_EQ(forged.status, 0) << forger.err();
  ASSERT_NE(forger.out().find("impersonated w1."), std::string::npos) << forger.out();
  ASSERT_TRUE(wait_for(
      [&] { return query_int(db, "SELECT count(*) FROM experiments WHERE status = 'finished'").value_or(0) == 1; },
      120.0))
      << coordinator.err();
  std::optional<nlohmann::json> status;
  ASSERT_TRUE(wait_for(
      [&] {
        status = cluster_status(domain, pki.identity("observer", "obs"));
        if (!status || status->is_discarded() || (*status)["coordinators"].empty()) return false;
        for (const nlohmann::json& r : (*status)["coordinators"][0].value("rejected", nlohmann::json::array())) {
          if (r.value("message", "") == "batch_result" && r.value("kind", "") == "impostor") return true;
        }
        return false;
      },
      60.0))
      << (status ? status->dump() : "no status") << coordinator.err();
  // Dropped before the scheduler: had one reached it for a batch in flight,
  // its missing creatures would have made the batch malformed and
  // re-issued. (A forged result that arrives while the worker is not
  // announced yet is ignored by the scheduler as foreign.)
  const nlohmann::json& c = (*status)["coordinators"][0];
  EXPECT_EQ(c.value("batches_reissued", 1), 0) << c.dump();
  // Logged once, however many came.
  EXPECT_EQ(lines_with(coordinator.err(), "rejected batch_result (impostor): ").size(), 1u) << coordinator.err();
  EXPECT_FALSE(lines_with(coordinator.err(), "published by another participant than the worker's").empty());
  EXPECT_EQ(digest(db), digest(dir.file("alone.db")));
}

TEST(Security, EachRoleMayDoOnlyItsPart) {
  const TestDir dir;
  TestPki pki(dir.path(), "pki");
  const std::string domain = "144";
  const std::string db = dir.file("roles.db");
  Child coordinator({"coordinator", "--db", db, "--serve", "--domain", domain, "--sync", "normal", "--security",
                     pki.identity("coordinator", "coord"), smoke_path()},
                    dir.path(), "coordinator");
  Child worker({"worker", "--domain", domain, "--security", pki.identity("worker", "w1")}, dir.path(), "w1");
  ASSERT_TRUE(wait_for(
      [&] { return query_int(db, "SELECT count(*) FROM experiments WHERE status = 'finished'").value_or(0) == 1; },
      120.0))
      << coordinator.err();
  // An observer reads the status...
  const std::string observer = pki.identity("observer", "obs");
  std::optional<nlohmann::json> status;
  ASSERT_TRUE(wait_for(
      [&] {
        status = cluster_status(domain, observer);
        return status && !status->is_discarded() && !(*status)["experiments"].empty() &&
               (*status)["experiments"][0].value("status", "") == "finished";
      },
      60.0));
  // ...but may not submit or cancel; nor may a worker.
  for (const std::string& identity : {observer, pki.identity("worker", "w1")}) {
    const CliResult submit = cli({"submit", smoke_path(), "--domain", domain, "--timeout", "5", "--security", identity});
    EXPECT_EQ(submit.status, 1);
    EXPECT_NE(submit.err.find("not allowed by this identity's permissions"), std::string::npos) << submit.err;
    const CliResult cancel = cli({"cancel", "1", "--domain", domain, "--timeout", "5", "--security", identity});
    EXPECT_EQ(cancel.status, 1);
    EXPECT_NE(cancel.err.find("not allowed by this identity's permissions"), std::string::npos) << cancel.err;
  }
  // A submitter reaches the coordinator (which answers its cancel).
  const CliResult cancel = cli({"cancel", "99", "--domain", domain, "--timeout", "20", "--security",
                                pki.identity("submitter", "sub")});
  EXPECT_EQ(cancel.status, 2);
  EXPECT_NE(cancel.err.find("no experiment with id 99"), std::string::npos) << cancel.err;
  // A worker identity serves only under its own name.
  const CliResult renamed = cli({"worker", "--domain", domain, "--name", "w2", "--security", pki.identity("worker", "w1")});
  EXPECT_EQ(renamed.status, 2);
  EXPECT_NE(renamed.err.find("its permissions grant only the batch partitions mg.worker.w1.*"), std::string::npos)
      << renamed.err;
  // A missing file of an identity is named.
  const CliResult broken = cli({"status", "--domain", domain, "--security", dir.path()});
  EXPECT_EQ(broken.status, 2);
  EXPECT_NE(broken.err.find("identity_ca.pem"), std::string::npos) << broken.err;
  EXPECT_EQ(query_int(db, "SELECT count(*) FROM experiments").value_or(0), 1);
}

}  // namespace
}  // namespace mg::testing
