// The distributed runtime end to end: `morphogrid coordinator` and
// `morphogrid worker` processes on the loopback DDS configuration, each test
// on its own domain id. The database digest must equal the digest of
// `morphogrid run` (in process) on the same two-ground topology, whatever
// the number of workers, a worker killed or stopped in the middle of a
// batch, or workers that come before the coordinator or in the middle of
// the run. A run in the benchmark stand-in mode is recorded as such and
// every view of its database says so; worker names with separators are
// refused on the command line and on the wire.
//
// Synchronisation is by polling the processes' log lines (worker
// --log-batches, the coordinator's log), never by sleeping; every child is
// killed when a test fails (child_process.h).
#include <signal.h>

#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "coordinator/transport/dds_coordinator_transport.h"
#include "proto/genome/binary_codec.h"
#include "proto/genome/random_genome.h"
#include "proto/rng.h"
#include "tests/integration/runtime/child_process.h"
#include "worker/eval/evaluate.h"
#include "worker/transport/dds_worker_transport.h"

namespace mg::testing {
namespace {

constexpr double kRunTimeout = 240.0;  // generous: a loaded 2-core machine

// A two-ground topology (walk and jump, Tier 1).
struct Spec {
  int population = 12;
  int tournaments = 24;
  double eval_seconds = 2.0;
};
// Longer evaluations (about 25 ms each) for the tests that interrupt a
// worker in the middle of a batch.
constexpr Spec kLongSpec{24, 16, 10.0};

std::string topology_text(const Spec& s) {
  std::string grounds;
  for (const char* task : {"walk", "jump"}) {
    grounds += std::string("\n[[grounds]]\nname = \"") + task + "\"\ntier = 1\ntask = \"" + task +
               "\"\nsource = \"random\"\npopulation = " + std::to_string(s.population) +
               "\ntournaments = " + std::to_string(s.tournaments) + "\neval_seconds = " + std::to_string(s.eval_seconds) +
               "\n";
  }
  return "[experiment]\nname = \"runtime-test\"\nseed = 5\n" + grounds;
}

std::string write_topology(const std::string& dir, const Spec& s) {
  const std::string path = dir + "/runtime.toml";
  std::ofstream(path) << topology_text(s);
  return path;
}

// The database digest of `morphogrid run` (in process, no DDS) on the same
// topology, once per spec.
std::string reference_digest(const Spec& s) {
  static std::map<std::string, std::string> cache;
  const std::string text = topology_text(s);
  if (auto it = cache.find(text); it != cache.end()) return it->second;
  const TestDir tmp("reference");
  const std::string& dir = tmp.path();
  const std::string topo = write_topology(dir, s);
  Child run({"run", topo, "--db", dir + "/ref.db", "--workers", "0", "--quiet"}, dir, "run");
  EXPECT_EQ(run.wait(kRunTimeout), std::optional<int>(0)) << run.err();
  Child digest({"digest", "--db", dir + "/ref.db"}, dir, "digest");
  EXPECT_EQ(digest.wait(60.0), std::optional<int>(0)) << digest.err();
  std::string d = digest.out();
  while (!d.empty() && (d.back() == '\n' || d.back() == ' ')) d.pop_back();
  EXPECT_EQ(d.size(), 32u) << d;
  return cache[text] = d;
}

std::vector<std::string> coordinator_args(int domain, const std::string& dir, const Spec& s, int min_workers,
                                          int batch_creatures = 3) {
  return {"coordinator", "--db", dir + "/run.db", write_topology(dir, s), "--domain", std::to_string(domain),
          "--batch-creatures", std::to_string(batch_creatures), "--min-workers", std::to_string(min_workers),
          "--timeout", std::to_string(kRunTimeout), "--sync", "normal", "--json"};
}

std::vector<std::string> worker_args(int domain, const std::string& name) {
  return {"worker", "--domain", std::to_string(domain), "--name", name, "--procs", "1", "--log-batches"};
}

// The coordinator's JSON summary after it exited 0.
nlohmann::json finish(Child& coordinator) {
  const auto status = coordinator.wait(kRunTimeout + 30.0);
  EXPECT_EQ(status, std::optional<int>(0)) << coordinator.err();
  auto j = nlohmann::json::parse(coordinator.out(), nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << coordinator.out() << coordinator.err();
  return j.is_discarded() ? nlohmann::json::object({{"digest", ""}, {"counters", nlohmann::json::object()}}) : j;
}

void stop_worker(Child& w) {
  w.signal(SIGTERM);
  EXPECT_EQ(w.wait(60.0), std::optional<int>(0)) << w.err();
}

std::size_t count(const std::string& text, const std::string& needle) { return lines_with(text, needle).size(); }

// "accepted batch 12 attempt 1 (3 creatures)" -> "batch 12 attempt 1".
std::string batch_of(const std::string& accepted_line) {
  const std::size_t at = accepted_line.find("batch ");
  const std::size_t end = accepted_line.find(" (", at);
  return accepted_line.substr(at, end - at);
}

// Waits for `w` to accept a batch, then stops it (and its evaluator
// processes) with SIGSTOP while that batch is still unfinished (not
// published). Returns the batch ("batch N attempt K"), or "" when no such
// moment came.
std::string stop_in_the_middle_of_a_batch(Child& w) {
  std::size_t seen = 0;
  for (int tries = 0; tries < 50; ++tries) {
    if (!wait_for([&] { return count(w.err(), "accepted batch") > seen; }, 60.0)) return "";
    w.signal_group(SIGSTOP);
    const std::string log = w.err();
    const std::vector<std::string> accepted = lines_with(log, "accepted batch");
    seen = accepted.size();
    const std::string b = batch_of(accepted.back());
    if (count(log, "published " + b) == 0) return b;
    w.signal_group(SIGCONT);
  }
  return "";
}

TEST(Runtime, SameDigestWithOneTwoAndThreeWorkers) {
  const int domain = 151;
  const Spec spec;
  const std::string reference = reference_digest(spec);
  for (int n = 1; n <= 3; ++n) {
    SCOPED_TRACE(std::to_string(n) + " workers");
    const TestDir tmp(std::to_string(n));
    const std::string& dir = tmp.path();
    std::vector<std::unique_ptr<Child>> workers;
    for (int i = 0; i < n; ++i) {
      const std::string name = "w" + std::to_string(i);
      workers.push_back(std::make_unique<Child>(worker_args(domain, name), dir, name));
    }
    Child coordinator(coordinator_args(domain, dir, spec, n), dir, "coordinator");
    const nlohmann::json j = finish(coordinator);
    EXPECT_EQ(j["digest"], reference);
    Child digest({"digest", "--db", dir + "/run.db"}, dir, "digest");
    EXPECT_EQ(digest.wait(60.0), std::optional<int>(0));
    EXPECT_EQ(digest.out(), reference + "\n");
    EXPECT_EQ(j["counters"].value("workers_seen", 0), n);
    EXPECT_EQ(j["counters"].value("rounds_failed", 1), 0);
    for (auto& w : workers) {
      EXPECT_GT(count(w->err(), "published batch"), 0u) << "a worker got no work";
      stop_worker(*w);
    }
  }
}

TEST(Runtime, AWorkerKilledInTheMiddleOfABatchChangesNothing) {
  const int domain = 152;
  const Spec spec = kLongSpec;
  const TestDir tmp("kill");
  const std::string& dir = tmp.path();
  Child a(worker_args(domain, "a"), dir, "a");
  Child b(worker_args(domain, "b"), dir, "b");
  Child coordinator(coordinator_args(domain, dir, spec, 2), dir, "coordinator");
  const std::string in_hand = stop_in_the_middle_of_a_batch(a);
  ASSERT_FALSE(in_hand.empty()) << a.err();
  a.signal(SIGKILL);
  EXPECT_EQ(a.wait(30.0), std::optional<int>(128 + SIGKILL));
  const nlohmann::json j = finish(coordinator);
  EXPECT_EQ(j["digest"], reference_digest(spec));
  EXPECT_GE(j["counters"].value("batches_reissued", 0), 1);
  EXPECT_EQ(j["counters"].value("workers_lost", 0), 1);
  stop_worker(b);
}

TEST(Runtime, AStoppedWorkerLosesItsBatchAndItsStaleResultIsIgnored) {
  const int domain = 153;
  // Census batches of 24 creatures: the stopped worker still has about a
  // second of work when it is continued, so its stale result is published
  // after the coordinator has rediscovered it.
  const Spec spec = kLongSpec;
  const TestDir tmp("stop");
  const std::string& dir = tmp.path();
  Child a(worker_args(domain, "a"), dir, "a");
  Child b(worker_args(domain, "b"), dir, "b");
  Child coordinator(coordinator_args(domain, dir, spec, 2, 24), dir, "coordinator");
  const std::string in_hand = stop_in_the_middle_of_a_batch(a);
  ASSERT_FALSE(in_hand.empty()) << a.err();
  // Its liveliness lease expires, its batches go back to the queue.
  ASSERT_TRUE(wait_for([&] { return count(coordinator.err(), " lost; ") > 0; }, 60.0)) << coordinator.err();
  EXPECT_GE(count(coordinator.err(), "revoked (worker"), 1u) << coordinator.err();
  a.signal_group(SIGCONT);
  // It finishes the stale batch and publishes it; the coordinator ignores it.
  EXPECT_TRUE(wait_for([&] { return count(a.err(), "published " + in_hand) > 0; }, 120.0)) << a.err();
  const nlohmann::json j = finish(coordinator);
  EXPECT_EQ(j["digest"], reference_digest(spec));
  EXPECT_GE(j["counters"].value("batches_reissued", 0), 1);
  EXPECT_GE(j["counters"].value("results_late", 0), 1) << "the stale result was not seen";
  EXPECT_EQ(j["counters"].value("results_foreign", 1), 0);
  stop_worker(a);
  stop_worker(b);
}

TEST(Runtime, WorkersStartedBeforeTheCoordinatorAndInTheMiddleGetWork) {
  const int domain = 154;
  const Spec spec = kLongSpec;
  const TestDir tmp("late");
  const std::string& dir = tmp.path();
  Child early(worker_args(domain, "early"), dir, "early");
  ASSERT_TRUE(wait_for([&] { return count(early.err(), "serving with") > 0; }, 60.0)) << early.err();
  Child coordinator(coordinator_args(domain, dir, spec, 1), dir, "coordinator");
  ASSERT_TRUE(wait_for([&] { return count(early.err(), "published batch") >= 5; }, 120.0)) << early.err();
  Child late(worker_args(domain, "late"), dir, "late");
  const nlohmann::json j = finish(coordinator);
  EXPECT_EQ(j["digest"], reference_digest(spec));
  EXPECT_EQ(j["counters"].value("workers_seen", 0), 2);
  EXPECT_GT(count(late.err(), "published batch"), 0u) << "the worker added mid-run got no work";
  stop_worker(early);
  stop_worker(late);
}

TEST(Runtime, ACoordinatorKilledMidRunResumesFromTheDatabase) {
  const int domain = 156;
  const Spec spec = kLongSpec;
  const TestDir tmp("restart");
  const std::string& dir = tmp.path();
  Child a(worker_args(domain, "a"), dir, "a");
  Child b(worker_args(domain, "b"), dir, "b");
  {
    Child first(coordinator_args(domain, dir, spec, 2), dir, "first");
    // Kill it once some steps are committed and batches are out.
    ASSERT_TRUE(wait_for([&] { return count(a.err(), "published batch") + count(b.err(), "published batch") >= 12; },
                         120.0));
    first.signal(SIGKILL);
    EXPECT_EQ(first.wait(30.0), std::optional<int>(128 + SIGKILL));
  }
  // The same database, no topology: it resumes the running experiment.
  Child second({"coordinator", "--db", dir + "/run.db", "--domain", std::to_string(domain), "--batch-creatures", "3",
                "--min-workers", "2", "--timeout", std::to_string(kRunTimeout), "--sync", "normal", "--json"},
               dir, "second");
  const nlohmann::json j = finish(second);
  EXPECT_EQ(j["digest"], reference_digest(spec));
  ASSERT_EQ(j["experiments"].size(), 1u);
  EXPECT_EQ(j["experiments"][0]["status"], "finished");
  EXPECT_GE(count(second.err(), "resuming experiment"), 1u) << second.err();
  stop_worker(a);
  stop_worker(b);
}

// Talks to a worker process directly through the coordinator's transport.
class Link {
 public:
  explicit Link(int domain) {
    setenv("CYCLONEDDS_URI", loopback_config_uri().c_str(), 1);
    auto t = coordinator::DdsCoordinatorTransport::create(static_cast<std::uint32_t>(domain));
    EXPECT_TRUE(t.ok()) << t.status().to_string();
    if (t.ok()) transport_ = std::move(t).value();
  }
  bool ok() const { return transport_ != nullptr; }
  coordinator::DdsCoordinatorTransport& transport() { return *transport_; }

  // Takes events until one satisfies `pick` (true) or timeout_s passes.
  bool await(const std::function<bool(const coordinator::TransportEvent&)>& pick, double timeout_s) {
    return wait_for([&] {
      std::vector<coordinator::TransportEvent> events;
      EXPECT_TRUE(transport_->take_events(events).is_ok());
      bool found = false;
      for (const auto& e : events) found = pick(e) || found;
      return found;
    }, timeout_s);
  }
  std::optional<proto::BatchResult> result_of(const proto::BatchAssignment& b) {
    std::optional<proto::BatchResult> got;
    await([&](const coordinator::TransportEvent& e) {
      const auto* r = std::get_if<proto::BatchResult>(&e);
      if (r != nullptr && r->batch_id == b.batch_id) got = *r;
      return got.has_value();
    }, 60.0);
    return got;
  }

 private:
  std::unique_ptr<coordinator::DdsCoordinatorTransport> transport_;
};

proto::BatchAssignment one_creature(const std::string& worker, std::uint64_t id, std::vector<std::uint8_t> genome) {
  proto::BatchAssignment b;
  b.worker_id = worker;
  b.session = 77;
  b.batch_id = id;
  b.attempt = 1;
  b.settings.task.eval_seconds = 1.0;
  b.tournaments.push_back({0, 9, {{0, std::move(genome)}}});
  return b;
}

TEST(Runtime, AMalformedBatchGetsAnErrorResultAndTheWorkerGoesOn) {
  const int domain = 155;
  const TestDir tmp("malformed");
  const std::string& dir = tmp.path();
  Link link(domain);
  ASSERT_TRUE(link.ok());
  Child w(worker_args(domain, "w"), dir, "w");
  std::string id;
  ASSERT_TRUE(link.await([&](const coordinator::TransportEvent& e) {
    if (const auto* s = std::get_if<proto::WorkerStatus>(&e)) id = s->worker_id;
    return !id.empty();
  }, 60.0)) << w.err();

  Rng rng(3);
  const std::vector<std::uint8_t> genome = proto::encode_genome(proto::random_genome(rng));

  proto::BatchAssignment bad_task = one_creature(id, 1, genome);
  bad_task.settings.task.kind = static_cast<proto::TaskKind>(9);
  ASSERT_TRUE(link.transport().send_batch(bad_task).is_ok());
  auto r1 = link.result_of(bad_task);
  ASSERT_TRUE(r1.has_value());
  EXPECT_FALSE(r1->ok);
  EXPECT_NE(r1->error.find("task.kind"), std::string::npos) << r1->error;

  proto::BatchAssignment empty = one_creature(id, 2, genome);
  empty.tournaments.clear();
  ASSERT_TRUE(link.transport().send_batch(empty).is_ok());
  auto r2 = link.result_of(empty);
  ASSERT_TRUE(r2.has_value());
  EXPECT_FALSE(r2->ok);
  EXPECT_NE(r2->error.find("tournaments"), std::string::npos) << r2->error;

  proto::BatchAssignment garbage = one_creature(id, 3, {0x4d, 0x47, 0x47, 1, 0xff, 0xff});
  ASSERT_TRUE(link.transport().send_batch(garbage).is_ok());
  auto r3 = link.result_of(garbage);
  ASSERT_TRUE(r3.has_value());
  ASSERT_TRUE(r3->ok) << r3->error;
  ASSERT_EQ(r3->creatures.size(), 1u);
  EXPECT_FALSE(r3->creatures[0].result.valid);
  EXPECT_EQ(r3->creatures[0].result.failure, proto::Failure::kInvalidGenome);
  EXPECT_FALSE(r3->creatures[0].result.detail.empty());

  // Still serving: a good batch is evaluated like in this process.
  proto::BatchAssignment good = one_creature(id, 4, genome);
  ASSERT_TRUE(link.transport().send_batch(good).is_ok());
  auto r4 = link.result_of(good);
  ASSERT_TRUE(r4.has_value());
  ASSERT_TRUE(r4->ok) << r4->error;
  const proto::EvalResult here = worker::evaluate_encoded(genome, good.settings.task, good.settings.physics, 9);
  EXPECT_EQ(r4->creatures[0].result.state_digest, here.state_digest);
  EXPECT_EQ(r4->creatures[0].result.fitness, here.fitness);

  // SIGTERM: it withdraws and exits 0; the coordinator side sees it leave.
  w.signal(SIGTERM);
  EXPECT_EQ(w.wait(60.0), std::optional<int>(0)) << w.err();
  EXPECT_TRUE(link.await([&](const coordinator::TransportEvent& e) {
    const auto* lost = std::get_if<coordinator::WorkerLost>(&e);
    return lost != nullptr && lost->worker_id == id;
  }, 30.0));
}

// Runs `args` to its end; its exit status (nullopt: still running after 120 s).
std::optional<int> run_cli(const std::vector<std::string>& args, const std::string& dir, const std::string& name,
                           std::string* out = nullptr, std::string* err = nullptr) {
  Child c(args, dir, name);
  const auto status = c.wait(120.0);
  if (out != nullptr) *out = c.out();
  if (err != nullptr) *err = c.err();
  return status;
}

// What `status`, `status --json`, `digest` and `plot` say about the
// evaluation mode of a database's one experiment.
struct ModeReport {
  std::string text;
  nlohmann::json json;
  std::string digest_out;
  std::string digest_err;
  std::string svg;
};

ModeReport mode_report(const std::string& dir, const std::string& db) {
  ModeReport r;
  std::string err;
  EXPECT_EQ(run_cli({"status", "--db", db}, dir, "status", &r.text, &err), std::optional<int>(0)) << err;
  std::string json;
  EXPECT_EQ(run_cli({"status", "--db", db, "--json"}, dir, "status-json", &json, &err), std::optional<int>(0)) << err;
  r.json = nlohmann::json::parse(json, nullptr, false);
  EXPECT_EQ(run_cli({"digest", "--db", db}, dir, "digest", &r.digest_out, &r.digest_err), std::optional<int>(0));
  EXPECT_EQ(run_cli({"plot", "--db", db, "--out", dir + "/fig.svg"}, dir, "plot", nullptr, &err),
            std::optional<int>(0))
      << err;
  std::ifstream in(dir + "/fig.svg");
  r.svg.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return r;
}

constexpr const char* kStandInNote =
    "BENCHMARK STAND-IN run: fitness is a hash of genome and seed, not physics; the results mean nothing";

TEST(Runtime, AStandInRunIsRecordedAndEveryViewSaysSoAndAPhysicsRunDoesNot) {
  const int domain = 157;
  const Spec spec;
  const TestDir tmp("stand-in");
  const std::string& dir = tmp.path();
  {
    std::vector<std::string> w_args = worker_args(domain, "bench");
    w_args.push_back("--bench-stand-in");
    Child w(w_args, dir, "w");
    std::vector<std::string> c_args = coordinator_args(domain, dir, spec, 1);
    c_args.push_back("--bench-stand-in");
    Child coordinator(c_args, dir, "coordinator");
    const nlohmann::json j = finish(coordinator);
    EXPECT_EQ(j["counters"].value("rounds_failed", 1), 0);
    stop_worker(w);
  }
  const ModeReport stand_in = mode_report(dir, dir + "/run.db");
  EXPECT_NE(stand_in.text.find("\"runtime-test\": finished, seed 5, evaluation stand_in\n  " +
                               std::string(kStandInNote) + "\n"),
            std::string::npos)
      << stand_in.text;
  ASSERT_FALSE(stand_in.json.is_discarded());
  EXPECT_EQ(stand_in.json["experiments"][0]["evaluation"], "stand_in");
  EXPECT_EQ(stand_in.digest_out.size(), 33u) << stand_in.digest_out;  // the hash alone
  EXPECT_EQ(stand_in.digest_err, "digest: note: experiment 1 \"runtime-test\": " + std::string(kStandInNote) + "\n");
  EXPECT_NE(stand_in.svg.find("<desc id=\"figure-note\">" + std::string(kStandInNote) + "</desc>"),
            std::string::npos);

  // A coordinator in the other mode refuses to continue it.
  std::string err;
  EXPECT_EQ(run_cli({"coordinator", "--db", dir + "/run.db", write_topology(dir, spec), "--domain",
                     std::to_string(domain), "--timeout", "60", "--quiet"},
                    dir, "physics-coordinator", nullptr, &err),
            std::optional<int>(2));
  EXPECT_NE(err.find("is evaluated in stand_in mode and this coordinator evaluates in physics mode"),
            std::string::npos)
      << err;

  // The same topology evaluated with physics (in process) says nothing of the kind.
  const TestDir ptmp("physics");
  const std::string& pdir = ptmp.path();
  EXPECT_EQ(run_cli({"run", write_topology(pdir, spec), "--db", pdir + "/ref.db", "--workers", "0", "--quiet"},
                    pdir, "run", nullptr, &err),
            std::optional<int>(0))
      << err;
  const ModeReport physics = mode_report(pdir, pdir + "/ref.db");
  EXPECT_NE(physics.text.find(", evaluation physics\n"), std::string::npos) << physics.text;
  EXPECT_EQ(physics.text.find("STAND-IN"), std::string::npos) << physics.text;
  ASSERT_FALSE(physics.json.is_discarded());
  EXPECT_EQ(physics.json["experiments"][0]["evaluation"], "physics");
  EXPECT_EQ(physics.digest_out, reference_digest(spec) + "\n");
  EXPECT_EQ(physics.digest_err, "");
  EXPECT_EQ(physics.svg.find("figure-note"), std::string::npos);
  EXPECT_NE(physics.digest_out, stand_in.digest_out);
}

TEST(Runtime, AWorkerNameWithASeparatorIsRefused) {
  const TestDir tmp("bad-name");
  const std::string& dir = tmp.path();
  for (const std::string bad : {"a,b", "a;b", "a b", "tab\there", "*"}) {
    std::string err;
    EXPECT_EQ(run_cli({"worker", "--name", bad, "--domain", "159"}, dir, "w", nullptr, &err), std::optional<int>(2))
        << bad;
    EXPECT_NE(err.find("--name: '"), std::string::npos) << err;
    EXPECT_NE(err.find("a worker name may not contain"), std::string::npos) << err;
  }
  std::string err;
  run_cli({"worker", "--name", "a,b", "--domain", "159"}, dir, "w", nullptr, &err);
  EXPECT_NE(err.find("--name: 'a,b': ',' at byte 1"), std::string::npos) << err;
}

TEST(Runtime, AWorkerStatusWhoseNameHoldsASeparatorIsRejectedNamingTheField) {
  const int domain = 158;
  Link link(domain);
  ASSERT_TRUE(link.ok());
  const std::string id = "a,b.host.1.0000000000000001";
  auto w = worker::DdsWorkerTransport::create(id, static_cast<std::uint32_t>(domain));
  ASSERT_TRUE(w.ok()) << w.status().to_string();
  proto::WorkerStatus status;
  status.worker_id = id;
  status.name = "a,b";
  status.host = "host";
  status.capacity = 1;
  status.free_capacity = 1;
  ASSERT_TRUE((*w)->publish_status(status).is_ok());
  std::optional<coordinator::TransportRefusal> refused;
  bool seen_worker = false;
  ASSERT_TRUE(link.await([&](const coordinator::TransportEvent& e) {
    if (std::holds_alternative<proto::WorkerStatus>(e)) seen_worker = true;
    if (const auto* r = std::get_if<coordinator::TransportRefusal>(&e)) refused = *r;
    return refused.has_value();
  }, 60.0));
  EXPECT_EQ(refused->message, proto::Incoming::kWorkerStatus);
  EXPECT_EQ(refused->kind, proto::Refusal::kMalformed);
  EXPECT_EQ(refused->detail.rfind("worker_id: 'a,b.host.1.0000000000000001': ',' at byte 1", 0), 0u)
      << refused->detail;
  EXPECT_FALSE(seen_worker);
}

}  // namespace
}  // namespace mg::testing
