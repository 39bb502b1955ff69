#include "coordinator/service/live_workers.h"

#include <set>

#include "coordinator/status/status.h"

namespace mg::coordinator {

void LiveWorkers::update(const Scheduler& scheduler, std::chrono::steady_clock::time_point now) {
  const std::vector<WorkerView> views = scheduler.workers();
  std::lock_guard<std::mutex> lock(mutex_);
  std::set<std::string> seen;
  std::map<std::string, int> names;
  for (const WorkerView& v : views) ++names[v.name.empty() ? v.worker_id : v.name];
  for (const WorkerView& v : views) {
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

void LiveRejections::update(std::vector<proto::RejectionCount> counts) {
  std::lock_guard<std::mutex> lock(mutex_);
  counts_ = std::move(counts);
}

nlohmann::json LiveRejections::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rejections_json(counts_);
}

std::function<nlohmann::json()> LiveRejections::getter() const {
  return [this] { return snapshot(); };
}

}  // namespace mg::coordinator
