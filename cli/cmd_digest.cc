// `morphogrid digest --db FILE [--experiment ID]`: prints one line, the
// 32-hex-digit Digest128 of the database's scientific content (genomes,
// fitnesses, tournaments, promotions; never timestamps, worker names or
// timings; docs/schema.md "Digest"), of one experiment or of all of them.
// A stand-in experiment among them gets a note on standard error.
// Opens the database read-only. Exit 2: no such file, not a morphogrid
// database, another schema version, a damaged file, an unknown experiment
// id; 1: the file could not be read.
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "cli/io.h"
#include "coordinator/status/status.h"
#include "coordinator/store/store.h"

namespace mg::cli {
namespace {

struct DigestOptions {
  std::string db;
  std::int64_t experiment = 0;  // 0: all
};

int run_digest(const DigestOptions& o) {
  auto store = coordinator::Store::open(o.db, coordinator::Store::Mode::kReadOnly);
  if (!store.ok()) {
    print_error("digest", store.status().message());
    return exit_for(store.status());
  }
  auto digest = o.experiment > 0 ? (*store)->experiment_digest(o.experiment) : (*store)->digest();
  if (!digest.ok()) {
    print_error("digest", digest.status().message());
    return exit_for(digest.status());
  }
  // Standard output stays the hash alone; a stand-in run says so here.
  auto notes = coordinator::digest_notes(**store, o.experiment > 0 ? std::optional(o.experiment) : std::nullopt);
  if (!notes.ok()) {
    print_error("digest", notes.status().message());
    return kExitFailure;
  }
  for (const std::string& note : *notes) std::cerr << "digest: note: " << note << "\n";
  std::cout << digest->hex() << "\n";
  return kExitOk;
}

}  // namespace

void add_digest_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<DigestOptions>();
  CLI::App* sub = app.add_subcommand("digest", "Print the content hash of a database (or of one experiment)");
  sub->add_option("--db", opts->db, "Database file")->required();
  sub->add_option("--experiment", opts->experiment, "Experiment id (default: every experiment)")
      ->check(CLI::PositiveNumber);
  commands.push_back({sub, [opts]() { return run_digest(*opts); }});
}

}  // namespace mg::cli
