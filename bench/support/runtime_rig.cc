#include "bench/support/runtime_rig.h"

#include <benchmark/benchmark.h>

#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <utility>

#include "coordinator/experiment/backend.h"
#include "coordinator/experiment/runner.h"
#include "coordinator/scheduler/runtime.h"
#include "coordinator/scheduler/runtime_backend.h"
#include "coordinator/service/stop_signals.h"
#include "coordinator/topology/topology.h"
#include "coordinator/transport/dds_coordinator_transport.h"
#include "worker/service/eval_pipe.h"
#include "worker/service/process_pool.h"
#include "worker/service/service.h"
#include "worker/transport/dds_worker_transport.h"

extern char** environ;

namespace mg {
namespace {

// Records every evaluation the runner got back, for the standalone replay.
class RecordingBackend : public coordinator::EvalBackend {
 public:
  explicit RecordingBackend(coordinator::EvalBackend& inner) : inner_(inner) {}
  std::size_t free_slots() const override { return inner_.free_slots(); }
  Status submit(std::uint64_t key, coordinator::RoundPlan& plan) override {
    coordinator::EvalBatch batch = plan.batch;  // before the inner backend takes the genomes
    MG_RETURN_IF_ERROR(inner_.submit(key, plan));
    pending_[key] = std::move(batch);
    return Status::ok();
  }
  Result<std::vector<coordinator::BatchDone>> collect(std::chrono::milliseconds max_wait) override {
    auto done = inner_.collect(max_wait);
    if (done.ok()) {
      for (const coordinator::BatchDone& d : *done) {
        auto it = pending_.find(d.key);
        if (it == pending_.end()) continue;
        if (d.results.ok()) evaluated.push_back(std::move(it->second));
        pending_.erase(it);
      }
    }
    return done;
  }
  void discard(std::uint64_t key) override {
    pending_.erase(key);
    inner_.discard(key);
  }
  std::vector<coordinator::EvalBatch> evaluated;

