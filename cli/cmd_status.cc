// `morphogrid status [--db FILE] [--experiment ID] [--json] [--domain N]
//  [--wait S]`: what an experiment is doing (docs/cli.md "status"). With
// --db it reads the database (opened read-only, never changed, also while
// a coordinator writes it); without, it listens to the cluster's DDS status
// topics for --wait seconds (default 2) and reports what it heard. Prints
// tables per experiment (tiers, grounds, pools, promotions) and the
// workers, or with --json one object (coordinator/status/status.h).
//
// Exit: 0 printed; 1 DDS or a database read failed; 2 bad command line, no
// such database file, not a morphogrid database or another schema version,
// an unknown --experiment id (from the cluster: none heard of that id).
#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "cli/io.h"
#include "cli/security_option.h"
#include "coordinator/status/status_source.h"
#include "coordinator/status/status_text.h"
#include "coordinator/transport/dds_coordinator_transport.h"
#include "coordinator/transport/dds_status_reader.h"

namespace mg::cli {
namespace {

struct StatusOptions {
  std::string db;
  std::int64_t experiment = 0;  // 0: all
  bool json = false;
  std::int64_t domain = -1;
  double wait_s = 2.0;
  std::string security;
};

int run_status(const StatusOptions& o) {
  if (o.domain < -1 || o.domain > 230) {
    print_error("status", "--domain: must be in [0, 230], got " + std::to_string(o.domain));
    return kExitBadInput;
  }
  if (!(o.wait_s >= 0.0 && o.wait_s <= 3600.0)) {
    print_error("status", "--wait: must be in [0, 3600] seconds, got " + std::to_string(o.wait_s));
    return kExitBadInput;
  }
  auto security = security_dir(o.security);
  if (!security.ok()) {
    print_error("status", security.status().message());
    return kExitBadInput;
  }
  const std::optional<std::int64_t> experiment = o.experiment > 0 ? std::optional(o.experiment) : std::nullopt;
  const std::uint32_t domain = o.domain < 0 ? coordinator::kDefaultDomain : static_cast<std::uint32_t>(o.domain);
  auto source = o.db.empty() ? coordinator::open_cluster_status(domain, experiment, *security)
                             : coordinator::StatusSource::open_database(o.db, experiment);
  if (!source.ok()) {
    print_error("status", source.status().message());
    return exit_for(source.status());
  }
  auto report = (*source)->read(std::chrono::milliseconds(static_cast<std::int64_t>(o.wait_s * 1000.0)));
  if (!report.ok()) {
    print_error("status", report.status().message());
    return exit_for(report.status());
  }
  if (o.json) {
    std::cout << coordinator::status_json(*report).dump(2) << "\n";
  } else {
    std::cout << coordinator::status_text(*report);
  }
  return kExitOk;
}

}  // namespace

void add_status_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<StatusOptions>();
  CLI::App* sub = app.add_subcommand("status", "Show grounds, pools, promotions and workers (database or cluster)");
  sub->add_option("--db", opts->db, "Database file (read-only); without it, listen to the cluster over DDS");
  sub->add_option("--experiment", opts->experiment, "Only this experiment id")->check(CLI::PositiveNumber);
  sub->add_flag("--json", opts->json, "Print one JSON object (docs/cli.md \"status --json\")");
  sub->add_option("--domain", opts->domain, "DDS domain id (default: the configuration's)");
  add_security_option(sub, opts->security);
  sub->add_option("--wait", opts->wait_s, "Seconds to listen to the cluster")->capture_default_str();
  commands.push_back({sub, [opts]() { return run_status(*opts); }});
}

}  // namespace mg::cli
