// The distributed runtime's two benchmarks (docs/performance.md, "Runtime").
// Loopback only: CYCLONEDDS_URI is set to deploy/dds/loopback.xml with a
// discovery tag of this process; workers are this program started again
// (posix_spawn of /proc/self/exe, so nothing is forked from a process that
// runs DDS threads).
//
//   BM_EndToEndEfficiency   the coordinator (experiment runner, store,
//                           scheduler, DDS) in this process and 2 workers x
//                           1 evaluator process, on a topology of four
//                           Tier-1 grounds; then the same evaluations
//                           (every genome, task and seed that was
//                           evaluated) by 2 standalone processes calling
//                           worker::evaluate in a loop. efficiency =
//                           distributed creature-steps/s / standalone
//                           creature-steps/s (target >= 0.95).
//   BM_CoordinatorCapacity/B/F  BENCHMARK MODE workers (stand-in: no
//                           physics, a stand-in fitness returned at once),
//                           so the coordinator is the bottleneck: its
//                           evaluations scheduled, applied and committed
//                           per second (target >= 100,000/s) with the
//                           whole experiment runner and store (database in
//                           TMPDIR; F = 1 synchronous=FULL, 0 NORMAL), at
//                           most B creatures per batch.
//   BM_GaCapacity/B         the same grounds without the store: scheduled
//                           and applied (GA) per second.
//   BM_GroundSteps          the GA alone (plan and apply with stand-in
//                           results), in this process: no DDS, no store.
//   BM_StoreCommit/G        the store's writer alone: the same steps'
//                           records committed G steps per transaction.
//   BM_SchedulerCapacity/B  fixed rounds without GA or store: what the
//                           scheduler and the DDS transport alone sustain.
//   BM_SecurityCost/S       what DDS Security costs: the same topology run
//                           unsecured, then with every participant
//                           secured (identities made by
//                           deploy/security/morphogrid-pki.sh in TMPDIR),
//                           side by side; ratio = secured / unsecured
//                           evaluations per second. S = 0: real physics
//                           (2 workers x 1 process, as BM_EndToEndEfficiency);
//                           S = 1: stand-in workers (the coordinator's
//                           capacity, where per-message costs show most).
//   BM_EncodeGenome/0|1     the 300 genomes of a fresh capacity ground
//                           encoded one byte at a time (0, how the codec
//                           wrote before) and by proto::encode_genome (1).
//   BM_GroundStateRow/0|1   what the store encodes for ground_states per
//                           step: schema 1 (encode_state with every genome
//                           + population_digest) and schema 2
//                           (encode_snapshot).
// Each capacity benchmark also reports cores_fed: its rate divided by the
// real evaluation rate of one core, measured here on the census genomes of
// the same task (worker::evaluate, one process), and evaluations_per_cpu_s:
// evaluations per CPU second of this process (coordinator main thread and
// DDS threads), which other load on the machine changes much less than
// the wall-time rate.
//
// Run: bench_runtime --benchmark_format=json. Each runs once (a run is
// seconds long and its own repetition). Internal modes (not for people):
//   bench_runtime --as-worker DOMAIN PROCS|stand-in [SECURITY_DIR]
//   bench_runtime --as-standalone FILE INDEX COUNT
#include <benchmark/benchmark.h>

#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/support/runtime_rig.h"
#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/scheduler/runtime.h"
#include "coordinator/scheduler/runtime_backend.h"
#include "coordinator/service/stop_signals.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "coordinator/transport/dds_coordinator_transport.h"
#include "proto/genome/binary_codec.h"
#include "proto/genome/random_genome.h"
#include "proto/rng.h"
#include "worker/service/eval_pipe.h"
#include "worker/service/process_pool.h"
#include "worker/service/service.h"
#include "worker/service/stand_in.h"
#include "worker/transport/dds_worker_transport.h"

