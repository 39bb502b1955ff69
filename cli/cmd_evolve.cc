// `morphogrid evolve --task walk|jump|light --population P --tournaments T
//  --seed S [--eval-seconds X] [--vision LIST] [--from GENOME.json] [--json]`:
// runs one Training Ground in this process (docs/evolution.md).
//
// Without --from: Tier 1, random genotypes, all operators (each genome
// vision-infused when --vision is given). With --from: Tier 2, clones of the
// genome, vision-infused, weight mutation only. Prints a summary, or with
// --json one object: initial_best, initial_mean, final_best, final_mean,
// digest (population_digest of the final population), curve
// ([[tournament, best, mean], ...], tournament 0 = after the census) and
// run facts. Best/mean are null when no individual is evaluated and valid.
// A progress line goes to standard error when it is a terminal.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/io.h"
#include "cli/local_evaluator.h"
#include "coordinator/evolution/ground.h"
#include "proto/genome/json_codec.h"

namespace mg::cli {
namespace {

struct EvolveOptions {
  std::string task = "walk";
  int population = 60;
  std::int64_t tournaments = 600;
  std::uint64_t seed = 1;
  double eval_seconds = 10.0;
  std::string vision;
  std::string from;
  int tournament_size = 3;
  int round_size = 0;
  std::string save_best;
  double weight_probability = 0.10;
  double weight_sigma = 0.5;
  double infusion_weight_range = 1.0;
  double light_relocation_s = 0.0;
  bool json = false;
};

nlohmann::json stat_or_null(const coordinator::PopulationStats& s, double v) {
  return s.valid > 0 ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// The ground's settings from the options, or the bad input's message.
Result<coordinator::GroundSpec> ground_spec(const EvolveOptions& o) {
  const auto kind = proto::parse_task(o.task);
  if (!kind) return Status::invalid_argument("--task: unknown task \"" + o.task + "\" (walk, jump or light)");
  if (!(o.eval_seconds > 0.0 && o.eval_seconds <= 3600.0)) {
    return Status::invalid_argument("--eval-seconds: must be in (0, 3600], got " + std::to_string(o.eval_seconds));
  }
  auto vision = coordinator::parse_vision_list(o.vision);
  if (!vision.ok()) return Status::invalid_argument("--vision: " + vision.status().message());
  coordinator::GroundSpec spec;
  spec.experiment_seed = o.seed;
  spec.population = o.population;
  spec.tournaments = o.tournaments;
  spec.tournament_size = o.tournament_size;
  spec.round_size = o.round_size;
  spec.task.kind = *kind;
  spec.task.eval_seconds = o.eval_seconds;
  spec.task.light.relocation_period_s = o.light_relocation_s;
  spec.vision = *vision;
  spec.operators.weights.probability = o.weight_probability;
  spec.operators.weights.sigma = o.weight_sigma;
  spec.infusion.weight_range = o.infusion_weight_range;
  return spec;
}

// Tier 1 from random genotypes, or Tier 2 from the --from genome.
Result<coordinator::Ground> create_ground(const EvolveOptions& o, const coordinator::GroundSpec& spec) {
  if (o.from.empty()) return coordinator::Ground::create(spec);
  auto text = read_text_file(o.from);
  MG_RETURN_IF_ERROR(text);
  auto seed = proto::parse_genome_json(*text, spec.budget);
  if (!seed.ok()) return Status::invalid_argument(o.from + ": " + seed.status().message());
  return coordinator::Ground::create_from_seed(spec, *seed);
}

// What the run did, for the summary.
struct EvolveRecord {
  nlohmann::json curve = nlohmann::json::array();
  coordinator::PopulationStats initial;
  int census_passes = 0;
  int topped_up = 0;
  int fell_back = 0;
  std::int64_t ops[coordinator::kOperatorCount] = {};
};

void record_step(const coordinator::StepOutcome& out, EvolveRecord& r) {
  if (out.census) {
    ++r.census_passes;
    if (!out.census_done) r.topped_up += static_cast<int>(out.births.size());
    if (out.census_done) {
      r.initial = out.stats;
      r.curve.push_back({0, stat_or_null(r.initial, r.initial.best), stat_or_null(r.initial, r.initial.mean)});
    }
  }
  for (const coordinator::TournamentRecord& t : out.tournaments) {
    r.curve.push_back({t.index + 1, stat_or_null(t.stats, t.stats.best), stat_or_null(t.stats, t.stats.mean)});
    ++r.ops[static_cast<int>(t.op)];
    r.fell_back += t.fell_back ? 1 : 0;
  }
}

// Steps the ground to its end; a progress line on a terminal.
Status evolve(coordinator::Ground& ground, LocalEvaluator& evaluator, const EvolveOptions& o, EvolveRecord& r) {
  const bool progress = isatty(fileno(stderr)) != 0;
  while (!ground.finished()) {
    auto out = ground.step(evaluator);
    if (!out.ok()) {
      if (progress) std::cerr << "\n";
      return out.status();
    }
    record_step(*out, r);
    if (progress && out->census) {
      std::fprintf(stderr, "\revolve: census pass %d, %d of %d can move   ", r.census_passes, out->moving,
                   o.population);
    } else if (progress) {
      std::fprintf(stderr, "\revolve: tournament %lld/%lld  best %.4f  mean %.4f   ",
                   static_cast<long long>(ground.state().tournaments), static_cast<long long>(o.tournaments),
                   out->stats.best, out->stats.mean);
    }
  }
  if (progress) std::cerr << "\n";
  return Status::ok();
}

nlohmann::json summary_json(const EvolveOptions& o, const coordinator::Ground& ground, const EvolveRecord& r,
                            const coordinator::Individual* best, std::uint64_t evaluations) {
  const coordinator::GaState& state = ground.state();
  const coordinator::PopulationStats final_stats = coordinator::population_stats(state);
  nlohmann::json operators = nlohmann::json::object();
  for (int i = 0; i < coordinator::kOperatorCount; ++i) {
    if (r.ops[i] > 0) operators[std::string(coordinator::operator_name(static_cast<coordinator::Operator>(i)))] = r.ops[i];
  }
  return nlohmann::json{
      {"task", o.task},
      {"tier", state.tier},
      {"population", o.population},
      {"tournaments", state.tournaments},
      {"tournament_size", o.tournament_size},
      {"round_size", coordinator::effective_round_size(ground.spec())},
      {"seed", o.seed},
      {"eval_seconds", o.eval_seconds},
      {"vision", coordinator::format_vision_list(ground.spec().vision)},
      {"from", o.from},
      {"initial_best", stat_or_null(r.initial, r.initial.best)},
      {"initial_mean", stat_or_null(r.initial, r.initial.mean)},
      {"final_best", stat_or_null(final_stats, final_stats.best)},
      {"final_mean", stat_or_null(final_stats, final_stats.mean)},
      {"final_valid", final_stats.valid},
      {"best_id", best != nullptr ? nlohmann::json(best->id) : nlohmann::json(nullptr)},
      {"digest", coordinator::population_digest(state).hex()},
      {"evaluations", evaluations},
      {"census_passes", r.census_passes},
      {"topped_up", r.topped_up},
      {"operators", operators},
      {"fell_back", r.fell_back},
      {"curve", r.curve},
  };
}

int run_evolve(const EvolveOptions& o) {
  auto spec = ground_spec(o);
  if (!spec.ok()) {
    print_error("evolve", spec.status().message());
    return kExitBadInput;
  }
  auto created = create_ground(o, *spec);
  if (!created.ok()) {
    print_error("evolve", created.status().message());
    return kExitBadInput;
  }
  coordinator::Ground ground = std::move(created).value();
  LocalEvaluator evaluator;
  EvolveRecord record;
  if (Status s = evolve(ground, evaluator, o, record); !s.is_ok()) {
    print_error("evolve", s.message());
    return kExitFailure;
  }
  const coordinator::GaState& state = ground.state();
  const coordinator::Individual* best = nullptr;
  for (const coordinator::Individual& ind : state.population) {
    if (ind.evaluated && ind.valid && (best == nullptr || ind.fitness > best->fitness)) best = &ind;
  }
  if (!o.save_best.empty() && best != nullptr) {
    std::ofstream file(o.save_best);
    file << proto::genome_to_json(best->genome) << "\n";
    if (!file) {
      print_error("evolve", o.save_best + ": cannot write");
      return kExitFailure;
    }
  }
  if (o.json) {
    std::cout << summary_json(o, ground, record, best, evaluator.evaluations()).dump() << "\n";
    return kExitOk;
  }
  const coordinator::PopulationStats final_stats = coordinator::population_stats(state);
  std::cout << "evolve " << o.task << " (tier " << state.tier << "), population " << o.population << ", "
            << state.tournaments << " tournaments, seed " << o.seed << ": initial best " << record.initial.best
            << ", final best " << final_stats.best << ", final mean " << final_stats.mean << ", "
            << evaluator.evaluations() << " evaluations, digest " << coordinator::population_digest(state).hex()
            << "\n";
  return kExitOk;
}

}  // namespace

void add_evolve_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<EvolveOptions>();
  CLI::App* sub = app.add_subcommand("evolve", "Run one Training Ground in this process");
  sub->add_option("--task", opts->task, "walk, jump or light")->capture_default_str();
  sub->add_option("--population", opts->population, "Population size")->capture_default_str();
  sub->add_option("--tournaments", opts->tournaments, "Tournaments to run after the census")
      ->capture_default_str();
  sub->add_option("--seed", opts->seed, "Experiment seed (same seed, same digest)")->capture_default_str();
  sub->add_option("--eval-seconds", opts->eval_seconds, "Measured simulated seconds per evaluation")
      ->capture_default_str();
  sub->add_option("--vision", opts->vision, "Vision neurons to infuse: a list of sva, svd, svaz");
  sub->add_option("--from", opts->from, "Seed genome (JSON): Tier 2, clones + weight mutation only");
  sub->add_option("--tournament-size", opts->tournament_size, "Individuals per tournament")
      ->capture_default_str();
  sub->add_option("--round-size", opts->round_size,
                  "Disjoint tournaments per round (0: population / (2 * tournament size))")
      ->capture_default_str();
  sub->add_option("--save-best", opts->save_best, "Write the final best genome (JSON) to this file");
  sub->add_option("--weight-probability", opts->weight_probability,
                  "Tier 2: probability that weight mutation moves each neural link weight")
      ->capture_default_str();
  sub->add_option("--weight-sigma", opts->weight_sigma, "Tier 2: Gaussian step of a moved weight")
      ->capture_default_str();
  sub->add_option("--infusion-weight-range", opts->infusion_weight_range,
                  "Vision links get weights uniform in +-this")
      ->capture_default_str();
  sub->add_option("--light-relocation", opts->light_relocation_s,
                  "light: move the light to a new bearing every this many seconds (0: never)")
      ->capture_default_str();
  sub->add_flag("--json", opts->json, "Print one JSON object");
  commands.push_back({sub, [opts]() { return run_evolve(*opts); }});
}

}  // namespace mg::cli
