// The experiment runner over a fake evaluator: pools and promotions,
// Tier-2 seeding, replicas, restart from the database, several experiments
// sharing a backend, cancellation, failing batches and grounds.
#include <sqlite3.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/pools.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "proto/genome/binary_codec.h"
#include "tests/support/test_data.h"
#include "tests/support/test_dir.h"
#include "tests/support/wait.h"
#include "tests/unit/coordinator/test_util.h"

namespace mg::coordinator {
namespace {

constexpr double kDeadline = 60.0;  // seconds; only a fault reaches it


// tests/data/two_tier.toml (three walking replicas promote into a pool, a
// Tier-2 light ground starts from it) named `name` with `seed`, and the
// first `extra_from` replaced by `extra_to`.
std::string text(const std::string& name = "a", int seed = 5, const std::string& extra_from = "",
                 const std::string& extra_to = "") {
  std::string t = mg::testing::fill_test_data(
      "two_tier.toml", {{"name", name},
                        {"seed", std::to_string(seed)},
                        {"walk", "replicas = 3\npopulation = 9\ntournaments = 12\neval_seconds = 1"},
                        {"more_grounds", ""},
                        {"vision", "\"svd\", \"sva\""},
                        {"follow", "population = 9\ntournaments = 9\neval_seconds = 1"},
                        {"light", "start_distance = 5.0, sensing_radius = 10.0"}});
  if (!extra_from.empty()) t = mg::testing::replace_once(t, extra_from, extra_to);
  return t;
}

Topology topo(const std::string& t) {
  auto parsed = parse_topology(t, "t.toml");
  EXPECT_TRUE(parsed.ok()) << parsed.status().message();
  return std::move(parsed).value();
}

// Evaluates everything queued on collect() and returns it newest first, so
// results arrive out of submission order.
class ReversingBackend : public EvalBackend {
 public:
  explicit ReversingBackend(std::size_t capacity) : capacity_(capacity) {}
  std::size_t free_slots() const override { return capacity_ - queue_.size(); }
  Status submit(std::uint64_t key, RoundPlan& plan) override {
    queue_.emplace_back(key, plan.batch);
    ++submitted;
    return Status::ok();
  }
  Result<std::vector<BatchDone>> collect(std::chrono::milliseconds) override {
    // The runner has applied (and pushed to its writer) every batch that
    // earlier calls returned.
    handed_back_before_this_collect = handed_back_;
    std::vector<BatchDone> out;
    while (!queue_.empty()) {
      BatchDone d;
      d.key = queue_.back().first;
      d.workers = {"reverse"};
      if (fail_every > 0 && ++count_ % fail_every == 0) {
        d.results = Status::io_error("worker lost");
      } else {
        d.results = eval_.evaluate(queue_.back().second);
      }
      queue_.pop_back();
      out.push_back(std::move(d));
    }
    handed_back_ += static_cast<int>(out.size());
    return out;
  }
  void discard(std::uint64_t key) override {
    queue_.erase(std::remove_if(queue_.begin(), queue_.end(), [&](const auto& q) { return q.first == key; }),
                 queue_.end());
  }
  int fail_every = 0;  // every n-th batch fails
  int submitted = 0;
  // Batches returned by collect() before its latest call; read by the
  // runner's writer thread.
  std::atomic<int> handed_back_before_this_collect{0};

 private:
  int handed_back_ = 0;
  std::size_t capacity_;
  std::deque<std::pair<std::uint64_t, EvalBatch>> queue_;
  testing::FakeEvaluator eval_;
  int count_ = 0;
};

struct Env {
  mg::testing::TestDir dir;
  std::string path = dir.file("r.db");
  std::unique_ptr<Store> store;
  testing::FakeEvaluator eval;
  InProcessBackend backend{eval, "fake"};
  std::vector<RunnerEvent> events;