namespace mg {
namespace {


std::string tier1_topology(const std::string& name, int replicas, int population, int tournaments, double eval_s) {
  std::string t = "[experiment]\nname = \"" + name + "\"\nseed = 42\n";
  for (const char* task : {"walk", "jump"}) {
    t += std::string("\n[[grounds]]\nname = \"") + task + "\"\ntier = 1\ntask = \"" + task +
         "\"\nsource = \"random\"\nreplicas = " + std::to_string(replicas) + "\npopulation = " +
         std::to_string(population) + "\ntournaments = " + std::to_string(tournaments) +
         "\neval_seconds = " + std::to_string(eval_s) + "\n";
  }
  return t;
}

void BM_EndToEndEfficiency(benchmark::State& state) {
  const std::string topology = tier1_topology("efficiency", 2, 60, 60, 10.0);
  const auto batch_creatures = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    const RunStats run =
        run_distributed(topology, 201, 2, "1", false, batch_creatures, true, coordinator::Store::Sync::kFull);
    if (!run.ok) {
      state.SkipWithError(("distributed run failed: " + run.error).c_str());
      return;
    }
    const Standalone alone = run_standalone(run.evaluated, 2);
    const double distributed = static_cast<double>(run.counters.steps_completed) / run.seconds;
    state.SetIterationTime(run.seconds);
    state.counters["distributed_steps_per_s"] = distributed;
    state.counters["standalone_steps_per_s"] = alone.steps_per_s;
    state.counters["efficiency"] = alone.steps_per_s > 0.0 ? distributed / alone.steps_per_s : 0.0;
    state.counters["evaluations"] = static_cast<double>(run.counters.creatures_completed);
    state.counters["creature_steps"] = static_cast<double>(run.counters.steps_completed);
    state.counters["standalone_steps"] = static_cast<double>(alone.steps);
    state.counters["seconds"] = run.seconds;
    state.counters["batches"] = static_cast<double>(run.counters.batches_completed);
  }
}
// Arg: most creatures per batch (24: the coordinator's default).
BENCHMARK(BM_EndToEndEfficiency)->Arg(24)->Arg(8)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

// Real evaluations per second of one core on the census genomes of a
// fresh walk ground of the capacity topology (worker::evaluate, 10 s).
double real_rate_per_core() {
  static double rate = 0.0;
  if (rate > 0.0) return rate;
  auto topo = coordinator::parse_topology(tier1_topology("rate", 1, 48, 1, 10.0), "rate.toml");
  if (!topo.ok()) return 0.0;
  const auto instances = coordinator::expand_instances(*topo);
  auto ground = coordinator::Ground::create(coordinator::instance_spec(*topo, instances[0]));
  if (!ground.ok()) return 0.0;
  rate = run_standalone({ground->plan().batch}, 1).evals_per_s;
  return rate;
}

// evaluations_per_s is the figure of merit (wall time); on a shared
// machine it drops with other load, so evaluations_per_cpu_s (per CPU
// second of the coordinator process, all its threads) is reported too.
void report_capacity(benchmark::State& state, double evaluations, double seconds, double batches,
                     double cpu_seconds) {
  const double per_s = evaluations / seconds;
  const double per_core = real_rate_per_core();
  state.SetIterationTime(seconds);
  state.counters["evaluations_per_s"] = per_s;
  state.counters["cpu_seconds"] = cpu_seconds;
  state.counters["evaluations_per_cpu_s"] = cpu_seconds > 0.0 ? evaluations / cpu_seconds : 0.0;
  state.counters["evaluations"] = evaluations;
  state.counters["batches_per_s"] = batches / seconds;
  state.counters["seconds"] = seconds;
  state.counters["real_evaluations_per_s_per_core"] = per_core;
  state.counters["cores_fed"] = per_core > 0.0 ? per_s / per_core : 0.0;
}

const std::string& capacity_topology() {
  static const std::string t = tier1_topology("capacity", 4, 300, 3000, 10.0);
  return t;
}

// The ground instances of `topo`, made in instance order.
Result<std::vector<coordinator::Ground>> make_grounds(const coordinator::Topology& topo) {
  std::vector<coordinator::Ground> grounds;
  for (const coordinator::GroundInstance& inst : coordinator::expand_instances(topo)) {
    auto g = coordinator::Ground::create(coordinator::instance_spec(topo, inst));
    MG_RETURN_IF_ERROR(g);
    grounds.push_back(std::move(g).value());
  }
  return grounds;
}

void BM_CoordinatorCapacity(benchmark::State& state) {
  const auto batch_creatures = static_cast<std::size_t>(state.range(0));
  const auto sync = state.range(1) != 0 ? coordinator::Store::Sync::kFull : coordinator::Store::Sync::kNormal;
  for (auto _ : state) {
    const RunStats run = run_distributed(capacity_topology(), 202, 2, "stand-in", true, batch_creatures, false, sync);
    if (!run.ok) {
      state.SkipWithError(("stand-in run failed: " + run.error).c_str());
      return;
    }
    report_capacity(state, static_cast<double>(run.counters.creatures_completed), run.seconds,
                    static_cast<double>(run.counters.batches_completed), run.cpu_seconds);
    state.counters["db_bytes_per_evaluation"] = run.db_bytes / static_cast<double>(run.counters.creatures_completed);
    // The runner's thread; the rest of cpu_seconds is the store's writer
    // thread and DDS's threads.
    state.counters["main_thread_cpu_seconds"] = run.main_cpu_seconds;
  }
}
// Args: most creatures per batch (24: the default limit); 1: synchronous=FULL
// commits (fsync), 0: NORMAL.
BENCHMARK(BM_CoordinatorCapacity)
    ->Args({150, 0})
    ->Args({150, 1})
    ->Args({24, 1})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

// A PKI in TMPDIR (made once per process): a coordinator identity and a
// worker identity of the bench workers' name.
const BenchSecurity* bench_security() {
  static const std::optional<BenchSecurity> made = []() -> std::optional<BenchSecurity> {
    const std::string dir =
        (std::filesystem::temp_directory_path() / ("mg-bench-pki-" + std::to_string(getpid()))).string();
    std::filesystem::remove_all(dir);
    const std::string script = std::string(MG_SOURCE_DIR) + "/deploy/security/morphogrid-pki.sh";
    for (const std::string& args : {" init " + dir, " identity " + dir + " coordinator coord",
                                    " identity " + dir + " worker bench"}) {
      if (std::system((script + args + " >/dev/null").c_str()) != 0) return std::nullopt;
    }
    return BenchSecurity{dir + "/identities/coord", dir + "/identities/bench"};
  }();
  return made ? &*made : nullptr;
}

void BM_SecurityCost(benchmark::State& state) {
  const bool stand_in = state.range(0) != 0;
  const std::string topology = stand_in ? tier1_topology("security", 4, 300, 3000, 10.0)
                                        : tier1_topology("security", 2, 60, 30, 10.0);
  const std::string procs = stand_in ? "stand-in" : "1";
  const BenchSecurity* security = bench_security();
  if (security == nullptr) {
    state.SkipWithError("deploy/security/morphogrid-pki.sh failed (openssl?)");
    return;
  }
  for (auto _ : state) {
    const RunStats plain = run_distributed(topology, 203, 2, procs, stand_in, 24, false, coordinator::Store::Sync::kNormal);
    const RunStats secured =
        run_distributed(topology, 204, 2, procs, stand_in, 24, false, coordinator::Store::Sync::kNormal, security);
    if (!plain.ok || !secured.ok) {
      state.SkipWithError(("run failed: " + (plain.ok ? secured.error : plain.error)).c_str());
      return;
    }
    const double a = static_cast<double>(plain.counters.creatures_completed) / plain.seconds;
    const double b = static_cast<double>(secured.counters.creatures_completed) / secured.seconds;
    state.SetIterationTime(plain.seconds + secured.seconds);
    state.counters["unsecured_evaluations_per_s"] = a;
    state.counters["secured_evaluations_per_s"] = b;
    state.counters["ratio"] = b / a;
    // Per CPU second of the coordinator process: less sensitive to other load.
    state.counters["ratio_per_cpu_s"] =
        (static_cast<double>(secured.counters.creatures_completed) / secured.cpu_seconds) /
        (static_cast<double>(plain.counters.creatures_completed) / plain.cpu_seconds);
    state.counters["unsecured_cpu_seconds"] = plain.cpu_seconds;
    state.counters["secured_cpu_seconds"] = secured.cpu_seconds;
    state.counters["evaluations"] = static_cast<double>(secured.counters.creatures_completed);
  }
}
BENCHMARK(BM_SecurityCost)->Arg(0)->Arg(1)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

// Stand-in workers plus a coordinator runtime in this process, for the
// benchmarks below that drive the runtime without the runner.
struct StandInRig {
  std::vector<std::unique_ptr<Spawned>> workers;
  std::unique_ptr<coordinator::DdsCoordinatorTransport> transport;
  std::unique_ptr<coordinator::Runtime> runtime;
  std::string error;