 private:
  coordinator::EvalBackend& inner_;
  std::map<std::uint64_t, coordinator::EvalBatch> pending_;
};

}  // namespace

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// CPU seconds (user + system) of this process, all its threads: the
// coordinator's main thread and the DDS threads; the workers are children.
double process_cpu_seconds() {
  rusage u {};
  getrusage(RUSAGE_SELF, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

// CPU seconds of the calling thread (the runner's: GA, planning, DDS).
double thread_cpu_seconds() {
  rusage u {};
  getrusage(RUSAGE_THREAD, &u);
  auto s = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
  return s(u.ru_utime) + s(u.ru_stime);
}

double peak_resident_bytes() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::strtod(line.c_str() + 6, nullptr);  // "VmHWM:  1234 kB"
  }
  return 0.0;
}

// ---- child processes

Spawned::Spawned(const std::vector<std::string>& args) {
  std::vector<std::string> a = {"/proc/self/exe"};
  a.insert(a.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  if (posix_spawn(&pid_, "/proc/self/exe", nullptr, nullptr, argv.data(), environ) != 0) pid_ = -1;
}

Spawned::~Spawned() {
  if (pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

int Spawned::stop() {
  if (pid_ <= 0) return -1;
  kill(pid_, SIGTERM);
  return wait();
}

int Spawned::wait() {
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int worker_main(std::uint32_t domain, const std::string& procs, const std::string& security) {
  coordinator::StopSignals signals;  // before the evaluators and DDS
  if (!signals.ok()) return 1;
  worker::WorkerSettings settings;
  settings.stand_in = procs == "stand-in";
  settings.name = "bench";
  settings.host = "localhost";
  settings.version = "bench";
  settings.worker_id = worker::make_worker_id(settings.name, settings.host);
  std::unique_ptr<worker::ProcessPool> pool;
  if (!settings.stand_in) {
    auto p = worker::ProcessPool::start(std::atoi(procs.c_str()), worker::evaluate_job);
    if (!p.ok()) return 1;
    pool = std::move(p).value();
  }
  auto transport = worker::DdsWorkerTransport::create(settings.worker_id, domain, security);
  if (!transport.ok()) {
    std::fprintf(stderr, "bench worker: %s\n", transport.status().message().c_str());
    return 1;
  }
  worker::WorkerService service(**transport, pool.get(), settings);
  return service.run(signals.fd()).is_ok() ? 0 : 1;
}

int standalone_main(const std::string& file, int index, int count) {
  std::ifstream in(file, std::ios::binary);
  std::vector<worker::EvalJob> jobs;
  for (int i = 0;; ++i) {
    std::uint32_t size = 0;
    if (!in.read(reinterpret_cast<char*>(&size), sizeof size)) break;
    std::vector<std::uint8_t> payload(size);
    if (!in.read(reinterpret_cast<char*>(payload.data()), size)) return 1;
    if (i % count != index) continue;
    auto job = worker::decode_job(payload);
    if (!job.ok()) return 1;
    jobs.push_back(std::move(job).value());
  }
  std::int64_t steps = 0;
  const auto t0 = Clock::now();
  for (const worker::EvalJob& j : jobs) steps += worker::evaluate_job(j).steps;
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - t0).count();
  std::printf("%lld %zu %lld\n", static_cast<long long>(steps), jobs.size(), static_cast<long long>(ns));
  return 0;
}

// ---- the coordinator side



// Runs `topology` through the runner on `workers` spawned workers, secured
// when `security` is given.
RunStats run_distributed(const std::string& topology_text, std::uint32_t domain, int workers,
                         const std::string& procs, bool stand_in, std::size_t batch_creatures, bool record,
                         coordinator::Store::Sync sync, const BenchSecurity* security) {
  return run_distributed(std::vector<std::string>{topology_text}, domain, workers, procs, stand_in, batch_creatures,
                         record, sync, security);
}

RunStats run_distributed(const std::vector<std::string>& topology_texts, std::uint32_t domain, int workers,
                         const std::string& procs, bool stand_in, std::size_t batch_creatures, bool record,
                         coordinator::Store::Sync sync, const BenchSecurity* security) {
  RunStats out;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mg-bench-runtime-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::vector<std::unique_ptr<Spawned>> children;
  for (int i = 0; i < workers; ++i) {
    std::vector<std::string> args = {"--as-worker", std::to_string(domain), procs};
    if (security != nullptr) args.push_back(security->worker);
    children.push_back(std::make_unique<Spawned>(args));
  }
  {
    std::vector<coordinator::Topology> topos;
    for (const std::string& text : topology_texts) {
      auto topo = coordinator::parse_topology(text, "bench.toml");
      if (!topo.ok()) {
        out.error = topo.status().message();
        return out;
      }
      topos.push_back(std::move(topo).value());
    }
    auto store = coordinator::Store::open((dir / "bench.db").string(), coordinator::Store::Mode::kReadWrite, sync);
    auto transport =
        coordinator::DdsCoordinatorTransport::create(domain, {}, security != nullptr ? security->coordinator : "");
    if (!store.ok() || !transport.ok()) {
      out.error = !store.ok() ? store.status().message() : transport.status().message();
      return out;
    }
    coordinator::SchedulerSettings settings;
    settings.session = static_cast<std::uint64_t>(getpid());
    settings.limits.max_creatures = batch_creatures;
    settings.stand_in = stand_in;
    coordinator::Runtime runtime(**transport, settings);
    coordinator::RuntimeBackend backend(runtime);
    RecordingBackend recorder(backend);
    coordinator::Runner runner(**store, record ? static_cast<coordinator::EvalBackend&>(recorder) : backend);
    std::vector<std::int64_t> ids;
    for (const coordinator::Topology& topo : topos) {
      auto id = runner.submit(topo);
      if (!id.ok()) {
        out.error = id.status().message();
        return out;
      }
      ids.push_back(*id);
    }
    const Status ready = runtime.run_until(
        [&] { return runtime.scheduler().usable_workers() >= static_cast<std::size_t>(workers); }, {-1, 60.0});
    if (!ready.is_ok()) {
      out.error = "workers: " + ready.message();
      return out;
    }
    const auto t0 = Clock::now();
    const double cpu0 = process_cpu_seconds();
    const double main0 = thread_cpu_seconds();
    const Status s = runner.run();
    out.seconds = since(t0);
    out.cpu_seconds = process_cpu_seconds() - cpu0;
    out.main_cpu_seconds = thread_cpu_seconds() - main0;
    std::error_code ec;
    for (const char* f : {"bench.db", "bench.db-wal"}) {
      const auto size = std::filesystem::file_size(dir / f, ec);
      if (!ec) out.db_bytes += static_cast<double>(size);
    }
    out.counters = runtime.scheduler().counters();
    for (const std::int64_t id : ids) out.evaluations += static_cast<double>(runner.evaluations_committed(id));
    out.evaluated = std::move(recorder.evaluated);
    out.ok = s.is_ok();
    if (!out.ok) out.error = s.message();
    for (const std::int64_t id : ids) {
      auto e = (*store)->experiment(id);
      if (out.ok && !(e.ok() && e->status == coordinator::ExperimentStage::kFinished)) {
        out.ok = false;
        out.error = e.ok() ? e->error : e.status().message();
      }
    }
  }
  for (auto& c : children) c->stop();
  std::filesystem::remove_all(dir);
  return out;
}


// The evaluations of `batches` by `processes` standalone processes at once.
Standalone run_standalone(const std::vector<coordinator::EvalBatch>& batches, int processes) {
  const std::string file = (std::filesystem::temp_directory_path() / ("mg-bench-jobs-" + std::to_string(getpid()))).string();
  {
    std::ofstream outf(file, std::ios::binary);
    for (const coordinator::EvalBatch& b : batches) {
      for (const coordinator::EvalItem& item : b.items) {
        const auto payload = worker::encode_job({{b.task, b.physics, b.budget}, item.env_seed, item.genome});
        const auto size = static_cast<std::uint32_t>(payload.size());
        outf.write(reinterpret_cast<const char*>(&size), sizeof size);
        outf.write(reinterpret_cast<const char*>(payload.data()), static_cast<std::streamsize>(size));
      }
    }
  }
  std::vector<std::string> outputs(static_cast<std::size_t>(processes));
  std::vector<FILE*> pipes;
  for (int i = 0; i < processes; ++i) {
    const std::string cmd = "/proc/" + std::to_string(getpid()) + "/exe --as-standalone " + file + " " +
                            std::to_string(i) + " " + std::to_string(processes);
    pipes.push_back(popen(cmd.c_str(), "r"));
  }
  Standalone s;
  double slowest = 0.0;
  std::int64_t evals = 0;
  for (FILE* p : pipes) {
    long long steps = 0;
    long long ns = 0;
    std::size_t n = 0;
    if (p != nullptr && std::fscanf(p, "%lld %zu %lld", &steps, &n, &ns) == 3) {
      s.steps += steps;
      evals += static_cast<std::int64_t>(n);
      slowest = std::max(slowest, static_cast<double>(ns) * 1e-9);
    }
    if (p != nullptr) pclose(p);
  }
  std::filesystem::remove(file);
  if (slowest > 0.0) {
    s.steps_per_s = static_cast<double>(s.steps) / slowest;
    s.evals_per_s = static_cast<double>(evals) / slowest;
  }
  return s;
}
int run_benchmarks_on_loopback(int argc, char** argv, const std::string& tag) {
  const std::string uri = std::string("file://") + MG_SOURCE_DIR + "/deploy/dds/loopback.xml,<Discovery><Tag>" + tag +
                          "-" + std::to_string(getpid()) + "</Tag></Discovery>";
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}

}  // namespace mg
