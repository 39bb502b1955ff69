// What the runtime benchmarks share (bench_runtime.cc, bench_study.cc): the
// program spawns itself as workers (posix_spawn of /proc/self/exe, so
// nothing is forked from a process that runs DDS threads), runs a topology
// through the whole coordinator (runner, store, scheduler, DDS) on them, and
// replays evaluations in standalone processes.
//
// A benchmark program's main() hands its internal modes to worker_main and
// standalone_main:
//   PROGRAM --as-worker DOMAIN PROCS|stand-in [SECURITY_DIR]
//   PROGRAM --as-standalone FILE INDEX COUNT
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "coordinator/evolution/evaluator.h"
#include "coordinator/scheduler/scheduler.h"
#include "coordinator/store/store.h"

namespace mg {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t);
// CPU seconds (user + system) of this process, all its threads: the
// coordinator's main thread and the DDS threads; the workers are children.
double process_cpu_seconds();
// CPU seconds of the calling thread (the runner's: GA, planning, DDS).
double thread_cpu_seconds();
// The peak resident memory of this process so far (VmHWM), in bytes; 0
// when /proc cannot be read.
double peak_resident_bytes();

// This program started again with `args`; SIGKILLed when destroyed.
class Spawned {
 public:
  explicit Spawned(const std::vector<std::string>& args);
  ~Spawned();
  Spawned(const Spawned&) = delete;
  Spawned& operator=(const Spawned&) = delete;
  bool ok() const { return pid_ > 0; }
  // SIGTERM, then waits; the exit status.
  int stop();
  int wait();

 private:
  pid_t pid_ = -1;
};

// A worker process: like `morphogrid worker`, quiet. PROCS: evaluator
// processes, or "stand-in" (BENCHMARK MODE, no physics).
int worker_main(std::uint32_t domain, const std::string& procs, const std::string& security);
// Standalone evaluation of every COUNT-th job of FILE from INDEX: prints
// "<creature-steps> <evaluations> <nanoseconds>".
int standalone_main(const std::string& file, int index, int count);

struct RunStats {
  bool ok = false;
  std::string error;
  double seconds = 0.0;      // all workers known -> last commit
  double cpu_seconds = 0.0;  // of the coordinator process over the same span
  double main_cpu_seconds = 0.0;  // of its main thread (the runner's)
  double db_bytes = 0.0;     // database and WAL file at the end
  double evaluations = 0.0;  // committed by the runner
  coordinator::SchedulerCounters counters;
  std::vector<coordinator::EvalBatch> evaluated;
};

// Identity directories for a secured run (BM_SecurityCost).
struct BenchSecurity {
  std::string coordinator;
  std::string worker;  // of the name "bench"
};

// Runs `topology` through the runner on `workers` spawned workers, secured
// when `security` is given; records every evaluated batch when `record`.
// The database lives in TMPDIR for the run.
RunStats run_distributed(const std::string& topology_text, std::uint32_t domain, int workers,
                         const std::string& procs, bool stand_in, std::size_t batch_creatures, bool record,
                         coordinator::Store::Sync sync, const BenchSecurity* security = nullptr);
// The same with several topologies, each submitted as an experiment; ok
// when every one finished.
RunStats run_distributed(const std::vector<std::string>& topology_texts, std::uint32_t domain, int workers,
                         const std::string& procs, bool stand_in, std::size_t batch_creatures, bool record,
                         coordinator::Store::Sync sync, const BenchSecurity* security = nullptr);

struct Standalone {
  double steps_per_s = 0.0;
  double evals_per_s = 0.0;
  std::int64_t steps = 0;
};

// The evaluations of `batches` by `processes` standalone processes at once.
Standalone run_standalone(const std::vector<coordinator::EvalBatch>& batches, int processes);

// A benchmark program's main() after its internal modes: DDS on loopback
// only (deploy/dds/loopback.xml) with the discovery tag `tag`-<pid>, so no
// other run on this machine mixes in, then Google Benchmark on argv.
int run_benchmarks_on_loopback(int argc, char** argv, const std::string& tag);

}  // namespace mg