  StandInRig(std::uint32_t domain, std::size_t batch_creatures) {
    for (int i = 0; i < 2; ++i) {
      workers.push_back(std::make_unique<Spawned>(std::vector<std::string>{"--as-worker", std::to_string(domain), "stand-in"}));
    }
    auto t = coordinator::DdsCoordinatorTransport::create(domain);
    if (!t.ok()) {
      error = t.status().message();
      return;
    }
    transport = std::move(t).value();
    coordinator::SchedulerSettings settings;
    settings.session = static_cast<std::uint64_t>(getpid());
    settings.limits.max_creatures = batch_creatures;
    settings.stand_in = true;
    runtime = std::make_unique<coordinator::Runtime>(*transport, settings);
    const Status ready =
        runtime->run_until([&] { return runtime->scheduler().usable_workers() >= 2; }, {-1, 60.0});
    if (!ready.is_ok()) error = "workers: " + ready.message();
  }
  ~StandInRig() {
    runtime.reset();
    transport.reset();
    for (auto& w : workers) w->stop();
  }
};

void BM_GaCapacity(benchmark::State& state) {
  const auto batch_creatures = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    StandInRig rig(203, batch_creatures);
    if (!rig.error.empty()) {
      state.SkipWithError(rig.error.c_str());
      return;
    }
    auto topo = coordinator::parse_topology(capacity_topology(), "capacity.toml");
    auto made = make_grounds(*topo);
    if (!made.ok()) return state.SkipWithError(made.status().message().c_str());
    std::vector<coordinator::Ground>& grounds = *made;
    coordinator::RuntimeBackend backend(*rig.runtime);
    std::vector<coordinator::RoundPlan> plans(grounds.size());
    const auto t0 = Clock::now();
    const double cpu0 = process_cpu_seconds();
    std::size_t running = 0;
    for (std::size_t i = 0; i < grounds.size(); ++i) {
      plans[i] = grounds[i].plan();
      if (!backend.submit(i, plans[i]).is_ok()) return state.SkipWithError("submit failed");
      ++running;
    }
    double evaluations = 0.0;
    while (running > 0) {
      auto done = backend.collect(std::chrono::milliseconds(500));
      if (!done.ok()) return state.SkipWithError(done.status().message().c_str());
      for (const coordinator::BatchDone& d : *done) {
        if (!d.results.ok()) return state.SkipWithError(d.results.status().message().c_str());
        coordinator::Ground& g = grounds[d.key];
        if (!g.apply(plans[d.key], *d.results).ok()) return state.SkipWithError("apply failed");
        evaluations += static_cast<double>(d.results->size());
        if (g.finished()) {
          --running;
        } else {
          plans[d.key] = g.plan();
          if (!backend.submit(d.key, plans[d.key]).is_ok()) return state.SkipWithError("submit failed");
        }
      }
    }
    report_capacity(state, evaluations, since(t0),
                    static_cast<double>(rig.runtime->scheduler().counters().batches_completed),
                    process_cpu_seconds() - cpu0);
  }
}
BENCHMARK(BM_GaCapacity)->Arg(150)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

