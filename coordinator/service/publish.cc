#include "coordinator/service/publish.h"

#include "proto/genome/binary_codec.h"

namespace mg::coordinator {

proto::GroundStatus ground_status_of(const RunnerEvent& ev) {
  using Kind = RunnerEvent::Kind;
  proto::GroundStatus g;
  g.experiment = ev.experiment;
  g.ground = ev.ground;
  g.experiment_name = ev.experiment_name;
  g.state = ev.kind == Kind::kGroundFinished ? proto::GroundState::kFinished
            : ev.kind == Kind::kGroundFailed ? proto::GroundState::kFailed
                                             : proto::GroundState::kRunning;
  g.tournaments = ev.tournaments;
  g.tournaments_total = ev.total_tournaments;
  g.evaluated = ev.stats.evaluated;
  g.valid = ev.stats.valid;
  g.best = ev.stats.best;
  g.mean = ev.stats.mean;
  g.message = ev.message;
  return g;
}

Result<std::vector<proto::PromotionEvent>> promotion_events(const Store& store,
                                                            std::int64_t experiment,
                                                            std::string_view ground_label) {
  auto grounds = store.grounds(experiment);
  MG_RETURN_IF_ERROR(grounds);
  const GroundRow* ground = nullptr;
  for (const GroundRow& g : *grounds) {
    if (g.label == ground_label) ground = &g;
  }
  if (ground == nullptr) {
    return Status::not_found("experiment " + std::to_string(experiment) + " has no ground \"" +
                             std::string(ground_label) + "\"");
  }
  auto pools = store.pools(experiment);
  MG_RETURN_IF_ERROR(pools);
  auto promotions = store.promotions(experiment);  // by pool_index, ground, rank
  MG_RETURN_IF_ERROR(promotions);
  std::vector<proto::PromotionEvent> out;
  for (const PoolRow& pool : *pools) {
    proto::PromotionEvent e;
    e.experiment = experiment;
    e.pool = pool.name;
    e.ground = ground->label;
    for (const PromotionRow& p : *promotions) {
      if (p.pool_id != pool.id || p.ground_id != ground->id) continue;
      auto genome = store.genome(p.ground_id, p.individual);
      MG_RETURN_IF_ERROR(genome);
      e.creatures.push_back({static_cast<std::uint64_t>(p.individual_id), p.fitness, proto::encode_genome(*genome)});
    }
    if (!e.creatures.empty()) out.push_back(std::move(e));
  }
  return out;
}

Status publish_runner_event(CoordinatorTransport& transport, const Store& store,
                            const RunnerEvent& ev) {
  using Kind = RunnerEvent::Kind;
  if (ev.kind == Kind::kExperimentFinished) return Status::ok();
  Status first = transport.publish_ground_status(ground_status_of(ev));
  if (ev.kind != Kind::kGroundFinished) return first;
  auto events = promotion_events(store, ev.experiment, ev.ground);
  if (!events.ok()) return first.is_ok() ? events.status() : first;
  for (const proto::PromotionEvent& e : *events) {
    const Status s = transport.publish_promotion(e);
    if (first.is_ok()) first = s;
  }
  return first;
}

}  // namespace mg::coordinator
