#include "coordinator/transport/status_board.h"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <tuple>

namespace mg::coordinator {
namespace {

constexpr double kMinRateWindowS = 0.5;
constexpr std::int64_t kNsPerS = 1000000000;
constexpr std::int64_t kNsPerMs = 1000000;

// Nanoseconds since the epoch -> "2026-12-13T11:19:24.806Z".
std::string iso_utc(std::int64_t ns) {
  const std::time_t secs = static_cast<std::time_t>(ns / kNsPerS);
  const int ms = static_cast<int>((ns % kNsPerS) / kNsPerMs);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

std::string ground_name(const std::string& label) { return label.substr(0, label.find('#')); }

int replica_of(const std::string& label) {
  const std::size_t at = label.find('#');
  if (at == std::string::npos) return 0;
  int r = 0;
  for (std::size_t i = at + 1; i < label.size(); ++i) {
    if (label[i] < '0' || label[i] > '9' || r > 100000000) return 0;
    r = r * 10 + (label[i] - '0');
  }
  return r;
}

// A promotion heard: its pool's members, the experiment's promotions, and
// the promotion pool of the ground it came from.
void add_promotion(ExperimentStatus& e, const std::string& pool_name, const std::string& ground,
                          const std::vector<std::pair<std::int64_t, double>>& creatures) {
  PoolStatus* pool = nullptr;
  for (PoolStatus& existing : e.pools) {
    if (existing.name == pool_name) pool = &existing;
  }
  if (pool == nullptr) {
    e.pools.push_back(PoolStatus{pool_name, {}});
    pool = &e.pools.back();
  }
  for (std::size_t rank = 0; rank < creatures.size(); ++rank) {
    const auto& [id, fitness] = creatures[rank];
    pool->members.push_back({id, ground, static_cast<int>(rank), fitness});
    PromotionStatus ps;
    ps.individual = id;
    ps.from_ground = ground;
    ps.pool = pool_name;
    ps.rank = static_cast<int>(rank);
    ps.fitness = fitness;
    e.promotions.push_back(std::move(ps));
  }
  for (GroundStatusRow& g : e.grounds) {
    if (g.label == ground) g.promotion_pool = pool_name;
  }
}

}  // namespace

void StatusBoard::ground(proto::GroundStatus g) {
  auto key = std::make_pair(g.experiment, g.ground);
  if (grounds_.find(key) == grounds_.end() && grounds_.size() >= kMaxStatusGrounds) {
    ++dropped_;
    return;
  }
  if (!g.experiment_name.empty()) experiment_names_[g.experiment] = g.experiment_name;
  grounds_[std::move(key)] = std::move(g);
}

void StatusBoard::promotion(proto::PromotionEvent event) {
  PromotionHeard heard;
  heard.experiment = event.experiment;
  heard.pool = std::move(event.pool);
  heard.ground = std::move(event.ground);
  for (const proto::PromotedCreature& c : event.creatures) {
    heard.creatures.emplace_back(static_cast<std::int64_t>(c.id), c.fitness);
  }
  // The same ground's promotion heard again replaces the earlier one.
  for (auto it = promotions_.begin(); it != promotions_.end(); ++it) {
    if (it->experiment == heard.experiment && it->pool == heard.pool && it->ground == heard.ground) {
      promotions_.erase(it);
      break;
    }
  }
  if (promotions_.size() >= kMaxStatusPromotions) {
    promotions_.pop_front();
    ++dropped_;
  }
  promotions_.push_back(std::move(heard));
}

void StatusBoard::coordinator(proto::CoordinatorStatus status) {
  if (coordinators_.find(status.session) == coordinators_.end() && coordinators_.size() >= kMaxStatusWorkers) {
    ++dropped_;
    return;
  }
  coordinators_[status.session] = std::move(status);
}

void StatusBoard::coordinator_gone(std::uint64_t session) { coordinators_.erase(session); }

void StatusBoard::worker(proto::WorkerStatus status, std::uint64_t instance, std::int64_t source_ns,
                         std::int64_t now_ns) {
  const std::string id = status.worker_id;
  auto it = workers_.find(id);
  if (it == workers_.end()) {
    if (workers_.size() >= kMaxStatusWorkers) {
      // Make room by forgetting the dead worker heard of least recently.
      auto oldest = workers_.end();
      for (auto w = workers_.begin(); w != workers_.end(); ++w) {
        if (!w->second.alive && (oldest == workers_.end() || w->second.order < oldest->second.order)) oldest = w;
      }
      ++dropped_;
      if (oldest == workers_.end()) return;
      workers_.erase(oldest);
    }
    WorkerSeen seen;
    seen.first_heard = now_ns;
    seen.first_creatures = status.creatures_done;
    it = workers_.emplace(id, std::move(seen)).first;
  }
  worker_instances_[instance] = id;
  it->second.latest = std::move(status);
  it->second.alive = true;
  it->second.last_sample = source_ns;
  it->second.order = ++heard_;
}

void StatusBoard::worker_gone(std::uint64_t instance) {
  auto inst = worker_instances_.find(instance);
  if (inst == worker_instances_.end()) return;
  if (auto it = workers_.find(inst->second); it != workers_.end()) it->second.alive = false;
  worker_instances_.erase(inst);
}

void StatusBoard::add_experiments(StatusReport& report) const {
  std::map<std::int64_t, ExperimentStatus> experiments;
  auto experiment = [&](std::int64_t id) -> ExperimentStatus& {
    ExperimentStatus& e = experiments[id];
    e.id = id;
    if (auto it = experiment_names_.find(id); it != experiment_names_.end()) e.name = it->second;
    return e;
  };
  for (const auto& [key, g] : grounds_) {
    ExperimentStatus& e = experiment(key.first);
    GroundStatusRow r;
    r.name = ground_name(g.ground);
    r.label = g.ground;
    r.replica = replica_of(g.ground);
    r.state = std::string(proto::ground_state_name(g.state));
    r.message = g.message;
    r.tournaments_done = g.tournaments;
    r.tournaments_total = g.tournaments_total;
    if (g.valid > 0) {
      r.best = g.best;
      r.mean = g.mean;
    }
    e.grounds.push_back(std::move(r));
  }
  for (const PromotionHeard& p : promotions_) add_promotion(experiment(p.experiment), p.pool, p.ground, p.creatures);
  for (auto& [id, e] : experiments) {
    bool running = false;
    bool failed = false;
    for (const GroundStatusRow& g : e.grounds) {
      running = running || g.state == "waiting" || g.state == "running";
      failed = failed || g.state == "failed";
    }
    e.status = running ? "running" : failed ? "failed" : "finished";
    report.experiments.push_back(std::move(e));
  }
}

void StatusBoard::add_workers(StatusReport& report, std::int64_t now_ns) const {
  for (const auto& [id, w] : workers_) {
    WorkerStatusRow r;
    r.name = w.latest.name;
    r.id = id;
    r.alive = w.alive;
    r.busy = !w.latest.in_hand.empty();
    r.evaluations = static_cast<std::int64_t>(w.latest.creatures_done);
    const double window = static_cast<double>(now_ns - w.first_heard) / static_cast<double>(kNsPerS);
    if (window >= kMinRateWindowS && w.latest.creatures_done >= w.first_creatures) {
      r.evaluations_per_s = static_cast<double>(w.latest.creatures_done - w.first_creatures) / window;
    }
    r.last_seen = iso_utc(w.last_sample);
    report.workers.push_back(std::move(r));
  }
  std::stable_sort(report.workers.begin(), report.workers.end(),
                   [](const WorkerStatusRow& a, const WorkerStatusRow& b) { return a.name < b.name; });
}

void StatusBoard::add_coordinators(StatusReport& report) const {
  for (const auto& [session, c] : coordinators_) {
    CoordinatorStatusRow row;
    row.host = c.host;
    row.pid = c.pid;
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(session));
    row.session = hex;
    row.version = c.version;
    row.secured = c.secured;
    row.participants_refused = c.participants_refused;
    row.workers_seen = c.workers_seen;
    row.workers_lost = c.workers_lost;
    row.batches_completed = c.batches_completed;
    row.batches_reissued = c.batches_reissued;
    row.results_ignored = c.results_foreign + c.results_duplicate + c.results_late + c.results_malformed;
    row.transport_problems = c.transport_problems;
    row.evaluations = c.evaluations;
    row.rejected = c.rejected;
    report.coordinators.push_back(std::move(row));
  }
  std::sort(report.coordinators.begin(), report.coordinators.end(),
            [](const CoordinatorStatusRow& a, const CoordinatorStatusRow& b) {
              return std::tie(a.host, a.pid) < std::tie(b.host, b.pid);
            });
}

StatusReport StatusBoard::report(std::int64_t now_ns) const {
  StatusReport report;
  report.source = "cluster";
  add_experiments(report);
  add_workers(report, now_ns);
  add_coordinators(report);
  return report;
}

}  // namespace mg::coordinator
