// What the vision study needs and how long it takes (docs/study.md,
// "Scale"), projected from throughput measured on this machine.
//
//   BM_StudyProjection  one run over a study topology (default
//                       experiments/vision-study.toml; MG_STUDY_TOPOLOGY=FILE
//                       for another):
//     work     per ground name: runs, nominal evaluations per run (the
//              census plus tournament size per tournament, times trials)
//              and creature-steps (evaluations x the mean simulated steps
//              of one, settling included, as measured below);
//     physics  CPU seconds per evaluation on one core (worker::evaluate in
//              this process), measured on a sample of each ground name's
//              creatures. When MG_STUDY_DB names a database of a finished
//              run of a study topology with the same ground names (e.g.
//              vision-study-small.toml): creatures born evenly over each of
//              its runs of that name, so the sample grows as they grew.
//              Without one: a fresh run's census (Tier 2: clones of a
//              fresh Tier-1 creature, vision infused), which understates
//              evolved creatures; the fresh figure is shown either way;
//     coordinator  the topology run through the whole coordinator (runner,
//              store with synchronous=FULL, scheduler, DDS on loopback) in a
//              child process, on 2 BENCHMARK MODE workers (stand-in fitness,
//              no physics), so the coordinator is the bottleneck: its
//              evaluations per second and per CPU second, its peak resident
//              memory, and the database's bytes per evaluation;
//     projection  for 2, 50 and 500 cores. The run has two phases: until
//              the pools are full (every Tier-1 ground advances at the same
//              evaluation count, runner.h "Fair sharing", so the grounds
//              without promotions are that far along too), then the rest.
//              Each phase takes the longest of: its physics CPU seconds
//              over the cores it can use (at most the evaluations its
//              grounds have in flight at once: one step each, of at most
//              --max-running-grounds grounds at its default), its
//              evaluations at the coordinator's rate, and its critical path
//              (the longest run's steps, each at least one evaluation
//              long). On 2 cores the coordinator shares the machine with
//              the workers, so its CPU seconds are added to the work; on 50
//              and 500 it has a node of its own. The compute bound is the
//              physics CPU seconds over the cores.
//
//   BM_CoordinatorMemory/E  E experiments of 50 grounds each (1, 10, 100),
//              the same stand-in run: the coordinator's peak resident
//              memory as grounds grow (docs/runtime.md, "Memory").
//
// Run: bench_study --benchmark_format=json (about 2-4 minutes for the full
// study; the stand-in run is most of it). The projection's table also goes
// to standard error. Internal modes (not for people):
//   bench_study --as-worker DOMAIN PROCS|stand-in
//   bench_study --as-coordinator TOPOLOGY_FILE DOMAIN COPIES
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bench/support/runtime_rig.h"
#include "coordinator/evolution/ground.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/store/store.h"
#include "coordinator/topology/topology.h"
#include "proto/genome/binary_codec.h"
#include "proto/rng.h"
#include "worker/eval/evaluate.h"

