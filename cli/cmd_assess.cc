// `morphogrid assess --db FILE [--experiment ID] [--individual ID]...
// [--placements K] [--seed S] [--level L] [--procs N] [--json]`: evaluates
// stored individuals on K held-out light placements (cli/assess.h) and
// stores each assessment in the database (docs/schema.md "assessments")
// as soon as it is done, so an interrupted assessment keeps what it
// finished and a repeated one replaces its like with the same numbers.
// Prints one line per individual (or, with --json, one JSON object).
//
// The file is opened read-write and takes the writer lock, so assess waits
// for no coordinator: while one runs on the file it exits 1 naming the lock.
// Exit 2: bad options, no such file, another schema version, an unknown
// experiment or individual, several experiments without --experiment.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/assess.h"
#include "cli/commands.h"
#include "cli/io.h"
#include "coordinator/store/store.h"

namespace mg::cli {
namespace {

struct AssessCommandOptions {
  std::string db;
  std::optional<std::int64_t> experiment;
  std::vector<std::int64_t> individuals;
  int placements = 20;
  std::optional<std::uint64_t> seed;
  double level = 0.95;
  int procs = 0;  // 0: one per core
  bool json = false;
};

std::string bad_option(const AssessCommandOptions& o) {
  if (o.placements < 1 || o.placements > 10000) {
    return "--placements: must be in [1, 10000], got " + std::to_string(o.placements);
  }
  if (!(o.level > 0.0 && o.level < 1.0)) return "--level: must be in (0, 1)";
  if (o.procs < 0 || o.procs > 1024) return "--procs: must be in [0, 1024], got " + std::to_string(o.procs);
  return "";
}

// The experiment to assess: --experiment, or the file's only one.
Result<coordinator::ExperimentRow> chosen_experiment(const coordinator::Store& store,
                                                     const std::optional<std::int64_t>& id) {
  if (id) return store.experiment(*id);
  auto all = store.experiments();
  MG_RETURN_IF_ERROR(all);
  if (all->size() != 1) {
    return Status::invalid_argument(store.path() + " holds " + std::to_string(all->size()) +
                                    " experiments: choose one with --experiment ID");
  }
  return all->front();
}

std::string fixed(std::optional<double> v, int digits = 4) {
  if (!v) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << *v;
  return s.str();
}

nlohmann::json to_json(std::int64_t id, const std::string& label, const coordinator::AssessmentRow& a) {
  auto opt = [](std::optional<double> v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
  nlohmann::json fitness = nlohmann::json::array();
  for (const coordinator::AssessmentPlacement& p : a.by_placement) {
    fitness.push_back(p.valid ? nlohmann::json(p.fitness) : nlohmann::json(p.failure));
  }
  return {{"individual", id}, {"ground", label}, {"placements", a.placements}, {"valid", a.valid},
          {"mean", opt(a.mean)}, {"sd", opt(a.sd)}, {"ci_low", opt(a.ci_low)}, {"ci_high", opt(a.ci_high)},
          {"level", a.level}, {"tournament_fitness", opt(a.tournament_fitness)}, {"fitness", fitness}};
}

int run_assess(const AssessCommandOptions& o) {
  if (const std::string bad = bad_option(o); !bad.empty()) {
    print_error("assess", bad);
    return kExitBadInput;
  }
  AssessOptions options;
  options.placements = o.placements;
  options.level = o.level;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  options.processes = o.procs > 0 ? o.procs : static_cast<int>(std::min(cores, 1024u));
  // Forked before anything else runs (process_pool.h).
  auto pool = worker::ProcessPool::start(options.processes, worker::evaluate_job);
  if (!pool.ok()) {
    print_error("assess", pool.status().message());
    return kExitFailure;
  }
  // A missing file is an error, not a new database.
  if (auto probe = coordinator::Store::open(o.db, coordinator::Store::Mode::kReadOnly); !probe.ok()) {
    print_error("assess", probe.status().message());
    return exit_for(probe.status());
  }
  auto store = coordinator::Store::open(o.db, coordinator::Store::Mode::kReadWrite);
  if (!store.ok()) {
    print_error("assess", store.status().message());
    return exit_for(store.status());
  }
  auto experiment = chosen_experiment(**store, o.experiment);
  if (!experiment.ok()) {
    print_error("assess", experiment.status().message());
    return exit_for(experiment.status());
  }
  const std::uint64_t seed = o.seed.value_or(default_assessment_seed(experiment->seed));
  std::vector<std::int64_t> ids = o.individuals;
  if (ids.empty()) {
    auto bests = final_bests(**store, experiment->id);
    if (!bests.ok()) {
      print_error("assess", bests.status().message());
      return exit_for(bests.status());
    }
    for (const coordinator::IndividualRef& r : *bests) ids.push_back(r.id);
  }
  auto grounds = (*store)->grounds(experiment->id);
  if (!grounds.ok()) {
    print_error("assess", grounds.status().message());
    return exit_for(grounds.status());
  }
  nlohmann::json out = {{"experiment", experiment->id}, {"seed", seed}, {"placements", o.placements},
                        {"assessments", nlohmann::json::array()}};
  for (std::int64_t id : ids) {
    auto a = assess_individual(**store, id, seed, options, **pool);
    if (!a.ok()) {
      const bool unknown = a.status().code() == Status::Code::kNotFound;
      print_error("assess", (unknown ? "--individual " + std::to_string(id) + ": " : std::string()) +
                                a.status().message());
      return exit_for(a.status());
    }
    std::string label;
    for (const coordinator::GroundRow& g : *grounds) {
      if (g.id == a->ground_id) label = g.label;
    }
    if (label.empty()) {
      print_error("assess", "--individual " + std::to_string(id) + ": not in experiment " +
                                std::to_string(experiment->id));
      return kExitBadInput;
    }
    if (Status st = (*store)->write_assessment(*a); !st.is_ok()) {
      print_error("assess", st.message());
      return exit_for(st);
    }
    if (o.json) {
      out["assessments"].push_back(to_json(id, label, *a));
    } else {
      std::cout << label << " #" << id << ": held-out mean " << fixed(a->mean) << " [" << fixed(a->ci_low) << ", "
                << fixed(a->ci_high) << "] over " << a->valid << " of " << a->placements
                << " placements; tournament fitness " << fixed(a->tournament_fitness) << "\n";
    }
  }
  if (o.json) std::cout << out.dump(2) << "\n";
  return kExitOk;
}

}  // namespace

void add_assess_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<AssessCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "assess", "Evaluate stored individuals on held-out light placements and store the assessment");
  sub->add_option("--db", opts->db, "Database file")->required();
  sub->add_option("--experiment", opts->experiment, "Experiment id (default: the file's only one)");
  sub->add_option("--individual", opts->individuals,
                  "Individual id (as status prints it); repeat for several (default: each finished light "
                  "ground's final best)");
  sub->add_option("--placements", opts->placements, "Held-out light placements per individual, 1..10000")
      ->capture_default_str();
  sub->add_option("--seed", opts->seed, "Seed of the placements (default: derived from the experiment's seed)");
  sub->add_option("--level", opts->level, "Confidence level of the mean's interval")->capture_default_str();
  sub->add_option("--procs", opts->procs, "Evaluator processes (default: one per core)");
  sub->add_flag("--json", opts->json, "One JSON object instead of lines");
  commands.push_back({sub, [opts]() { return run_assess(*opts); }});
}

}  // namespace mg::cli
