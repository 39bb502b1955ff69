// `morphogrid export --db FILE --individual ID [--compact]`: prints the
// genome of a stored individual as JSON (docs/genome.md), the form that
// `eval` reads. ID is the user-facing id (the individuals row id, as
// `status` prints it). Opens the database read-only. Exit 2: no such
// file, not a morphogrid database, another schema version, an unknown id.
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "cli/io.h"
#include "coordinator/store/store.h"
#include "proto/genome/json_codec.h"

namespace mg::cli {
namespace {

struct ExportOptions {
  std::string db;
  std::int64_t individual = 0;
  bool compact = false;
};

int run_export(const ExportOptions& o) {
  auto store = coordinator::Store::open(o.db, coordinator::Store::Mode::kReadOnly);
  if (!store.ok()) {
    print_error("export", store.status().message());
    return exit_for(store.status());
  }
  auto ref = (*store)->individual_by_id(o.individual);
  if (!ref.ok()) {
    print_error("export", "--individual " + std::to_string(o.individual) + ": " + ref.status().message());
    return exit_for(ref.status());
  }
  auto genome = (*store)->genome(ref->ground_id, ref->number);
  if (!genome.ok()) {
    print_error("export", genome.status().message());
    return exit_for(genome.status());
  }
  std::cout << proto::genome_to_json(*genome, o.compact ? -1 : 2) << "\n";
  return kExitOk;
}

}  // namespace

void add_export_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<ExportOptions>();
  CLI::App* sub = app.add_subcommand("export", "Print a stored individual's genome as JSON (what eval reads)");
  sub->add_option("--db", opts->db, "Database file")->required();
  sub->add_option("--individual", opts->individual, "Individual id (as status prints it)")->required();
  sub->add_flag("--compact", opts->compact, "One line instead of indented JSON");
  commands.push_back({sub, [opts]() { return run_export(*opts); }});
}

}  // namespace mg::cli
