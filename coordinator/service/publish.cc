#include "cli/run_publish.h"

#include <set>

#include "proto/genome/binary_codec.h"

namespace mg::cli {

proto::GroundStatus ground_status_of(const coordinator::RunnerEvent& ev) {
  using Kind = coordinator::RunnerEvent::Kind;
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

Result<std::vector<proto::PromotionEvent>> promotion_events(const coordinator::Store& store,
                                                            std::int64_t experiment,
                                                            std::string_view ground_label) {
  auto grounds = store.grounds(experiment);
  MG_RETURN_IF_ERROR(grounds);
  const coordinator::GroundRow* ground = nullptr;
  for (const coordinator::GroundRow& g : *grounds) {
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
  for (const coordinator::PoolRow& pool : *pools) {
    proto::PromotionEvent e;
    e.experiment = experiment;
    e.pool = pool.name;
    e.ground = ground->label;
    for (const coordinator::PromotionRow& p : *promotions) {
      if (p.pool_id != pool.id || p.ground_id != ground->id) continue;
      auto genome = store.genome(p.ground_id, p.individual);
      MG_RETURN_IF_ERROR(genome);
      e.creatures.push_back({static_cast<std::uint64_t>(p.individual_id), p.fitness, proto::encode_genome(*genome)});
    }
    if (!e.creatures.empty()) out.push_back(std::move(e));
  }
  return out;
}

Status publish_runner_event(coordinator::CoordinatorTransport& transport, const coordinator::Store& store,
                            const coordinator::RunnerEvent& ev) {
  using Kind = coordinator::RunnerEvent::Kind;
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

void LiveWorkers::update(const coordinator::Scheduler& scheduler, std::chrono::steady_clock::time_point now) {
  const std::vector<coordinator::WorkerView> views = scheduler.workers();
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string> seen;
  std::map<std::string, int> names;
  for (const coordinator::WorkerView& v : views) ++names[v.name.empty() ? v.worker_id : v.name];
  for (const coordinator::WorkerView& v : views) {
    const std::string base = v.name.empty() ? v.worker_id : v.name;
    const std::string key = names[base] > 1 ? v.worker_id : base;
    seen.insert(key);
    Entry& e = workers_[key];
    e.alive = true;
    e.busy = v.load > 0;
    if (!e.samples.empty() && v.creatures_done < e.samples.back().evaluations) {
      e.samples.clear();  // a new process under the same name
      e.per_s = 0.0;
    }
    e.evaluations = v.creatures_done;
    e.samples.push_back({now, v.creatures_done});
    // Keep the newest sample at least kRateWindow old, and those after it.
    while (e.samples.size() > 2 && now - e.samples[1].at >= kRateWindow) e.samples.erase(e.samples.begin());
    const Sample& oldest = e.samples.front();
    const double span = std::chrono::duration<double>(now - oldest.at).count();
    if (now - oldest.at >= kRateWindow && v.creatures_done >= oldest.evaluations && span > 0.0) {
      e.per_s = static_cast<double>(v.creatures_done - oldest.evaluations) / span;
    }
  }
  for (auto& [name, e] : workers_) {
    if (seen.count(name) != 0) continue;
    e.alive = false;
    e.busy = false;
    e.per_s = 0.0;
    e.samples.clear();
  }
}

nlohmann::json LiveWorkers::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [name, e] : workers_) {
    out.push_back({{"name", name},
                   {"alive", e.alive},
                   {"busy", e.busy},
                   {"evaluations", e.evaluations},
                   {"evaluations_per_s", e.per_s}});
  }
  return out;
}

std::function<nlohmann::json()> LiveWorkers::getter() const {
  return [this] { return snapshot(); };
}

}  // namespace mg::cli