  Env() { reopen(); }
  // kTrust: for a file damaged on purpose, so the runner meets the rows.
  void reopen(Store::Check check = Store::Check::kVerify) {
    store.reset();
    auto s = Store::open(path, Store::Mode::kReadWrite, Store::Sync::kNormal, check);
    ASSERT_TRUE(s.ok()) << s.status().message();
    store = std::move(s).value();
  }
  // commit_queue 0: each step is committed inside the poll() that applied
  // it, so a stop after N commit events leaves exactly N steps stored.
  RunnerOptions options(std::size_t commit_queue = StepWriter::kDefaultQueued) {
    RunnerOptions o;
    o.on_event = [this](const RunnerEvent& e) { events.push_back(e); };
    o.commit_queue = commit_queue;
    return o;
  }
  std::string digest(std::int64_t id) {
    auto d = store->experiment_digest(id);
    EXPECT_TRUE(d.ok()) << d.status().message();
    return d.ok() ? d->hex() : "";
  }
  // Raw read access for checks the Store API does not offer.
  std::vector<std::vector<std::string>> query(const std::string& sql) {
    std::vector<std::vector<std::string>> rows;
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_stmt* st = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    while (sqlite3_step(st) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int c = 0; c < sqlite3_column_count(st); ++c) {
        if (sqlite3_column_type(st, c) == SQLITE_FLOAT) {
          char buf[40];
          std::snprintf(buf, sizeof buf, "%.17g", sqlite3_column_double(st, c));
          row.emplace_back(buf);
          continue;
        }
        const auto* p = sqlite3_column_text(st, c);
        row.emplace_back(p != nullptr ? reinterpret_cast<const char*>(p) : "NULL");
      }
      rows.push_back(std::move(row));
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
    return rows;
  }
};

std::string run_alone(const std::string& t) {
  Env env;
  Runner runner(*env.store, env.backend, env.options());
  auto id = runner.submit(topo(t));
  EXPECT_TRUE(id.ok()) << id.status().message();
  EXPECT_TRUE(runner.run().is_ok());
  return env.digest(*id);
}

TEST(Runner, RunsATwoTierTopologyToTheEnd) {
  Env env;
  Runner runner(*env.store, env.backend, env.options());
  auto id = runner.submit(topo(text()));
  ASSERT_TRUE(id.ok()) << id.status().message();
  ASSERT_TRUE(runner.run().is_ok());
  EXPECT_FALSE(runner.has_work());
  auto e = env.store->experiment(*id);
  EXPECT_EQ(e->status, ExperimentStage::kFinished) << e->error;
  auto grounds = env.store->grounds(*id);
  ASSERT_EQ(grounds->size(), 4u);
  for (const GroundRow& g : *grounds) {
    EXPECT_EQ(g.status, GroundStage::kFinished) << g.label << ": " << g.error;
    EXPECT_EQ(g.tournaments_done, g.tier == 1 ? 12 : 9);
  }
  // The Tier-2 ground starts only after every Tier-1 replica has finished.
  std::size_t last_walk_finished = 0;
  std::size_t follow_started = 0;
  for (std::size_t i = 0; i < env.events.size(); ++i) {
    const RunnerEvent& ev = env.events[i];
    if (ev.kind == RunnerEvent::Kind::kGroundFinished && ev.ground.rfind("walk", 0) == 0) last_walk_finished = i;
    if (ev.kind == RunnerEvent::Kind::kGroundStarted && ev.ground == "follow") follow_started = i;
  }
  EXPECT_GT(follow_started, last_walk_finished);
  EXPECT_EQ(env.digest(*id), run_alone(text()));  // deterministic
  EXPECT_NE(run_alone(text("a", 6)), run_alone(text()));
}

// The Tier-1 grounds are made together, on several threads: each stored
// initial population is the one Ground::create makes alone, on this thread.
TEST(Runner, GroundsMadeTogetherStoreThePopulationsMadeAlone) {
  Env env;
  Runner runner(*env.store, env.backend, env.options());
  const Topology t = topo(text());
  auto id = runner.submit(t);
  ASSERT_TRUE(id.ok()) << id.status().message();
  ASSERT_TRUE(runner.run().is_ok());
  auto grounds = env.store->grounds(*id);
  ASSERT_TRUE(grounds.ok());
  const std::vector<GroundInstance> instances = expand_instances(t);
  int checked = 0;
  for (std::size_t i = 0; i < instances.size(); ++i) {
    if (t.grounds[static_cast<std::size_t>(instances[i].ground)].tier != 1) continue;
    auto alone = Ground::create(instance_spec(t, instances[i]));
    ASSERT_TRUE(alone.ok());
    for (const Individual& ind : alone->state().population) {
      const auto stored = env.query("SELECT hex(genome), born_step FROM individuals WHERE ground_id = " +
                                    std::to_string((*grounds)[i].id) + " AND individual = " + std::to_string(ind.id));
      ASSERT_EQ(stored.size(), 1u);
      EXPECT_EQ(stored[0][0], testing::encoded_hex(ind.genome)) << instances[i].label << " individual " << ind.id;
      EXPECT_EQ(stored[0][1], "0");
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 * 9);  // three walk replicas of nine
}

TEST(Runner, APoolHoldsExactlyTheTopKOfEachFinishedTier1Ground) {
  Env env;
  Runner runner(*env.store, env.backend, env.options());
  auto id = runner.submit(topo(text()));
  ASSERT_TRUE(runner.run().is_ok());
  auto grounds = env.store->grounds(*id);
  auto promotions = env.store->promotions(*id);
  ASSERT_TRUE(promotions.ok());
  EXPECT_EQ(promotions->size(), 6u);
  for (const GroundRow& g : *grounds) {
    if (g.tier != 1) continue;
    // Independently: the final population from the stored state, ranked.
    auto stored = env.store->ground_state(g.id);
    ASSERT_TRUE(stored.ok() && stored->has_value());
    std::vector<Individual> candidates;
    for (const Individual& ind : (*stored)->state.population) {
      if (ind.evaluated && ind.valid) candidates.push_back(ind);
    }
    std::sort(candidates.begin(), candidates.end(), [](const Individual& a, const Individual& b) {
      return a.fitness > b.fitness || (a.fitness == b.fitness && a.id < b.id);
    });
    std::vector<std::uint64_t> expected;
    for (std::size_t i = 0; i < std::min<std::size_t>(2, candidates.size()); ++i) expected.push_back(candidates[i].id);
    std::vector<std::uint64_t> got;
    for (const PromotionRow& p : *promotions) {
      if (p.ground_id == g.id) got.push_back(p.individual);
    }
    EXPECT_EQ(got, expected) << g.label;
    // The promoted fitness is that individual's latest evaluation.
    for (const PromotionRow& p : *promotions) {
      if (p.ground_id != g.id) continue;
      const auto rows = env.query("SELECT fitness FROM evaluations WHERE ground_id = " + std::to_string(g.id) +
                                  " AND individual = " + std::to_string(p.individual) +
                                  " ORDER BY step DESC, item DESC LIMIT 1");
      ASSERT_EQ(rows.size(), 1u);
      EXPECT_DOUBLE_EQ(std::stod(rows[0][0]), p.fitness);
    }
  }
}

proto::Genome morphology(proto::Genome g) {
  for (proto::Node& n : g.nodes) n.brain = {};
  g.global = {};
  return g;
}

// The network without its weights.
proto::Genome topology_of(proto::Genome g) {
  for (proto::Node& n : g.nodes) {
    for (proto::NeuralLink& l : n.brain.links) l.weight = 0.0;
  }
  for (proto::NeuralLink& l : g.global.links) l.weight = 0.0;
  return g;
}

// source.paired: replica r of every paired ground of a pool starts from the
// same member (a paired comparison of settings), whatever its vision; an
// unpaired ground keeps its own draw.
TEST(Runner, ReplicaROfEveryPairedGroundStartsFromTheSameSeed) {
  const std::string paired = "source = { pool = \"walkers\", paired = true }\nreplicas = 4";
  const std::string more =
      "[[grounds]]\nname = \"follow-b\"\ntier = 2\ntask = \"light\"\n" + paired +
      "\nvision = [\"sva\", \"svaz\"]\npopulation = 9\ntournaments = 3\neval_seconds = 1\n"
      "light = { start_distance = 5.0, sensing_radius = 10.0 }\n"
      "[[grounds]]\nname = \"follow-c\"\ntier = 2\ntask = \"light\"\nsource = { pool = \"walkers\" }\n"
      "replicas = 4\nvision = [\"svd\"]\npopulation = 9\ntournaments = 3\neval_seconds = 1\n"
      "light = { start_distance = 5.0, sensing_radius = 10.0 }\n";
  std::string t = text("paired", 5, "source = { pool = \"walkers\" }", paired);
  t = mg::testing::replace_once(t, "promotion = { pool = \"walkers\", best = 2 }\n",
                                "promotion = { pool = \"walkers\", best = 2 }\n" + more);
  Env env;
  Runner runner(*env.store, env.backend, env.options());
  auto id = runner.submit(topo(t));
  ASSERT_TRUE(id.ok()) << id.status().message();
  ASSERT_TRUE(runner.run().is_ok());
  auto grounds = env.store->grounds(*id);
  ASSERT_TRUE(grounds.ok());
  auto promotions = env.store->promotions(*id);
  ASSERT_EQ(promotions->size(), 6u);  // 3 walkers x best 2
  std::map<std::string, std::int64_t> seed_of;
  for (const GroundRow& g : *grounds) {
    if (g.tier != 2) continue;
    ASSERT_TRUE(g.seed_promotion.has_value()) << g.label;
    seed_of[g.label] = *g.seed_promotion;
    if (g.label.rfind("follow-c#", 0) == 0) {
      EXPECT_EQ((*promotions)[choose_seed_member(g.seed, promotions->size())].id, *g.seed_promotion) << g.label;
    }
  }
  std::set<std::int64_t> paired_seeds;
  for (int r = 0; r < 4; ++r) {
    const std::string a = "follow#" + std::to_string(r);
    const std::string b = "follow-b#" + std::to_string(r);
    ASSERT_EQ(seed_of.count(a), 1u);
    ASSERT_EQ(seed_of.count(b), 1u);
    EXPECT_EQ(seed_of[a], seed_of[b]) << "replica " << r;
    paired_seeds.insert(seed_of[a]);
  }
  // The pairing is per replica, not one seed for all.
  EXPECT_GT(paired_seeds.size(), 1u);
}

TEST(Runner, EveryTier2IndividualHasItsSeedsMorphology) {
  Env env;
  Runner runner(*env.store, env.backend, env.options());
  auto id = runner.submit(topo(text()));
  ASSERT_TRUE(runner.run().is_ok());
  auto grounds = env.store->grounds(*id);
  const GroundRow& follow = grounds->back();
  ASSERT_EQ(follow.tier, 2);
  ASSERT_TRUE(follow.seed_promotion.has_value());
  auto promotions = env.store->promotions(*id);
  const PromotionRow* seed_row = nullptr;
  for (const PromotionRow& p : *promotions) {
    if (p.id == *follow.seed_promotion) seed_row = &p;
  }
  ASSERT_NE(seed_row, nullptr);
  // The draw is the documented one: member choose_seed_member(seed) of the pool.
  EXPECT_EQ(&(*promotions)[choose_seed_member(follow.seed, promotions->size())], seed_row);
  auto seed = env.store->genome(seed_row->ground_id, seed_row->individual);
  ASSERT_TRUE(seed.ok());
  const auto rows = env.query("SELECT individual, operator FROM individuals WHERE ground_id = " +
                              std::to_string(follow.id) + " ORDER BY individual");
  ASSERT_GT(rows.size(), 9u);  // clones and offspring
  std::optional<proto::Genome> first;
  for (const auto& row : rows) {
    auto g = env.store->genome(follow.id, std::stoull(row[0]));
    ASSERT_TRUE(g.ok());
    EXPECT_EQ(morphology(*g), morphology(*seed)) << "individual " << row[0];
    EXPECT_TRUE(row[1] == "clone" || row[1] == "weight_mutation") << row[1];
    // Vision neurons were added to the root, and every individual shares one network topology.
    int vision = 0;
    for (const proto::Neuron& n : g->nodes[0].brain.neurons) vision += proto::is_vision(n.kind) ? 1 : 0;
    EXPECT_EQ(vision, 2);
    if (!first) first = *g;
    EXPECT_EQ(topology_of(*g), topology_of(*first));
  }
}

TEST(Runner, ReplicasGetDifferentDerivedSeedsAndDifferentResults) {
  Env env;
  Runner runner(*env.store, env.backend, env.options());
  auto id = runner.submit(topo(text()));
  ASSERT_TRUE(runner.run().is_ok());
  const auto rows = env.query("SELECT g.seed, s.state_digest, s.rng_key FROM grounds g JOIN ground_states s "
                              "ON s.ground_id = g.id WHERE g.name = 'walk' ORDER BY g.replica");
  ASSERT_EQ(rows.size(), 3u);
  std::set<std::string> seeds, digests, keys;
  for (const auto& r : rows) {
    seeds.insert(r[0]);
    digests.insert(r[1]);
    keys.insert(r[2]);
  }
  EXPECT_EQ(seeds.size(), 3u);
  EXPECT_EQ(keys.size(), 3u);
  EXPECT_EQ(digests.size(), 3u);
  const auto curves = env.query("SELECT group_concat(best, ',') FROM (SELECT ground_id, best FROM tournament_stats "
                                "ORDER BY ground_id, tournaments) GROUP BY ground_id");
  std::set<std::string> distinct;
  for (const auto& c : curves) distinct.insert(c[0]);
  EXPECT_EQ(distinct.size(), curves.size());
}

TEST(Runner, RestartsFromTheDatabaseAtAnyCommitAndReachesTheSameDigest) {
  const std::string t = text();
  const std::string undisturbed = run_alone(t);
  // How many commits a whole run makes.
  int total = 0;
  {
    Env env;
    Runner runner(*env.store, env.backend, env.options());
    ASSERT_TRUE(runner.submit(topo(t)).ok());
    ASSERT_TRUE(runner.run().is_ok());
    for (const RunnerEvent& e : env.events) total += e.kind == RunnerEvent::Kind::kStepCommitted ? 1 : 0;
  }
  ASSERT_GT(total, 20);
  for (int stop_after : {1, 2, 7, total / 2, total - 1}) {
    Env env;
    std::int64_t id = 0;
    {
      // Out of order, three steps in flight: the stop abandons work in flight.
      ReversingBackend backend(3);
      Runner runner(*env.store, backend, env.options(0));
      auto submitted = runner.submit(topo(t));
      ASSERT_TRUE(submitted.ok());
      id = *submitted;
      int commits = 0;
      ASSERT_TRUE(runner.run([&] {
                          commits = 0;
                          for (const RunnerEvent& e : env.events) commits += e.kind == RunnerEvent::Kind::kStepCommitted;
                          return commits >= stop_after;
                        }).is_ok());
      EXPECT_TRUE(runner.has_work());
    }
    env.reopen();  // the process "died": nothing survives but the database
    Runner again(*env.store, env.backend, env.options());
    ASSERT_TRUE(again.attach(id).is_ok());
    ASSERT_TRUE(again.run().is_ok());
    EXPECT_EQ(env.digest(id), undisturbed) << "stopped after " << stop_after << " commits";
    EXPECT_EQ(env.store->experiment(id)->status, ExperimentStage::kFinished);
  }
}

TEST(Runner, RestartsAfterAStopWithStepsStillQueuedForTheWriter) {
  const std::string t = text();
  const std::string undisturbed = run_alone(t);
  for (int stop_after : {1, 5, 20}) {
    Env env;
    std::int64_t id = 0;
    int seen = 0;
    {
      ReversingBackend backend(3);
      Runner runner(*env.store, backend, env.options());
      auto submitted = runner.submit(topo(t));
      ASSERT_TRUE(submitted.ok());
      id = *submitted;
      ASSERT_TRUE(runner.run([&] {
                          seen = 0;
                          for (const RunnerEvent& e : env.events) seen += e.kind == RunnerEvent::Kind::kStepCommitted;
                          return seen >= stop_after;
                        }).is_ok());
    }
    // run() returned after the writer had committed every step applied,
    // the ones whose events came before the stop and any queued behind them.
    const auto stored = env.query("SELECT count(*) FROM rounds");
    ASSERT_EQ(stored.size(), 1u);
    EXPECT_GE(std::stoi(stored[0][0]), seen);
    env.reopen();
    Runner again(*env.store, env.backend, env.options());
    ASSERT_TRUE(again.attach(id).is_ok());
    ASSERT_TRUE(again.run().is_ok());
    EXPECT_EQ(env.digest(id), undisturbed) << "stopped after " << stop_after << " commits";
  }
}

TEST(Runner, StepsWaitingForTheWriterAreCommittedTogetherWithTheSameDigest) {
  const std::string t = text();
  const std::string undisturbed = run_alone(t);
  for (std::size_t queue : {std::size_t{0}, std::size_t{1}, std::size_t{4}, StepWriter::kDefaultQueued}) {
    Env env;
    ReversingBackend backend(3);
    int transactions = 0;
    // With room for two waiting steps, the first step's transaction is held
    // until the runner has applied two more steps (it has called collect()
    // again after three batches came back), so they wait behind it.
    env.store->set_commit_hook([&](std::string_view what) {
      if (what != "commit_step") return;
      if (transactions++ == 0 && queue >= 2) {
        EXPECT_TRUE(mg::testing::wait_for([&] { return backend.handed_back_before_this_collect >= 3; }, kDeadline));
      }
    });
    Runner runner(*env.store, backend, env.options(queue));
    auto id = runner.submit(topo(t));
    ASSERT_TRUE(id.ok());
    ASSERT_TRUE(runner.run().is_ok());
    env.store->set_commit_hook({});
    EXPECT_EQ(env.digest(*id), undisturbed) << "queue " << queue;
    int steps = 0;
    for (const RunnerEvent& e : env.events) steps += e.kind == RunnerEvent::Kind::kStepCommitted;
    const auto rounds = env.query("SELECT count(*) FROM rounds");
    EXPECT_EQ(std::stoi(rounds[0][0]), steps) << "one kStepCommitted per stored step";
    if (queue <= 1) {
      EXPECT_EQ(transactions, steps) << "queue " << queue;
    } else {
      EXPECT_LT(transactions, steps) << "queue " << queue << ": no step shared a transaction";
    }
  }
}

TEST(Runner, ResultsInAnyOrderAndRetriedBatchesGiveTheSameDigest) {
  const std::string t = text();
  Env env;
  ReversingBackend backend(4);
  backend.fail_every = 5;  // every fifth batch is lost once and evaluated again
  Runner runner(*env.store, backend, env.options());
  auto id = runner.submit(topo(t));
  ASSERT_TRUE(runner.run().is_ok());
  EXPECT_EQ(env.store->experiment(*id)->status, ExperimentStage::kFinished);
  EXPECT_EQ(env.digest(*id), run_alone(t));
}

TEST(Runner, TwoExperimentsShareTheBackendFairlyAndMatchTheirSoloDigests) {
  const std::string ta = text("a", 5);
  const std::string tb = text("b", 77, "tournaments = 9\n", "tournaments = 15\n");
  Env env;
  std::int64_t a = 0, b = 0;
  std::int64_t worst_gap = 0;
  bool both_running = true;
  Runner* rp = nullptr;
  // Each step committed in the poll() that applied it: how far a step's
  // commit lags behind (the writer thread, the machine's load) then plays
  // no part, and the interleaving is the scheduler's alone.
  RunnerOptions options;
  options.commit_queue = 0;
  options.on_event = [&](const RunnerEvent& e) {
    if (e.kind == RunnerEvent::Kind::kExperimentFinished) both_running = false;
    if (e.kind == RunnerEvent::Kind::kStepCommitted && both_running && rp != nullptr && a > 0 && b > 0) {
      worst_gap = std::max(worst_gap, std::abs(rp->evaluations_committed(a) - rp->evaluations_committed(b)));
    }
  };
  Runner runner(*env.store, env.backend, options);
  rp = &runner;
  a = *runner.submit(topo(ta));
  b = *runner.submit(topo(tb));
  ASSERT_TRUE(runner.run().is_ok());
  EXPECT_EQ(env.store->experiment(a)->status, ExperimentStage::kFinished);
  EXPECT_EQ(env.store->experiment(b)->status, ExperimentStage::kFinished);
  EXPECT_EQ(env.digest(a), run_alone(ta));
  EXPECT_EQ(env.digest(b), run_alone(tb));
  EXPECT_NE(env.digest(a), env.digest(b));
  // Interleaved round by round: the evaluations served never drift apart by
  // more than one step (a census pass of 9) while both run.
  EXPECT_LE(worst_gap, 9);
}

// A Tier-1 ground that fills no pool, declared before the one that does,
// and two Tier-2 replicas.
std::string capped_text(const std::string& name, int seed) {
  const std::string t = text(name, seed, "[[grounds]]\nname = \"walk\"",
                             "[[grounds]]\nname = \"solo\"\ntier = 1\ntask = \"walk\"\nreplicas = 2\n"
                             "population = 9\ntournaments = 12\neval_seconds = 1\n\n[[grounds]]\nname = \"walk\"");
  return mg::testing::replace_once(t, "population = 9\ntournaments = 9\n", "replicas = 2\npopulation = 9\ntournaments = 9\n");
}

TEST(Runner, AtMostMaxRunningGroundsRunAtOncePoolFillersFirstWithTheSameDigests) {
  const std::string ta = capped_text("a", 5);
  const std::string tb = capped_text("b", 77);
  Env env;
  std::size_t running = 0;
  std::size_t most = 0;
  std::vector<std::string> started;
  RunnerOptions options;
  options.max_running_grounds = 2;
  options.on_event = [&](const RunnerEvent& e) {
    if (e.kind == RunnerEvent::Kind::kGroundStarted) {
      started.push_back(e.experiment_name + ":" + e.ground);
      most = std::max(most, ++running);
    }
    if (e.kind == RunnerEvent::Kind::kGroundFinished || e.kind == RunnerEvent::Kind::kGroundFailed) --running;
  };
  Runner runner(*env.store, env.backend, options);
  const std::int64_t a = *runner.submit(topo(ta));
  const std::int64_t b = *runner.submit(topo(tb));
  ASSERT_TRUE(runner.run().is_ok());
  EXPECT_EQ(env.store->experiment(a)->status, ExperimentStage::kFinished);
  EXPECT_EQ(env.store->experiment(b)->status, ExperimentStage::kFinished);
  EXPECT_EQ(most, 2u);
  ASSERT_EQ(started.size(), 14u);  // 2 x (2 solo + 3 walk + 2 follow)
  // The pool's fillers before the ground declared ahead of them.
  EXPECT_EQ(started[0], "a:walk#0");
  EXPECT_EQ(started[1], "a:walk#1");
  // The same results as with the default bound (not in force here).
  EXPECT_EQ(env.digest(a), run_alone(ta));
  EXPECT_EQ(env.digest(b), run_alone(tb));
}

TEST(Runner, CancelStopsOneExperimentAndTheOtherFinishes) {
  Env env;
  Runner runner(*env.store, env.backend, env.options());
  const std::int64_t a = *runner.submit(topo(text("a", 5)));
  const std::int64_t b = *runner.submit(topo(text("b", 6)));
  for (int i = 0; i < 6; ++i) ASSERT_TRUE(runner.poll().ok());
  ASSERT_TRUE(runner.cancel(a).is_ok());
  const auto evaluations_at_cancel = env.query("SELECT count(*) FROM evaluations e JOIN grounds g ON g.id = e.ground_id "
                                               "WHERE g.experiment_id = " + std::to_string(a));
  ASSERT_TRUE(runner.run().is_ok());
  EXPECT_EQ(env.store->experiment(a)->status, ExperimentStage::kCancelled);
  EXPECT_EQ(env.store->experiment(b)->status, ExperimentStage::kFinished);
  const auto cancelled = env.store->grounds(a);
  ASSERT_TRUE(cancelled.ok());
  for (const GroundRow& g : *cancelled) EXPECT_EQ(g.status, GroundStage::kCancelled);
  EXPECT_EQ(env.query("SELECT count(*) FROM evaluations e JOIN grounds g ON g.id = e.ground_id "
                      "WHERE g.experiment_id = " + std::to_string(a)),
            evaluations_at_cancel);
  EXPECT_EQ(env.digest(b), run_alone(text("b", 6)));
  // Cancelling an unknown id or an ended experiment is an error; it stays as it is.
  EXPECT_EQ(runner.cancel(99).code(), Status::Code::kNotFound);
  EXPECT_EQ(runner.cancel(b).message(), "experiment 2 has already ended (finished)");
  EXPECT_EQ(env.store->experiment(b)->status, ExperimentStage::kFinished);
}

TEST(Runner, AnEmptyPoolFailsItsTier2GroundWithAReason) {
  Env env;
  Runner runner(*env.store, env.backend, env.options());
  auto id = runner.submit(topo(text("a", 5, "best = 2 }", "threshold = 1e6 }")));
  ASSERT_TRUE(runner.run().is_ok());
  auto e = env.store->experiment(*id);
  EXPECT_EQ(e->status, ExperimentStage::kFailed);
  auto grounds = env.store->grounds(*id);
  EXPECT_EQ(grounds->back().status, GroundStage::kFailed);
  EXPECT_EQ(grounds->back().error, "pool \"walkers\" is empty: the grounds filling it promoted nobody");
  EXPECT_NE(e->error.find("follow: pool \"walkers\" is empty"), std::string::npos) << e->error;
}

TEST(Runner, BatchesThatKeepFailingFailTheirGroundOnly) {
  Env env;
  ReversingBackend backend(1);
  backend.fail_every = 1;  // nothing is ever evaluated
  RunnerOptions options = env.options();
  options.max_batch_retries = 2;
  Runner runner(*env.store, backend, options);
  auto id = runner.submit(topo(text()));
  ASSERT_TRUE(runner.run().is_ok());
  auto grounds = env.store->grounds(*id);
  for (const GroundRow& g : *grounds) {
    EXPECT_EQ(g.status, GroundStage::kFailed) << g.label;
    if (g.tier == 1) {
      EXPECT_EQ(g.error, "step 1 could not be evaluated (3 attempts): worker lost");
    }
  }
  EXPECT_EQ(backend.submitted, 9);  // three attempts for each of the three Tier-1 grounds
}

TEST(Runner, AttachRefusesRowsThatDoNotMatchTheTopology) {
  Env env;
  std::int64_t id = 0;
  {
    Runner runner(*env.store, env.backend, env.options());
    id = *runner.submit(topo(text()));
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(runner.poll().ok());
  }
  env.store.reset();
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(env.path.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "UPDATE ground_states SET state = x'4d474741' WHERE ground_id = 2", nullptr, nullptr,
                           nullptr),
              SQLITE_OK);
    sqlite3_close(db);
  }
  env.reopen(Store::Check::kTrust);
  Runner runner(*env.store, env.backend, env.options());
  const Status s = runner.attach(id);
  EXPECT_EQ(s.code(), Status::Code::kCorruption);
  EXPECT_EQ(s.message().rfind(env.store->path() + ": ground_states row 2: state: ", 0), 0u) << s.message();
  EXPECT_EQ(runner.attach(12345).code(), Status::Code::kNotFound);
}

}  // namespace
}  // namespace mg::coordinator
