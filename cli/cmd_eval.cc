// `morphogrid eval GENOME.json --task walk|jump|light [--seed N] [--json]
// [--light-* ...]`: evaluates one genome in this process and prints its
// result. The --light-* options are the keys of a topology's `light` table,
// with the same ranges, so a light ground's evaluation can be repeated.
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/io.h"
#include "proto/eval_result.h"
#include "proto/genome/json_codec.h"
#include "proto/task.h"
#include "worker/eval/evaluate.h"

namespace mg::cli {
namespace {

struct EvalOptions {
  std::string genome_path;
  std::string task = "walk";
  std::uint64_t seed = 0;
  double eval_seconds = 10.0;
  bool json = false;
  proto::LightSpec light;  // --light-*: used by the light task only
  std::string light_distance = "log";   // --light-distance
  std::string light_alpha_range = "half";  // --light-alpha-range
};

// The named --light-* readings into `light`; a message naming the option, or "".
std::string read_light_readings(const EvalOptions& o, proto::LightSpec& light) {
  const auto distance = proto::parse_distance_reading(o.light_distance);
  if (!distance) return "--light-distance: must be \"log\" or \"inverse\", got \"" + o.light_distance + "\"";
  const auto alpha = proto::parse_alpha_range(o.light_alpha_range);
  if (!alpha) return "--light-alpha-range: must be \"half\" or \"full\", got \"" + o.light_alpha_range + "\"";
  light.distance = *distance;
  light.alpha_range = *alpha;
  return "";
}

// A --light-* value outside the range a topology's `light` table accepts
// (topology_parse.cc read_light): the message names the option.
std::string light_problem(const proto::LightSpec& l) {
  auto outside = [](const char* option, double v, const char* range) {
    return std::string(option) + ": must lie in " + range + ", got " + std::to_string(v);
  };
  if (!(l.start_distance_m > 0.0 && l.start_distance_m <= 1e4)) {
    return outside("--light-start-distance", l.start_distance_m, "(0, 1e4]");
  }
  if (!(l.height_m >= 0.0 && l.height_m <= 1e3)) return outside("--light-height", l.height_m, "[0, 1e3]");
  if (!(l.sensing_radius_m > 1.0 && l.sensing_radius_m <= 1e5)) {
    return outside("--light-sensing-radius", l.sensing_radius_m, "(1, 1e5]");
  }
  if (!(l.relocation_period_s >= 0.0 && l.relocation_period_s <= 3600.0)) {
    return outside("--light-relocation-period", l.relocation_period_s, "[0, 3600]");
  }
  if (!(l.trials >= 1 && l.trials <= proto::kMaxLightTrials)) {
    return "--light-trials: must lie in 1..64, got " + std::to_string(l.trials);
  }
  return "";
}

nlohmann::json result_json(const proto::EvalResult& r, const EvalOptions& o, proto::TaskKind kind) {
  nlohmann::json j{
      {"task", o.task},
      {"seed", o.seed},
      {"eval_seconds", o.eval_seconds},
      {"fitness", r.fitness},
      {"valid", r.valid},
      {"failure", std::string(proto::failure_name(r.failure))},
      {"detail", r.detail},
      {"steps", r.steps},
      {"settle_steps", r.settle_steps},
      {"bodies", r.bodies},
      {"state_digest", r.state_digest.hex()},
  };
  if (kind == proto::TaskKind::kLight) {
    j["light"] = {{"start_distance", o.light.start_distance_m},
                  {"height", o.light.height_m},
                  {"sensing_radius", o.light.sensing_radius_m},
                  {"angles_beyond_radius", o.light.angles_beyond_radius},
                  {"relocation_period", o.light.relocation_period_s},
                  {"trials", o.light.trials},
                  {"distance", std::string(proto::distance_reading_name(o.light.distance))},
                  {"alpha_range", std::string(proto::alpha_range_name(o.light.alpha_range))},
                  {"beta_signed", o.light.beta_signed}};
  }
  return j;
}

int run_eval(const EvalOptions& given) {
  EvalOptions o = given;
  if (const std::string problem = read_light_readings(given, o.light); !problem.empty()) {
    print_error("eval", problem);
    return kExitBadInput;
  }
  const auto kind = proto::parse_task(o.task);
  if (!kind) {
    print_error("eval", "--task: unknown task \"" + o.task + "\" (walk, jump or light)");
    return kExitBadInput;
  }
  if (!(o.eval_seconds > 0.0 && o.eval_seconds <= 3600.0)) {
    print_error("eval", "--eval-seconds: must be in (0, 3600], got " + std::to_string(o.eval_seconds));
    return kExitBadInput;
  }
  if (const std::string problem = light_problem(o.light); !problem.empty()) {
    print_error("eval", problem);
    return kExitBadInput;
  }
  auto text = read_text_file(o.genome_path);
  if (!text.ok()) {
    print_error("eval", text.status().message());
    return kExitBadInput;
  }
  auto genome = proto::parse_genome_json(*text);
  if (!genome.ok()) {
    print_error("eval", o.genome_path + ": " + genome.status().message());
    return kExitBadInput;
  }

  proto::TaskSpec task;
  task.kind = *kind;
  task.eval_seconds = o.eval_seconds;
  task.light = o.light;
  const proto::EvalResult r = worker::evaluate(*genome, task, proto::PhysicsSettings{}, o.seed);

  if (o.json) {
    std::cout << result_json(r, o, *kind).dump() << "\n";
  } else {
    std::cout << "task " << o.task << ", seed " << o.seed << ": ";
    if (r.valid) {
      std::cout << "fitness " << r.fitness;
    } else {
      std::cout << "invalid (" << proto::failure_name(r.failure) << ": " << r.detail << ")";
    }
    std::cout << ", " << r.bodies << " bodies, " << r.steps << " steps (" << r.settle_steps
              << " settling), state " << r.state_digest.hex() << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_eval_command(CLI::App& app, CommandList& commands) {
  auto opts = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand("eval", "Evaluate one genome (JSON) on a task");
  sub->add_option("genome", opts->genome_path, "Genome JSON file ('-' for standard input)")->required();
  sub->add_option("--task", opts->task, "walk, jump or light")->capture_default_str();
  sub->add_option("--seed", opts->seed, "Environment seed (light bearing)")->capture_default_str();
  sub->add_option("--eval-seconds", opts->eval_seconds, "Measured simulated seconds after settling")
      ->capture_default_str();
  sub->add_flag("--json", opts->json, "Print one JSON object");
  // The keys of a topology's `light` table (docs/topology.md), light task only.
  sub->add_option("--light-start-distance", opts->light.start_distance_m,
                  "Light: horizontal distance from the settled root at measurement start [m]")
      ->capture_default_str();
  sub->add_option("--light-height", opts->light.height_m, "Light: height above the ground [m]")
      ->capture_default_str();
  sub->add_option("--light-sensing-radius", opts->light.sensing_radius_m,
                  "Light: sensing radius r of the vision inputs [m], > 1")
      ->capture_default_str();
  sub->add_option("--light-angles-beyond-radius", opts->light.angles_beyond_radius,
                  "Light: whether sva/svd report the direction beyond r (true/false)")
      ->capture_default_str();
  sub->add_option("--light-relocation-period", opts->light.relocation_period_s,
                  "Light: move the light to a new bearing every this many seconds (0: never)")
      ->capture_default_str();
  sub->add_option("--light-trials", opts->light.trials,
                  "Light: trials per evaluation at evenly spaced bearings, 1..64 (fitness: their mean)")
      ->capture_default_str();
  sub->add_option("--light-distance", opts->light_distance,
                  "Light: svd reading, log (grows with distance) or inverse (grows as the light nears)")
      ->capture_default_str();
  sub->add_option("--light-alpha-range", opts->light_alpha_range, "Light: alpha in [0, 1] (half) or [0, 2] (full)")
      ->capture_default_str();
  sub->add_option("--light-beta-signed", opts->light.beta_signed,
                  "Light: whether svaz carries the sign of the body's up axis (true/false)")
      ->capture_default_str();
  commands.push_back({sub, [opts]() { return run_eval(*opts); }});
}

}  // namespace mg::cli
