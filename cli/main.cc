// morphogrid: the command-line entry point. Each subcommand lives in its own
// cmd_*.cc; this file parses the command line and runs the chosen one.
#include <iostream>
#include <set>
#include <string>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/dds_config.h"
#include "coordinator/store/schema.h"
#include "proto/version.h"

int main(int argc, char** argv) {
  // Without a configuration, DDS stays on this machine (cli/dds_config.h).
  const bool loopback_default = mg::cli::default_to_loopback_dds();
  CLI::App app{"morphogrid: evolve embodied virtual creatures in tiered Training Grounds"};
  // The version and the database schema this build reads (docs/schema.md).
  app.set_version_flag("--version", std::string("morphogrid ") + mg::proto::kVersion + ", database schema " +
                                        std::to_string(mg::coordinator::kSchemaVersion));
  app.require_subcommand(1);

  mg::cli::CommandList commands;
  mg::cli::add_random_genome_command(app, commands);
  mg::cli::add_eval_command(app, commands);
  mg::cli::add_evolve_command(app, commands);
  mg::cli::add_run_command(app, commands);
  mg::cli::add_digest_command(app, commands);
  mg::cli::add_submit_command(app, commands);
  mg::cli::add_cancel_command(app, commands);
  mg::cli::add_worker_command(app, commands);
  mg::cli::add_coordinator_command(app, commands);
  mg::cli::add_status_command(app, commands);
  mg::cli::add_watch_command(app, commands);
  mg::cli::add_export_command(app, commands);
  mg::cli::add_replay_command(app, commands);
  mg::cli::add_assess_command(app, commands);
  mg::cli::add_plot_command(app, commands);
  mg::cli::add_report_command(app, commands);
  mg::cli::add_dds_config_command(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help or the usage error
    return rc == 0 ? mg::cli::kExitOk : mg::cli::kExitBadInput;
  }
  // The commands that talk to a cluster (`run` has a loopback domain of its own).
  const std::set<std::string> cluster_commands = {"coordinator", "worker", "status", "watch", "submit", "cancel"};
  for (const auto& command : commands) {
    if (!command.app->parsed()) continue;
    const std::string name = command.app->get_name();
    const CLI::Option* db = command.app->get_option_no_throw("--db");
    const bool reads_a_file = (name == "status" || name == "watch") && db != nullptr && db->count() > 0;
    if (loopback_default && cluster_commands.count(name) != 0 && !reads_a_file) {
      std::cerr << "morphogrid " << name
                << ": CYCLONEDDS_URI is not set: DDS on loopback only (this machine); a cluster's hosts need the file "
                   "`morphogrid dds-config` writes (docs/deploy.md)\n";
    }
    return command.run();
  }
  return mg::cli::kExitBadInput;
}
