#include "coordinator/scheduler/run_spec.h"

#include <algorithm>

#include "proto/assert.h"

namespace mg::coordinator {

Result<std::vector<proto::TaskKind>> parse_task_list(std::string_view text) {
  std::vector<proto::TaskKind> tasks;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view name = text.substr(start, comma - start);
    const auto kind = proto::parse_task(name);
    if (!kind) {
      return Status::invalid_argument("tasks[" + std::to_string(tasks.size()) + "]: unknown task \"" +
                                      std::string(name) + "\" (walk, jump or light)");
    }
    tasks.push_back(*kind);
    start = comma + 1;
  }
  return tasks;
}

GroundSpec ground_spec(const RunSpec& spec, std::size_t index) {
  MG_ASSERT(index < spec.tasks.size(), "ground_spec: index out of range");
  GroundSpec g;
  g.experiment_seed = spec.seed;
  g.ground = index;
  g.population = spec.population;
  g.tournaments = spec.tournaments;
  g.round_size = spec.round_size;
  g.task.kind = spec.tasks[index];
  g.task.eval_seconds = spec.eval_seconds;
  return g;
}

Result<std::vector<GroundRun>> make_grounds(const RunSpec& spec) {
  if (spec.tasks.empty()) return Status::invalid_argument("tasks: no ground to run");
  std::vector<GroundRun> runs;
  for (std::size_t i = 0; i < spec.tasks.size(); ++i) {
    const std::string name = "g" + std::to_string(i) + "-" + std::string(proto::task_name(spec.tasks[i]));
    auto ground = Ground::create(ground_spec(spec, i));
    if (!ground.ok()) return ground.status().with_context("ground " + name);
    runs.push_back({name, std::move(ground).value(), proto::GroundState::kRunning, ""});
  }
  return runs;
}

}  // namespace mg::coordinator
