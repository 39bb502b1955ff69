// morphogrid: the command-line entry point. Each subcommand lives in its own
// cmd_*.cc; this file parses the command line and runs the chosen one.
#include <string>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "coordinator/store/schema.h"
#include "proto/version.h"

int main(int argc, char** argv) {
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
  mg::cli::add_plot_command(app, commands);
  mg::cli::add_dds_config_command(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help or the usage error
    return rc == 0 ? mg::cli::kExitOk : mg::cli::kExitBadInput;
  }
  for (const auto& command : commands) {
    if (command.app->parsed()) return command.run();
  }
  return mg::cli::kExitBadInput;
}
