// `morphogrid replay --db FILE --individual ID --out FILE.svg|.png|.json|.html
// [--light on|off] [--seed N] [--frame-interval S] [--trial N]`: re-simulates a stored
// individual with its ground's settings (replay/replay.h) and writes a
// time-lapse SVG or PNG, the trajectory JSON or a standalone 3-D viewer
// page (plot/replay_file.h, docs/replay.md). Prints
// one line saying what was written. Opens the database read-only. Exit 2:
// no such file, not a morphogrid database, another schema version, an
// unknown id, an unknown --out extension; 1: the output cannot be written.
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "cli/commands.h"
#include "cli/io.h"
#include "coordinator/store/store.h"
#include "plot/replay_file.h"
#include "replay/replay.h"

namespace mg::cli {
namespace {

struct ReplayCommandOptions {
  std::string db;
  std::int64_t individual = 0;
  std::string out;
  std::string light = "on";
  std::optional<std::uint64_t> seed;
  double frame_interval_s = 1.0 / 30.0;
  int trial = 0;
};

int run_replay(const ReplayCommandOptions& o) {
  if (o.light != "on" && o.light != "off") {
    print_error("replay", "--light: must be on or off, got \"" + o.light + "\"");
    return kExitBadInput;
  }
  auto store = coordinator::Store::open(o.db, coordinator::Store::Mode::kReadOnly);
  if (!store.ok()) {
    print_error("replay", store.status().message());
    return exit_for(store.status());
  }
  replay::ReplayOptions options;
  options.light = o.light == "on";
  options.seed = o.seed;
  options.frame_interval_s = o.frame_interval_s;
  options.trial = o.trial;
  if (Status st = plot::check_replay_path(o.out); !st.is_ok()) {
    print_error("replay", st.message());
    return kExitBadInput;
  }
  auto t = replay::replay_individual(**store, o.individual, options);
  if (!t.ok()) {
    const bool unknown = t.status().code() == Status::Code::kNotFound;
    print_error("replay", (unknown ? "--individual " + std::to_string(o.individual) + ": " : std::string()) +
                              t.status().message());
    return exit_for(t.status());
  }
  if (Status st = plot::write_trajectory(*t, o.out); !st.is_ok()) {
    print_error("replay", st.message());
    return exit_for(st);
  }
  std::cout << "wrote " << o.out << ": ground " << t->ground << ", individual " << t->individual << ", task "
            << t->task << (t->light_off ? " (light off)" : "") << ", seed " << t->seed << ", ";
  if (t->valid) {
    std::cout << "fitness " << t->fitness;
  } else {
    std::cout << "invalid (" << t->failure << ": " << t->detail << ")";
  }
  if (t->stored_fitness) std::cout << " (stored " << *t->stored_fitness << ")";
  if (t->trials > 1) {
    std::cout << ", trial " << t->trial << " of " << t->trials << " drawn";
    if (t->trial_fitness) std::cout << " (its fitness " << *t->trial_fitness << ")";
  }
  std::cout << ", " << t->frames.size() << " frames\n";
  return kExitOk;
}

}  // namespace

void add_replay_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<ReplayCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "replay", "Re-simulate a stored individual: time-lapse SVG/PNG, trajectory JSON or 3-D HTML viewer");
  sub->add_option("--db", opts->db, "Database file")->required();
  sub->add_option("--individual", opts->individual, "Individual id (as status prints it)")->required();
  sub->add_option("--out", opts->out, "Output file: .svg, .png, .json or .html")->required();
  sub->add_option("--light", opts->light, "on, or off: no light source (light-task creatures)")
      ->capture_default_str();
  sub->add_option("--seed", opts->seed,
                  "Environment seed (default: that of the individual's best stored evaluation)");
  sub->add_option("--frame-interval", opts->frame_interval_s, "Seconds between recorded frames, in (0, 10]")
      ->capture_default_str();
  sub->add_option("--trial", opts->trial,
                  "Light trial to draw, from 0 (a light ground with trials = K: 0 .. K-1)")
      ->capture_default_str();
  commands.push_back({sub, [opts]() { return run_replay(*opts); }});
}

}  // namespace mg::cli