// Plans and applies every ground in turn, one step each, with stand-in
// results (worker::stand_in_result) until all have finished, calling
// on_step(i, plan, results, outcome) after each apply of ground i.
template <typename OnStep>
Status run_stand_in(std::vector<coordinator::Ground>& grounds, OnStep&& on_step) {
  for (bool running = true; running;) {
    running = false;
    for (std::size_t i = 0; i < grounds.size(); ++i) {
      coordinator::Ground& g = grounds[i];
      if (g.finished()) continue;
      running = true;
      coordinator::RoundPlan plan = g.plan();
      std::vector<proto::EvalResult> results;
      results.reserve(plan.batch.items.size());
      for (const coordinator::EvalItem& item : plan.batch.items) {
        results.push_back(worker::stand_in_result(item.genome, item.env_seed));
      }
      auto outcome = g.apply(plan, results);
      MG_RETURN_IF_ERROR(outcome);
      MG_RETURN_IF_ERROR(on_step(i, plan, results, *outcome));
    }
  }
  return Status::ok();
}

// The GA alone, in this process: the capacity topology's grounds planned
// and applied with stand-in results until they finish; no DDS, no store.
// Deterministic, so its instruction count (valgrind --tool=callgrind)
// compares builds.
void BM_GroundSteps(benchmark::State& state) {
  for (auto _ : state) {
    auto topo = coordinator::parse_topology(capacity_topology(), "capacity.toml");
    auto grounds = make_grounds(*topo);
    if (!grounds.ok()) return state.SkipWithError(grounds.status().message().c_str());
    double evaluations = 0.0;
    const Status s = run_stand_in(*grounds, [&](std::size_t, coordinator::RoundPlan&,
                                                std::vector<proto::EvalResult>& results, coordinator::StepOutcome&) {
      evaluations += static_cast<double>(results.size());
      return Status::ok();
    });
    if (!s.is_ok()) return state.SkipWithError(s.message().c_str());
    state.counters["evaluations"] = evaluations;
    state.counters["evaluations_per_s"] = benchmark::Counter(evaluations, benchmark::Counter::kIsRate);
  }
}
BENCHMARK(BM_GroundSteps)->Iterations(1)->Unit(benchmark::kSecond);

