// `morphogrid eval GENOME.json --task walk|jump|light [--seed N] [--json]`:
// evaluates one genome in this process and prints its result.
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
};

nlohmann::json result_json(const proto::EvalResult& r, const EvalOptions& o) {
  return nlohmann::json{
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
}

int run_eval(const EvalOptions& o) {
  const auto kind = proto::parse_task(o.task);
  if (!kind) {
    print_error("eval", "--task: unknown task \"" + o.task + "\" (walk, jump or light)");
    return kExitBadInput;
  }
  if (!(o.eval_seconds > 0.0 && o.eval_seconds <= 3600.0)) {
    print_error("eval", "--eval-seconds: must be in (0, 3600], got " + std::to_string(o.eval_seconds));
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
  const proto::EvalResult r = worker::evaluate(*genome, task, proto::PhysicsSettings{}, o.seed);

  if (o.json) {
    std::cout << result_json(r, o).dump() << "\n";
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
  commands.push_back({sub, [opts]() { return run_eval(*opts); }});
}

}  // namespace mg::cli
