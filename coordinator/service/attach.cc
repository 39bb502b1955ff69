#include "coordinator/service/attach.h"

#include <algorithm>

namespace mg::coordinator {

Result<std::vector<Topology>> load_topologies(const std::vector<std::string>& paths) {
  std::vector<Topology> out;
  for (const std::string& path : paths) {
    auto t = load_topology_file(path);
    MG_RETURN_IF_ERROR(t);
    out.push_back(std::move(t).value());
  }
  return out;
}

Result<std::vector<std::int64_t>> attach_experiments(
    Store& store, Runner& runner, const std::vector<Topology>& topologies, AttachScope scope,
    const std::function<void(const AttachedExperiment&)>& on_attached) {
  auto existing = store.experiments();
  MG_RETURN_IF_ERROR(existing);
  std::vector<std::int64_t> ids;
  auto attached = [&](std::int64_t id, const std::string& name, Attached how, bool from_topology) {
    ids.push_back(id);
    if (on_attached) on_attached(AttachedExperiment{id, name, how, from_topology});
  };
  for (const Topology& t : topologies) {
    if (const ExperimentRow* stored = find_stored_experiment(*existing, t.name, t.text)) {
      MG_RETURN_IF_ERROR(runner.attach(stored->id));
      attached(stored->id, t.name, stored->status == ExperimentStage::kRunning ? Attached::kResumed : Attached::kEnded,
               true);
    } else {
      auto id = runner.submit(t);
      MG_RETURN_IF_ERROR(id);
      attached(*id, t.name, Attached::kSubmitted, true);
    }
  }
  if (scope == AttachScope::kTopologies) return ids;
  for (const ExperimentRow& e : *existing) {
    if (e.status != ExperimentStage::kRunning) continue;
    if (std::find(ids.begin(), ids.end(), e.id) != ids.end()) continue;
    MG_RETURN_IF_ERROR(runner.attach(e.id));
    attached(e.id, e.name, Attached::kResumed, false);
  }
  return ids;
}

}  // namespace mg::coordinator