// The store's writer alone: every step of the capacity topology (records
// built as in BM_GroundSteps, before the clock starts) committed in groups
// of G steps per transaction, as the step writer groups them when it falls
// behind (synchronous=NORMAL, database in TMPDIR). Its user-space
// instruction count is deterministic (valgrind --tool=callgrind
// --toggle-collect='*Store::commit_steps*'), so it compares builds.
void BM_StoreCommit(benchmark::State& state) {
  const auto group = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    state.PauseTiming();
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("mg-bench-store-" + std::to_string(getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    auto topo = coordinator::parse_topology(capacity_topology(), "capacity.toml");
    auto store = coordinator::Store::open((dir / "bench.db").string(), coordinator::Store::Mode::kReadWrite,
                                          coordinator::Store::Sync::kNormal);
    if (!topo.ok() || !store.ok()) return state.SkipWithError("topology or store");
    auto id = (*store)->create_experiment(*topo, coordinator::EvaluationMode::kStandIn);  // stand-in results below
    auto rows = id.ok() ? (*store)->grounds(*id) : Result<std::vector<coordinator::GroundRow>>(id.status());
    if (!rows.ok()) return state.SkipWithError(rows.status().message().c_str());
    auto made = make_grounds(*topo);
    if (!made.ok()) return state.SkipWithError(made.status().message().c_str());
    std::vector<coordinator::Ground>& grounds = *made;
    for (std::size_t i = 0; i < grounds.size(); ++i) {
      const coordinator::Ground& g = grounds[i];
      if (!(*store)->start_ground({(*rows)[i].id, &g.state(), std::nullopt, g.encoded_population()}).is_ok()) {
        return state.SkipWithError("start_ground");
      }
    }
    std::vector<coordinator::StepRecord> records;
    std::vector<std::int64_t> steps(grounds.size(), 0);
    const Status ran = run_stand_in(grounds, [&](std::size_t i, coordinator::RoundPlan& plan,
                                                 std::vector<proto::EvalResult>& results,
                                                 coordinator::StepOutcome& outcome) -> Status {
      auto record = coordinator::step_record((*rows)[i].id, ++steps[i], grounds[i], std::move(plan),
                                             std::move(results), std::move(outcome));
      MG_RETURN_IF_ERROR(record);
      records.push_back(std::move(record).value());
      return Status::ok();
    });
    if (!ran.is_ok()) return state.SkipWithError(ran.message().c_str());
    double evaluations = 0.0;
    for (const coordinator::StepRecord& r : records) evaluations += static_cast<double>(r.results.size());
    state.ResumeTiming();
    for (std::size_t i = 0; i < records.size(); i += group) {
      const std::size_t n = std::min(group, records.size() - i);
      const Status s = (*store)->commit_steps(std::span<const coordinator::StepRecord>(records).subspan(i, n));
      if (!s.is_ok()) return state.SkipWithError(s.message().c_str());
    }
    state.PauseTiming();
    state.counters["evaluations"] = evaluations;
    state.counters["evaluations_per_s"] = benchmark::Counter(evaluations, benchmark::Counter::kIsRate);
    store->reset();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
  }
}
// Arg: steps per transaction.
BENCHMARK(BM_StoreCommit)->Arg(1)->Arg(4)->Iterations(1)->Unit(benchmark::kSecond);

void BM_SchedulerCapacity(benchmark::State& state) {
  const auto batch_creatures = static_cast<std::size_t>(state.range(0));
  constexpr int kJobs = 8;
  constexpr int kRoundItems = 150;
  constexpr std::uint64_t kEvaluations = 600000;
  for (auto _ : state) {
    StandInRig rig(204, batch_creatures);
    if (!rig.error.empty()) {
      state.SkipWithError(rig.error.c_str());
      return;
    }
    // Rounds of 50 tournaments of 3 random genomes, as the GA plans them.
    coordinator::EvalBatch round;
    Rng rng(9);
    for (int t = 0; t < kRoundItems / 3; ++t) {
      for (int k = 0; k < 3; ++k) {
        round.items.push_back({proto::encode_genome(proto::random_genome(rng)), static_cast<std::uint64_t>(t)});
      }
    }
    coordinator::Scheduler& scheduler = rig.runtime->scheduler();
    std::uint64_t submitted = 0;
    std::uint64_t done = 0;
    std::function<void(coordinator::JobId)> submit = [&](coordinator::JobId job) {
      coordinator::RoundWork w;
      w.batch = round;
      submitted += round.items.size();
      (void)scheduler.submit(job, std::move(w), [&, job](coordinator::RoundOutcome o) {
        if (o.results.ok()) done += o.results->size();
        if (submitted < kEvaluations) submit(job);
      });
    };
    const auto t0 = Clock::now();
    const double cpu0 = process_cpu_seconds();
    for (int j = 0; j < kJobs; ++j) submit(scheduler.add_job("job"));
    const Status s = rig.runtime->run_until([&] { return done >= submitted; }, {-1, 300.0});
    if (!s.is_ok()) return state.SkipWithError(s.message().c_str());
    report_capacity(state, static_cast<double>(done), since(t0),
                    static_cast<double>(scheduler.counters().batches_completed), process_cpu_seconds() - cpu0);
  }
}
BENCHMARK(BM_SchedulerCapacity)->Arg(150)->Arg(50)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

// ---- the coordinator's per-step encoding work, in isolation

// A fresh walk ground of the capacity topology (population 300).
const coordinator::Ground& capacity_ground() {
  static const coordinator::Ground g = [] {
    auto topo = coordinator::parse_topology(capacity_topology(), "capacity.toml");
    auto made = coordinator::Ground::create(coordinator::instance_spec(*topo, coordinator::expand_instances(*topo)[0]));
    return std::move(made).value();
  }();
  return g;
}

// The genome layout written one byte at a time into a growing vector, as
// encode_genome did before it sized its output once: the comparison point
// for BM_EncodeGenome/0.
class ByteWriter {
 public:
  void u8(std::uint8_t v) { out.push_back(v); }
  void u16(std::uint16_t v) { put(v, 2); }
  void f64(double v) { put(std::bit_cast<std::uint64_t>(v), 8); }
  void net(const proto::Subnetwork& n) {
    u16(static_cast<std::uint16_t>(n.neurons.size()));
    for (const proto::Neuron& x : n.neurons) {
      u8(static_cast<std::uint8_t>(x.kind));
      f64(x.bias), f64(x.frequency), f64(x.phase), f64(x.amplitude);
    }
    u16(static_cast<std::uint16_t>(n.links.size()));
    for (const proto::NeuralLink& l : n.links) {
      u8(static_cast<std::uint8_t>(l.source.scope));
      u16(l.source.index), u16(l.source.neuron), u16(l.target), f64(l.weight);
    }
  }
  std::vector<std::uint8_t> genome(const proto::Genome& g) {
    out = {'M', 'G', 'G', proto::kGenomeFormatVersion};
    u16(static_cast<std::uint16_t>(g.nodes.size()));
    for (const proto::Node& n : g.nodes) {
      for (double x : n.size) f64(x);
      u8(static_cast<std::uint8_t>(n.joint.axis));
      f64(n.joint.limit_lo), f64(n.joint.limit_hi), f64(n.joint.strength);
      put(static_cast<std::uint32_t>(n.recursion_limit), 4);
      u16(static_cast<std::uint16_t>(n.links.size()));
      for (const proto::Link& l : n.links) {
        u16(l.child);
        u8(static_cast<std::uint8_t>(l.face));
        f64(l.u), f64(l.v), f64(l.roll), f64(l.pitch), f64(l.yaw), f64(l.scale);
        u8(l.reflect ? 1 : 0), u8(l.terminal_only ? 1 : 0);
      }
      net(n.brain);
    }
    net(g.global);
    return std::move(out);
  }
  std::vector<std::uint8_t> out;

 private:
  void put(std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
};

// Arg 0: byte-at-a-time writer; 1: proto::encode_genome. Items: genomes.
void BM_EncodeGenome(benchmark::State& state) {
  const coordinator::GaState& ga = capacity_ground().state();
  std::size_t bytes = 0;
  for (auto _ : state) {
    for (const coordinator::Individual& ind : ga.population) {
      auto b = state.range(0) == 0 ? ByteWriter().genome(ind.genome) : proto::encode_genome(ind.genome);
      bytes += b.size();
      benchmark::DoNotOptimize(b.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ga.population.size()));
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}
BENCHMARK(BM_EncodeGenome)->Arg(0)->Arg(1);

// What the store encodes per step for ground_states. Arg 0: schema 1 (the
// whole state with every genome, plus population_digest); 1: schema 2
// (encode_snapshot). Items: steps.
void BM_GroundStateRow(benchmark::State& state) {
  const coordinator::GaState& ga = capacity_ground().state();
  for (auto _ : state) {
    if (state.range(0) == 0) {
      auto b = coordinator::encode_state(ga);
      auto d = coordinator::population_digest(ga);
      benchmark::DoNotOptimize(b.data());
      benchmark::DoNotOptimize(d);
      state.counters["row_bytes"] = static_cast<double>(b.size());
    } else {
      auto b = coordinator::encode_snapshot(ga);
      benchmark::DoNotOptimize(b.data());
      state.counters["row_bytes"] = static_cast<double>(b.size());
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GroundStateRow)->Arg(0)->Arg(1);

}  // namespace
}  // namespace mg

int main(int argc, char** argv) {
  if ((argc == 4 || argc == 5) && std::strcmp(argv[1], "--as-worker") == 0) {
    return mg::worker_main(static_cast<std::uint32_t>(std::atoi(argv[2])), argv[3], argc == 5 ? argv[4] : "");
  }
  if (argc == 5 && std::strcmp(argv[1], "--as-standalone") == 0) {
    return mg::standalone_main(argv[2], std::atoi(argv[3]), std::atoi(argv[4]));
  }
  return mg::run_benchmarks_on_loopback(argc, argv, "mg-bench");
}
