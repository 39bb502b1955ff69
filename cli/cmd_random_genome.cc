// `morphogrid random-genome --seed N`: prints a random Tier-1 genome as JSON,
// drawn by the same bounded generator evolution uses for fresh populations.
#include <cstdint>
#include <iostream>
#include <memory>

#include "cli/commands.h"
#include "proto/genome/json_codec.h"
#include "proto/genome/random_genome.h"
#include "proto/rng.h"

namespace mg::cli {

void add_random_genome_command(CLI::App& app, CommandList& commands) {
  struct Options {
    std::uint64_t seed = 1;
    bool compact = false;
  };
  auto opts = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("random-genome", "Print a random Tier-1 genome as JSON");
  sub->add_option("--seed", opts->seed, "Seed of the generator (same seed, same genome)");
  sub->add_flag("--compact", opts->compact, "Print on one line");

  commands.push_back({sub, [opts]() {
    Rng rng(Rng::derive(opts->seed, "random-genome"));
    const proto::Genome genome = proto::random_genome(rng);
    std::cout << proto::genome_to_json(genome, opts->compact ? -1 : 2) << "\n";
    return kExitOk;
  }});
}

}  // namespace mg::cli
