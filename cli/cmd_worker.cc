// `morphogrid worker [--procs N] [--name NAME] [--capacity C] [--domain ID]
//  [--drain-timeout S] [--bench-stand-in] [--log-batches] [--quiet]`: a
// stateless evaluation worker of the distributed runtime (docs/runtime.md).
// It announces itself over DDS, evaluates the batches a coordinator sends
// to its partition with N evaluator processes, and publishes one result
// per batch.
//
// Order matters: SIGTERM/SIGINT are blocked (read through a signalfd) and
// the evaluator processes forked before the DDS participant exists, so no
// child inherits DDS threads or a signal disposition it should not have.
//
// SIGTERM/SIGINT: stop taking work, finish the batches in hand (at most
// --drain-timeout seconds), withdraw, exit 0; a second signal abandons the
// batches in hand. Exit 1: DDS could not start, or every evaluator process
// died. Exit 2: bad command line.
//
// --bench-stand-in is a BENCHMARK MODE: no physics, a stand-in fitness
// (worker/service/stand_in.h); only a coordinator in the same mode uses
// such a worker.
#include <unistd.h>

#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/io.h"
#include "cli/security_option.h"
#include "coordinator/service/log_line.h"
#include "coordinator/service/stop_signals.h"
#include "proto/version.h"
#include "proto/worker_name.h"
#include "worker/service/process_pool.h"
#include "worker/service/service.h"
#include "worker/transport/dds_worker_transport.h"

namespace mg::cli {
namespace {

struct WorkerOptions {
  int procs = 1;
  std::string name;
  std::uint32_t capacity = 0;
  std::int64_t domain = -1;
  double drain_timeout_s = 60.0;
  bool stand_in = false;
  bool quiet = false;
  bool log_batches = false;
  std::string security;
};

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "localhost";
  return buf;
}

int run_worker(const WorkerOptions& o) {
  if (o.procs < 1 || o.procs > 1024) {
    print_error("worker", "--procs: must be in [1, 1024], got " + std::to_string(o.procs));
    return kExitBadInput;
  }
  if (o.domain < -1 || o.domain > 232) {
    print_error("worker", "--domain: must be in [0, 232], got " + std::to_string(o.domain));
    return kExitBadInput;
  }
  if (!(o.drain_timeout_s >= 0.0 && o.drain_timeout_s <= 86400.0)) {
    print_error("worker", "--drain-timeout: must be in [0, 86400] seconds");
    return kExitBadInput;
  }
  auto security = security_dir(o.security);
  if (!security.ok()) {
    print_error("worker", security.status().message());
    return kExitBadInput;
  }
  // A worker identity's permissions grant the partitions of its own name
  // only: that name is the default, and another one is refused here, not
  // by every batch the coordinator could not deliver.
  const bool worker_identity = !security->empty() && identity_role(*security) == "worker";
  const std::string identity = worker_identity ? identity_name(*security) : std::string();
  const std::string host = host_name();
  const std::string name = !o.name.empty() ? o.name : !identity.empty() ? identity : host;
  if (!identity.empty() && name != identity) {
    print_error("worker", "--name " + name + ": the worker identity in " + *security + " is '" + identity +
                              "'; its permissions grant only the batch partitions mg.worker." + identity + ".*");
    return kExitBadInput;
  }
  if (const Status s = proto::check_worker_name(o.name.empty() ? "host name" : "--name", name); !s.is_ok()) {
    print_error("worker", s.message());
    return kExitBadInput;
  }
  coordinator::StopSignals signals;  // before the evaluators and DDS
  if (!signals.ok()) {
    print_error("worker", "cannot watch SIGTERM/SIGINT (signalfd failed)");
    return kExitFailure;
  }

  worker::WorkerSettings settings;
  settings.name = name;
  settings.host = host;
  settings.version = proto::kVersion;
  settings.worker_id = worker::make_worker_id(settings.name, host);
  settings.capacity = o.capacity;
  settings.stand_in = o.stand_in;
  settings.drain_timeout_s = o.drain_timeout_s;
  settings.log_batches = o.log_batches;
  const std::string who = "worker " + settings.worker_id;
  if (!o.quiet) settings.log = [who](const std::string& line) { coordinator::log_line(who, line); };

  // Fork the evaluators while this process is still single-threaded.
  std::unique_ptr<worker::ProcessPool> pool;
  if (!o.stand_in) {
    auto started = worker::ProcessPool::start(o.procs, worker::evaluate_job);
    if (!started.ok()) {
      print_error("worker", started.status().message());
      return kExitFailure;
    }
    pool = std::move(started).value();
  }
  const std::uint32_t domain = o.domain < 0 ? worker::kDefaultDomain : static_cast<std::uint32_t>(o.domain);
  auto transport = worker::DdsWorkerTransport::create(settings.worker_id, domain, *security);
  if (!transport.ok()) {
    print_error("worker", transport.status().message());
    return kExitFailure;
  }
  worker::WorkerService service(**transport, pool.get(), settings);
  if (!o.quiet) {
    coordinator::log_line(who, std::string(o.stand_in ? "BENCHMARK STAND-IN MODE (no physics), " : "") + "serving with " +
                      std::to_string(pool ? pool->size() : 0) + " evaluator processes, capacity " +
                      std::to_string(service.status().capacity) + " batches");
  }
  const Status s = service.run(signals.fd());
  const worker::WorkerCounters& c = service.counters();
  if (!o.quiet) {
    coordinator::log_line(who, "done: " + std::to_string(c.batches_done) + " batches, " + std::to_string(c.creatures_done) +
                      " creatures, " + std::to_string(c.batches_rejected) + " rejected, " +
                      std::to_string(c.batches_failed) + " failed, " + std::to_string(c.batches_dropped) +
                      " dropped");
  }
  if (!s.is_ok()) {
    print_error("worker", s.message());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace

void add_worker_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<WorkerOptions>();
  CLI::App* sub = app.add_subcommand("worker", "Serve evaluations to a coordinator over DDS");
  sub->add_option("--procs", opts->procs, "Evaluator processes (one creature at a time each)")->capture_default_str();
  sub->add_option("--name", opts->name, "Name shown by the coordinator (default: the host name)");
  sub->add_option("--capacity", opts->capacity, "Batches held at once (default: procs + 1)");
  sub->add_option("--domain", opts->domain, "DDS domain id (default: the configuration's)");
  add_security_option(sub, opts->security);
  sub->add_option("--drain-timeout", opts->drain_timeout_s, "Seconds to finish the batches in hand after SIGTERM")
      ->capture_default_str();
  sub->add_flag("--bench-stand-in", opts->stand_in,
                "BENCHMARK MODE: no physics, a stand-in fitness; only for bench/bench_runtime");
  sub->add_flag("--quiet", opts->quiet, "No log lines on standard error");
  sub->add_flag("--log-batches", opts->log_batches, "A log line per batch accepted and per result published");
  commands.push_back({sub, [opts]() { return run_worker(*opts); }});
}

}  // namespace mg::cli
