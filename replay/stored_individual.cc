#include "replay/stored_individual.h"

#include "coordinator/topology/topology.h"

namespace mg::replay {

Result<StoredIndividual> load_stored_individual(const coordinator::Store& store, std::int64_t individual_id) {
  auto ref = store.individual_by_id(individual_id);
  MG_RETURN_IF_ERROR(ref);
  StoredIndividual out;
  out.ref = *ref;

  auto experiments = store.experiments();
  MG_RETURN_IF_ERROR(experiments);
  bool found = false;
  for (const coordinator::ExperimentRow& e : *experiments) {
    auto grounds = store.grounds(e.id);
    MG_RETURN_IF_ERROR(grounds);
    for (const coordinator::GroundRow& g : *grounds) {
      if (g.id != out.ref.ground_id) continue;
      out.experiment = e;
      out.ground = g;
      found = true;
    }
    if (found) break;
  }
  if (!found) {
    return Status::corruption(store.path() + ": individuals row " + std::to_string(individual_id) +
                              " refers to ground " + std::to_string(out.ref.ground_id) +
                              ", which no experiment holds");
  }

  const std::string where = store.path() + ": experiments row " + std::to_string(out.experiment.id);
  auto topology = coordinator::parse_topology(out.experiment.topology, out.experiment.topology_file);
  if (!topology.ok()) {
    return Status::corruption(where + ": stored topology does not parse: " + topology.status().message());
  }
  bool have_instance = false;
  for (const coordinator::GroundInstance& inst : coordinator::expand_instances(*topology)) {
    if (inst.ground == out.ground.ground_index && inst.replica == out.ground.replica) {
      out.spec = coordinator::instance_spec(*topology, inst);
      have_instance = true;
      break;
    }
  }
  if (!have_instance) {
    return Status::corruption(where + ": stored topology has no ground " +
                              std::to_string(out.ground.ground_index) + " replica " +
                              std::to_string(out.ground.replica) + " (grounds row " +
                              std::to_string(out.ground.id) + ")");
  }

  auto genome = store.genome(out.ref.ground_id, out.ref.number);
  MG_RETURN_IF_ERROR(genome);
  out.genome = std::move(*genome);
  auto evaluations = store.evaluations_of(out.ref.ground_id, out.ref.number);
  MG_RETURN_IF_ERROR(evaluations);
  out.evaluations = std::move(*evaluations);
  return out;
}

std::optional<coordinator::EvaluationRow> default_replay_evaluation(const StoredIndividual& individual) {
  const coordinator::EvaluationRow* best = nullptr;
  for (const coordinator::EvaluationRow& e : individual.evaluations) {
    if (e.valid && (best == nullptr || e.fitness > best->fitness)) best = &e;
  }
  if (best != nullptr) return *best;
  if (!individual.evaluations.empty()) return individual.evaluations.front();
  return std::nullopt;
}

std::optional<coordinator::EvaluationRow> evaluation_with_seed(const StoredIndividual& individual,
                                                               std::uint64_t seed) {
  for (const coordinator::EvaluationRow& e : individual.evaluations) {
    if (e.env_seed == seed) return e;
  }
  return std::nullopt;
}

}  // namespace mg::replay