namespace mg {
namespace {

constexpr std::size_t kSample = 48;  // evaluations per ground name and sample

std::string study_topology_path() {
  const char* f = std::getenv("MG_STUDY_TOPOLOGY");
  return f != nullptr && *f != '\0' ? f : std::string(MG_SOURCE_DIR) + "/experiments/vision-study.toml";
}

// What one ground name of the topology needs, and what it costs here.
struct GroundWork {
  const coordinator::GroundDef* def = nullptr;
  int trials = 1;                        // light placements per evaluation
  std::int64_t evaluations_per_run = 0;  // nominal, of one placement each (x trials)
  std::int64_t steps_per_run = 0;        // GA steps: the census pass and the rounds
  int step_jobs = 0;                     // evaluations (of `trials` each) one round has in flight
  double seconds_fresh = 0.0;            // CPU seconds per one-placement evaluation, a fresh run's census
  double seconds_run = 0.0;              // the same over a stored run (0: no database)
  double sim_steps = 0.0;                // mean simulated steps of a one-placement evaluation
  double seconds() const { return seconds_run > 0.0 ? seconds_run : seconds_fresh; }
  double runs() const { return static_cast<double>(def->replicas); }
};

GroundWork nominal_work(const coordinator::GroundDef& g) {
  GroundWork w;
  w.def = &g;
  const coordinator::GroundSpec& s = g.spec;
  w.trials = s.task.kind == proto::TaskKind::kLight ? s.task.light.trials : 1;
  w.evaluations_per_run = (s.population + s.tournaments * s.tournament_size) * w.trials;
  const int round = coordinator::effective_round_size(s);
  w.steps_per_run = 1 + (s.tournaments + round - 1) / round;
  w.step_jobs = round * s.tournament_size;
  return w;
}

// Mean CPU seconds and simulated steps of evaluating `genomes` (encoded)
// with `spec`'s settings, one after another on this thread.
std::pair<double, double> time_evaluations(const coordinator::GroundSpec& spec,
                                           const std::vector<std::vector<std::uint8_t>>& genomes) {
  if (genomes.empty()) return {0.0, 0.0};
  std::int64_t steps = 0;
  const double cpu0 = thread_cpu_seconds();
  for (std::size_t i = 0; i < genomes.size(); ++i) {
    const std::uint64_t seed = Rng::derive(spec.experiment_seed, "study-bench", {i});
    steps += worker::evaluate_encoded(genomes[i], spec.task, spec.physics, seed, spec.budget).steps;
  }
  const double n = static_cast<double>(genomes.size());
  return {(thread_cpu_seconds() - cpu0) / n, static_cast<double>(steps) / n};
}

// Up to kSample genomes of a fresh ground's census.
std::vector<std::vector<std::uint8_t>> census_sample(const coordinator::Ground& ground) {
  std::vector<std::vector<std::uint8_t>> out;
  const auto encoded = ground.encoded_population();
  for (std::size_t i = 0; i < encoded.size() && out.size() < kSample; ++i) out.push_back(encoded[i]);
  return out;
}

// The stored study a database of the same ground names holds, if any.
struct StoredStudy {
  std::unique_ptr<coordinator::Store> store;
  std::int64_t experiment = 0;
  std::vector<coordinator::GroundRow> grounds;
  std::vector<coordinator::PromotionRow> promotions;
};

Result<std::optional<StoredStudy>> open_stored_study(const coordinator::Topology& topo) {
  const char* path = std::getenv("MG_STUDY_DB");
  if (path == nullptr || *path == '\0') return std::optional<StoredStudy>{};
  auto store = coordinator::Store::open(path, coordinator::Store::Mode::kReadOnly);
  MG_RETURN_IF_ERROR(store);
  auto exps = (*store)->experiments();
  MG_RETURN_IF_ERROR(exps);
  StoredStudy s;
  for (const coordinator::ExperimentRow& e : *exps) {
    if (e.status == coordinator::ExperimentStage::kFinished) s.experiment = e.id;
  }
  if (s.experiment == 0) return Status::invalid_argument(std::string(path) + ": no finished experiment");
  auto grounds = (*store)->grounds(s.experiment);
  MG_RETURN_IF_ERROR(grounds);
  auto promotions = (*store)->promotions(s.experiment);
  MG_RETURN_IF_ERROR(promotions);
  s.grounds = std::move(grounds).value();
  s.promotions = std::move(promotions).value();
  s.store = std::move(store).value();
  for (const coordinator::GroundDef& g : topo.grounds) {
    const bool found = std::any_of(s.grounds.begin(), s.grounds.end(),
                                   [&](const coordinator::GroundRow& r) { return r.name == g.name; });
    if (!found) return Status::invalid_argument(std::string(path) + ": no ground named " + g.name);
  }
  return std::optional<StoredStudy>(std::move(s));
}

// kSample genomes of `name`'s finished runs, born evenly over each run
// (ids evenly spaced from the first to the last born), taken in turn from
// each run: what the run evaluated, as the creatures grew.
Result<std::vector<std::vector<std::uint8_t>>> run_sample(const StoredStudy& s, const std::string& name) {
  std::vector<std::pair<std::int64_t, std::uint64_t>> runs;  // ground id, last id born
  for (const coordinator::GroundRow& r : s.grounds) {
    if (r.name != name || r.status != coordinator::GroundStage::kFinished) continue;
    auto state = s.store->ground_state(r.id);
    MG_RETURN_IF_ERROR(state);
    if (*state && (*state)->state.next_id > 1) runs.emplace_back(r.id, (*state)->state.next_id - 1);
  }
  std::vector<std::vector<std::uint8_t>> out;
  if (runs.empty()) return out;
  const std::size_t per_run = (kSample + runs.size() - 1) / runs.size();
  for (std::size_t j = 0; j < per_run; ++j) {
    for (const auto& [ground, last] : runs) {
      if (out.size() >= kSample) break;
      const std::uint64_t id = 1 + j * (last - 1) / std::max<std::size_t>(1, per_run - 1);
      auto genome = s.store->genome(ground, std::min(id, last));
      MG_RETURN_IF_ERROR(genome);
      out.push_back(proto::encode_genome(*genome));
    }
  }
  return out;
}

// The seed a fresh Tier-2 instance clones: a stored promotion when there is
// a database, else the first creature of a fresh Tier-1 ground's census.
Result<proto::Genome> tier2_seed(const coordinator::Topology& topo, const StoredStudy* stored) {
  if (stored != nullptr) {
    if (stored->promotions.empty()) return Status::invalid_argument("the stored study promoted nobody");
    const coordinator::PromotionRow& p = stored->promotions.front();
    return stored->store->genome(p.ground_id, p.individual);
  }
  for (const coordinator::GroundInstance& inst : coordinator::expand_instances(topo)) {
    if (topo.grounds[static_cast<std::size_t>(inst.ground)].tier != 1) continue;
    auto g = coordinator::Ground::create(coordinator::instance_spec(topo, inst));
    MG_RETURN_IF_ERROR(g);
    return g->state().population.front().genome;
  }
  return Status::invalid_argument("no Tier-1 ground to make a seed");
}

// Every ground name's work and its measured cost.
Result<std::vector<GroundWork>> measure_work(const coordinator::Topology& topo) {
  auto stored = open_stored_study(topo);
  MG_RETURN_IF_ERROR(stored);
  const StoredStudy* db = *stored ? &**stored : nullptr;
  auto seed = tier2_seed(topo, db);
  MG_RETURN_IF_ERROR(seed);
  const auto instances = coordinator::expand_instances(topo);
  std::vector<GroundWork> out;
  for (const coordinator::GroundDef& g : topo.grounds) {
    GroundWork w = nominal_work(g);
    const auto inst = std::find_if(instances.begin(), instances.end(),
                                   [&](const coordinator::GroundInstance& i) { return i.ground == g.index; });
    const coordinator::GroundSpec spec = coordinator::instance_spec(topo, *inst);
    auto fresh = g.tier == 1 ? coordinator::Ground::create(spec) : coordinator::Ground::create_from_seed(spec, *seed);
    MG_RETURN_IF_ERROR(fresh);
    // An evaluation of K trials runs K placements: per placement, as counted.
    const double k = static_cast<double>(w.trials);
    const auto [fresh_s, fresh_steps] = time_evaluations(spec, census_sample(*fresh));
    w.seconds_fresh = fresh_s / k;
    w.sim_steps = fresh_steps / k;
    if (db != nullptr) {
      auto sample = run_sample(*db, g.name);
      MG_RETURN_IF_ERROR(sample);
      const auto [run_s, run_steps] = time_evaluations(spec, *sample);
      w.seconds_run = run_s / k;
      if (run_s > 0.0) w.sim_steps = run_steps / k;
    }
    out.push_back(w);
  }
  return out;
}

// The topology run on stand-in workers in a child process (the coordinator
// alone in it, so its peak memory is the coordinator's).
struct CoordinatorRun {
  double evaluations = 0.0;
  double seconds = 0.0;
  double cpu_seconds = 0.0;
  double db_bytes = 0.0;
  double peak_bytes = 0.0;
};

// `copies` experiments of the topology, the i-th named "<name>-<i>" (one
// copy: the topology as it is).
std::vector<std::string> experiment_copies(const std::string& text, int copies) {
  if (copies <= 1) return {text};
  const std::string key = "name = \"";
  const std::size_t at = text.find(key);
  const std::size_t end = at == std::string::npos ? at : text.find('"', at + key.size());
  std::vector<std::string> out;
  for (int i = 0; i < copies; ++i) {
    std::string t = text;
    if (end != std::string::npos) t.insert(end, "-" + std::to_string(i));
    out.push_back(std::move(t));
  }
  return out;
}

int coordinator_main(const std::string& topology_file, std::uint32_t domain, int copies) {
  std::ifstream in(topology_file);
  std::stringstream text;
  text << in.rdbuf();
  const RunStats run = run_distributed(experiment_copies(text.str(), copies), domain, 2, "stand-in", true, 24, false,
                                       coordinator::Store::Sync::kFull);
  if (!run.ok) {
    std::fprintf(stderr, "bench_study coordinator: %s\n", run.error.c_str());
    return 1;
  }
  std::printf("%.0f %.6f %.6f %.0f %.0f\n", run.evaluations, run.seconds, run.cpu_seconds, run.db_bytes,
              peak_resident_bytes());
  return 0;
}

Result<CoordinatorRun> run_coordinator(const std::string& topology_file, std::uint32_t domain, int copies = 1) {
  const std::string cmd = "/proc/" + std::to_string(getpid()) + "/exe --as-coordinator '" + topology_file + "' " +
                          std::to_string(domain) + " " + std::to_string(copies);
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return Status::io_error("cannot start " + cmd);
  CoordinatorRun r;
  const int read = std::fscanf(p, "%lf %lf %lf %lf %lf", &r.evaluations, &r.seconds, &r.cpu_seconds, &r.db_bytes,
                               &r.peak_bytes);
  const int rc = pclose(p);
  if (read != 5 || rc != 0) return Status::internal("the stand-in coordinator run failed (its stderr says why)");
  return r;
}

// One phase of the run: its physics CPU seconds, evaluations, the
// evaluations its grounds can have in flight at once, and its critical path
// in evaluations (the longest run's steps).
struct Phase {
  double cpu_seconds = 0.0;
  double evaluations = 0.0;
  double parallel = 0.0;
  double critical_seconds = 0.0;
};

bool fills_pool(const GroundWork& w) { return w.def->tier == 1 && !w.def->promotion.pool.empty(); }

// Evaluations in flight at once in a phase (1: until the pools are full,
// 2: after): one step per running ground, at most kDefaultMaxRunningGrounds
// grounds, taken in the order they start (runner.h "Memory"): phase 1 the
// pool fillers, then the other Tier-1 grounds; phase 2 the Tier-1 grounds
// still running, then the Tier-2 grounds.
double in_flight(const std::vector<GroundWork>& work, int phase) {
  std::vector<const GroundWork*> order;
  for (const GroundWork& w : work) {
    if (phase == 1 && fills_pool(w)) order.push_back(&w);
  }
  for (const GroundWork& w : work) {
    if (w.def->tier == 1 && !fills_pool(w)) order.push_back(&w);
  }
  for (const GroundWork& w : work) {
    if (phase == 2 && w.def->tier == 2) order.push_back(&w);
  }
  double room = static_cast<double>(coordinator::kDefaultMaxRunningGrounds);
  double jobs = 0.0;
  for (const GroundWork* w : order) {
    const double grounds = std::min(room, w->runs());
    jobs += grounds * w->step_jobs;
    room -= grounds;
  }
  return jobs;
}

// Phase 1 lasts until every pool-feeding Tier-1 run is done; by then every
// Tier-1 run has had as many evaluations (fair sharing), at most its own.
std::pair<Phase, Phase> split_phases(const std::vector<GroundWork>& work) {
  double fill = 0.0;  // evaluations per run when the pools are full
  for (const GroundWork& w : work) {
    if (fills_pool(w)) fill = std::max(fill, static_cast<double>(w.evaluations_per_run));
  }
  Phase one;
  Phase two;
  for (const GroundWork& w : work) {
    const double total = static_cast<double>(w.evaluations_per_run);
    const double first = w.def->tier == 1 ? std::min(total, fill) : 0.0;
    const double eval_s = w.seconds();
    one.evaluations += w.runs() * first;
    one.cpu_seconds += w.runs() * first * eval_s;
    two.evaluations += w.runs() * (total - first);
    two.cpu_seconds += w.runs() * (total - first) * eval_s;
    // A step lasts at least one of its evaluations (of `trials` placements).
    const double steps = static_cast<double>(w.steps_per_run);
    const double job_s = eval_s * static_cast<double>(w.trials);
    if (first > 0.0) one.critical_seconds = std::max(one.critical_seconds, steps * (first / total) * job_s);
    if (total - first > 0.0) two.critical_seconds = std::max(two.critical_seconds, steps * (1.0 - first / total) * job_s);
  }
  one.parallel = in_flight(work, 1);
  two.parallel = in_flight(work, 2);
  return {one, two};
}

double phase_seconds(const Phase& p, double cores, const CoordinatorRun& c, bool shared) {
  const double coordinator_cpu = p.evaluations * c.cpu_seconds / c.evaluations;
  const double work = p.cpu_seconds + (shared ? coordinator_cpu : 0.0);
  const double usable = std::min(cores, std::max(1.0, p.parallel));
  const double coordinator_bound = p.evaluations * c.seconds / c.evaluations;
  return std::max({work / usable, coordinator_bound, p.critical_seconds});
}

void report_work(benchmark::State& state, const std::vector<GroundWork>& work) {
  double evaluations = 0.0;
  double creature_steps = 0.0;
  double cpu = 0.0;
  std::fprintf(stderr, "%-40s %5s %12s %14s %9s %9s\n", "ground", "runs", "evaluations", "creature-steps",
               "ms fresh", "ms run");
  for (const GroundWork& w : work) {
    const double e = w.runs() * static_cast<double>(w.evaluations_per_run);
    evaluations += e;
    creature_steps += e * w.sim_steps;
    cpu += e * w.seconds();
    std::fprintf(stderr, "%-40s %5d %12.0f %14.3e %9.2f %9.2f\n", w.def->name.c_str(), w.def->replicas, e,
                 e * w.sim_steps, 1e3 * w.seconds_fresh, 1e3 * w.seconds_run);
  }
  state.counters["evaluations"] = evaluations;
  state.counters["creature_steps"] = creature_steps;
  state.counters["physics_cpu_seconds"] = cpu;
  state.counters["evaluations_per_core_s"] = evaluations / cpu;
}

void BM_StudyProjection(benchmark::State& state) {
  for (auto _ : state) {
    const std::string file = study_topology_path();
    auto topo = coordinator::load_topology_file(file);
    if (!topo.ok()) return state.SkipWithError(topo.status().message().c_str());
    auto work = measure_work(*topo);
    if (!work.ok()) return state.SkipWithError(work.status().message().c_str());
    auto coordinator = run_coordinator(file, 211);
    if (!coordinator.ok()) return state.SkipWithError(coordinator.status().message().c_str());
    const CoordinatorRun& c = *coordinator;
    report_work(state, *work);
    state.counters["coordinator_evaluations_per_s"] = c.evaluations / c.seconds;
    state.counters["coordinator_evaluations_per_cpu_s"] = c.evaluations / c.cpu_seconds;
    state.counters["coordinator_peak_mb"] = c.peak_bytes / 1e6;
    state.counters["db_bytes_per_evaluation"] = c.db_bytes / c.evaluations;
    state.counters["stand_in_evaluations"] = c.evaluations;
    const auto [one, two] = split_phases(*work);
    std::fprintf(stderr, "%6s %14s %14s %8s\n", "cores", "projected h", "compute h", "ratio");
    for (const double cores : {2.0, 50.0, 500.0}) {
      const double projected = phase_seconds(one, cores, c, cores <= 2.0) + phase_seconds(two, cores, c, cores <= 2.0);
      const double bound = (one.cpu_seconds + two.cpu_seconds) / cores;
      const std::string n = std::to_string(static_cast<int>(cores));
      state.counters["projected_hours_" + n] = projected / 3600.0;
      state.counters["compute_bound_hours_" + n] = bound / 3600.0;
      std::fprintf(stderr, "%6s %14.3f %14.3f %8.3f\n", n.c_str(), projected / 3600.0, bound / 3600.0, projected / bound);
    }
  }
}
BENCHMARK(BM_StudyProjection)->Iterations(1)->Unit(benchmark::kSecond);

// E experiments of 50 Tier-1 grounds of 60 over 100 tournaments, run by
// the coordinator in a child process on 2 stand-in workers, as
// BM_StudyProjection's stand-in run: its peak resident memory as the
// number of grounds grows, at the default bound of running grounds.
void BM_CoordinatorMemory(benchmark::State& state) {
  const int experiments = static_cast<int>(state.range(0));
  const std::string file = (std::filesystem::temp_directory_path() / ("mg-bench-memory-" + std::to_string(getpid()) +
                                                                      ".toml")).string();
  std::ofstream(file) << "[experiment]\nname = \"memory\"\nseed = 3\n\n[[grounds]]\nname = \"walk\"\ntier = 1\n"
                         "task = \"walk\"\nsource = \"random\"\nreplicas = 50\npopulation = 60\ntournaments = 100\n";
  for (auto _ : state) {
    auto c = run_coordinator(file, 212, experiments);
    if (!c.ok()) return state.SkipWithError(c.status().message().c_str());
    state.SetIterationTime(c->seconds);
    state.counters["grounds"] = 50.0 * experiments;
    state.counters["evaluations"] = c->evaluations;
    state.counters["coordinator_peak_mb"] = c->peak_bytes / 1e6;
    state.counters["evaluations_per_s"] = c->evaluations / c->seconds;
    state.counters["db_bytes_per_evaluation"] = c->db_bytes / c->evaluations;
  }
  std::filesystem::remove(file);
}
BENCHMARK(BM_CoordinatorMemory)->Arg(1)->Arg(10)->Arg(100)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace mg

int main(int argc, char** argv) {
  if (argc == 4 && std::strcmp(argv[1], "--as-worker") == 0) {
    return mg::worker_main(static_cast<std::uint32_t>(std::atoi(argv[2])), argv[3], "");
  }
  if (argc == 5 && std::strcmp(argv[1], "--as-coordinator") == 0) {
    return mg::coordinator_main(argv[2], static_cast<std::uint32_t>(std::atoi(argv[3])), std::atoi(argv[4]));
  }
  return mg::run_benchmarks_on_loopback(argc, argv, "mg-bench-study");
}
