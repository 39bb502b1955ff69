// The subcommands of `morphogrid`. Each cmd_*.cc adds one subcommand with
// its options and a run function; main() parses and runs the chosen one.
//
// Exit statuses (docs/cli.md): 0 done, 1 failed at run time, 2 bad input
// (command line, genome, topology, unknown id), 130 stopped by a signal.
#pragma once

#include <functional>
#include <vector>

#include <CLI/CLI.hpp>

namespace mg::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitStopped = 130;  // stopped by SIGINT/SIGTERM (run, coordinator, watch)

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;
};

using CommandList = std::vector<Command>;

// One per cmd_*.cc.
void add_random_genome_command(CLI::App& app, CommandList& commands);
void add_eval_command(CLI::App& app, CommandList& commands);
void add_evolve_command(CLI::App& app, CommandList& commands);
void add_run_command(CLI::App& app, CommandList& commands);
void add_digest_command(CLI::App& app, CommandList& commands);
void add_submit_command(CLI::App& app, CommandList& commands);
void add_cancel_command(CLI::App& app, CommandList& commands);
void add_worker_command(CLI::App& app, CommandList& commands);
void add_coordinator_command(CLI::App& app, CommandList& commands);
void add_status_command(CLI::App& app, CommandList& commands);
void add_watch_command(CLI::App& app, CommandList& commands);
void add_export_command(CLI::App& app, CommandList& commands);
void add_replay_command(CLI::App& app, CommandList& commands);
void add_assess_command(CLI::App& app, CommandList& commands);
void add_plot_command(CLI::App& app, CommandList& commands);
void add_report_command(CLI::App& app, CommandList& commands);
void add_dds_config_command(CLI::App& app, CommandList& commands);

}  // namespace mg::cli
