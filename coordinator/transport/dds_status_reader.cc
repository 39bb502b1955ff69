#include "coordinator/transport/dds_status_reader.h"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <map>
#include <string>
#include <tuple>
#include <utility>

#include "proto/idl/dds_handle.h"
#include "proto/idl/dds_security.h"
#include "proto/idl/wire.h"

namespace mg::coordinator {

namespace dds = proto::dds;

namespace {

constexpr double kMinRateWindowS = 0.5;

// Nanoseconds since the epoch -> "2026-12-13T11:19:24.806Z".
std::string iso_utc(dds_time_t ns) {
  const std::time_t secs = static_cast<std::time_t>(ns / DDS_NSECS_IN_SEC);
  const int ms = static_cast<int>((ns % DDS_NSECS_IN_SEC) / DDS_NSECS_IN_MSEC);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

struct WorkerSeen {
  proto::WorkerStatus latest;
  bool alive = true;
  dds_time_t first_heard = 0;           // this reader's clock
  std::uint64_t first_creatures = 0;    // creatures_done then
  dds_time_t last_sample = 0;           // source timestamp of the latest sample
  std::uint64_t order = 0;              // when last heard (for dropping the oldest dead)
};

struct PromotionHeard {
  std::int64_t experiment = 0;
  std::string pool;
  std::string ground;
  std::vector<std::pair<std::int64_t, double>> creatures;  // user-facing id, fitness; best first
};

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
void add_promotion(ExperimentStatus& e, const PromotionHeard& p) {
  PoolStatus* pool = nullptr;
  for (PoolStatus& existing : e.pools) {
    if (existing.name == p.pool) pool = &existing;
  }
  if (pool == nullptr) {
    e.pools.push_back(PoolStatus{p.pool, {}});
    pool = &e.pools.back();
  }
  for (std::size_t rank = 0; rank < p.creatures.size(); ++rank) {
    const auto& [id, fitness] = p.creatures[rank];
    pool->members.push_back({id, p.ground, static_cast<int>(rank), fitness});
    PromotionStatus ps;
    ps.individual = id;
    ps.from_ground = p.ground;
    ps.pool = p.pool;
    ps.rank = static_cast<int>(rank);
    ps.fitness = fitness;
    e.promotions.push_back(std::move(ps));
  }
  for (GroundStatusRow& g : e.grounds) {
    if (g.label == p.ground) g.promotion_pool = p.pool;
  }
}

}  // namespace

struct DdsStatusReader::Impl {
  dds::EventFd notify;
  dds::Entity participant;
  dds_entity_t ground_reader = 0;
  dds_entity_t promotion_reader = 0;
  dds_entity_t worker_reader = 0;
  dds_entity_t coordinator_reader = 0;
  std::map<std::uint64_t, proto::CoordinatorStatus> coordinators;  // by session

  std::map<std::pair<std::int64_t, std::string>, proto::GroundStatus> grounds;  // (experiment, label)
  std::map<std::int64_t, std::string> experiment_names;
  std::deque<PromotionHeard> promotions;  // arrival order
  std::map<std::string, WorkerSeen> workers;  // by worker id
  std::map<dds_instance_handle_t, std::string> worker_instances;
  std::uint64_t heard = 0;
  std::uint64_t rejected = 0;
  std::uint64_t dropped = 0;

  Status start(std::uint32_t domain, const std::string& security);
  Status take();
  void worker_sample(const mg_idl_WorkerStatus& sample, const dds_sample_info_t& info);
  void promotion(proto::PromotionEvent event);
};

Status DdsStatusReader::Impl::start(std::uint32_t domain, const std::string& security) {
  if (!notify.ok()) return Status::internal("eventfd: cannot create");
  auto p = dds::create_participant(domain, security);
  if (!p.ok()) return p.status();
  participant = std::move(p).value();
  const dds_entity_t pp = participant.get();

  dds::Listener listener(&notify);
  dds_lset_data_available(listener.get(), dds::EventFd::on_data_available);
  dds::Qos qos;
  dds::set_status_qos(qos);
  struct ReaderSpec {
    dds_entity_t* out;
    const dds_topic_descriptor_t* desc;
    const char* name;
  };
  for (const ReaderSpec& r : {ReaderSpec{&ground_reader, &mg_idl_GroundStatus_desc, proto::kGroundStatusTopic},
                              ReaderSpec{&promotion_reader, &mg_idl_PromotionEvent_desc, proto::kPromotionTopic},
                              ReaderSpec{&worker_reader, &mg_idl_WorkerStatus_desc, proto::kWorkerStatusTopic},
                              ReaderSpec{&coordinator_reader, &mg_idl_CoordinatorStatus_desc,
                                         proto::kCoordinatorStatusTopic}}) {
    const dds_entity_t topic = dds_create_topic(pp, r.desc, r.name, nullptr, nullptr);
    MG_RETURN_IF_ERROR(dds::check(topic, std::string("dds_create_topic ") + r.name));
    *r.out = dds_create_reader(pp, topic, qos.get(), listener.get());
    MG_RETURN_IF_ERROR(dds::check(*r.out, std::string("dds_create_reader ") + r.name));
  }
  return Status::ok();
}

void DdsStatusReader::Impl::worker_sample(const mg_idl_WorkerStatus& sample, const dds_sample_info_t& info) {
  if (info.valid_data && info.instance_state == DDS_IST_ALIVE) {
    auto status = proto::wire::from_wire(sample);
    if (!status.ok()) {
      ++rejected;
      return;
    }
    const std::string id = status->worker_id;
    auto it = workers.find(id);
    if (it == workers.end()) {
      if (workers.size() >= kMaxStatusWorkers) {
        // Make room by forgetting the dead worker heard of least recently.
        auto oldest = workers.end();
        for (auto w = workers.begin(); w != workers.end(); ++w) {
          if (!w->second.alive && (oldest == workers.end() || w->second.order < oldest->second.order)) oldest = w;
        }
        if (oldest == workers.end()) {
          ++dropped;
          return;
        }
        ++dropped;
        workers.erase(oldest);
      }
      WorkerSeen seen;
      seen.first_heard = dds_time();
      seen.first_creatures = status->creatures_done;
      it = workers.emplace(id, std::move(seen)).first;
    }
    worker_instances[info.instance_handle] = id;
    it->second.latest = std::move(status).value();
    it->second.alive = true;
    it->second.last_sample = info.source_timestamp;
    it->second.order = ++heard;
    return;
  }
  if (info.instance_state == DDS_IST_ALIVE) return;
  // Disposed (a clean exit) or without writers (its lease expired).
  auto inst = worker_instances.find(info.instance_handle);
  if (inst == worker_instances.end()) return;
  if (auto it = workers.find(inst->second); it != workers.end()) it->second.alive = false;
  worker_instances.erase(inst);
}

void DdsStatusReader::Impl::promotion(proto::PromotionEvent event) {
  PromotionHeard heard_event;
  heard_event.experiment = event.experiment;
  heard_event.pool = std::move(event.pool);
  heard_event.ground = std::move(event.ground);
  for (const proto::PromotedCreature& c : event.creatures) {
    heard_event.creatures.emplace_back(static_cast<std::int64_t>(c.id), c.fitness);
  }
  // The same ground's promotion heard again replaces the earlier one.
  for (auto it = promotions.begin(); it != promotions.end(); ++it) {
    if (it->experiment == heard_event.experiment && it->pool == heard_event.pool &&
        it->ground == heard_event.ground) {
      promotions.erase(it);
      break;
    }
  }
  if (promotions.size() >= kMaxStatusPromotions) {
    promotions.pop_front();
    ++dropped;
  }
  promotions.push_back(std::move(heard_event));
}

Status DdsStatusReader::Impl::take() {
  notify.drain();
  MG_RETURN_IF_ERROR(dds::take_all<mg_idl_CoordinatorStatus>(
      coordinator_reader, "dds_take mg_coordinator_status",
      [&](const mg_idl_CoordinatorStatus& s, const dds_sample_info_t& info) {
        if (info.instance_state != DDS_IST_ALIVE) {
          coordinators.erase(s.session);  // the key field is set in invalid samples too
          return;
        }
        if (!info.valid_data) return;
        auto c = proto::wire::from_wire(s);
        if (!c.ok()) {
          ++rejected;
          return;
        }
        if (coordinators.find(c->session) == coordinators.end() && coordinators.size() >= kMaxStatusWorkers) {
          ++dropped;
          return;
        }
        coordinators[c->session] = std::move(c).value();
      }));
  MG_RETURN_IF_ERROR(dds::take_all<mg_idl_GroundStatus>(
      ground_reader, "dds_take mg_ground_status", [&](const mg_idl_GroundStatus& s, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        auto g = proto::wire::from_wire(s);
        if (!g.ok()) {
          ++rejected;
          return;
        }
        auto key = std::make_pair(g->experiment, g->ground);
        if (grounds.find(key) == grounds.end() && grounds.size() >= kMaxStatusGrounds) {
          ++dropped;
          return;
        }
        if (!g->experiment_name.empty()) experiment_names[g->experiment] = g->experiment_name;
        grounds[std::move(key)] = std::move(g).value();
      }));
  MG_RETURN_IF_ERROR(dds::take_all<mg_idl_PromotionEvent>(
      promotion_reader, "dds_take mg_promotion", [&](const mg_idl_PromotionEvent& s, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        auto e = proto::wire::from_wire(s);
        if (!e.ok()) {
          ++rejected;
          return;
        }
        promotion(std::move(e).value());
      }));
  return dds::take_all<mg_idl_WorkerStatus>(
      worker_reader, "dds_take mg_worker_status",
      [&](const mg_idl_WorkerStatus& s, const dds_sample_info_t& info) { worker_sample(s, info); });
}

DdsStatusReader::DdsStatusReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsStatusReader::~DdsStatusReader() = default;

Result<std::unique_ptr<DdsStatusReader>> DdsStatusReader::create(std::uint32_t domain,
                                                                 const std::string& security) {
  auto impl = std::make_unique<Impl>();
  MG_RETURN_IF_ERROR(impl->start(domain, security));
  return std::unique_ptr<DdsStatusReader>(new DdsStatusReader(std::move(impl)));
}

Status DdsStatusReader::update(std::chrono::milliseconds max_wait, bool until_data) {
  const auto deadline = std::chrono::steady_clock::now() + max_wait;
  MG_RETURN_IF_ERROR(impl_->take());
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return Status::ok();
    pollfd fd{impl_->notify.fd(), POLLIN, 0};
    const int n = ::poll(&fd, 1, static_cast<int>(left.count()));
    if (n < 0 && errno != EINTR) return Status::internal("poll: " + std::string(std::strerror(errno)));
    if (n > 0) {
      MG_RETURN_IF_ERROR(impl_->take());
      if (until_data) return Status::ok();
    }
    if (n < 0) return Status::ok();  // a signal: let the caller look
  }
}

StatusReport DdsStatusReader::report() const {
  const Impl& m = *impl_;
  StatusReport report;
  report.source = "cluster";
  std::map<std::int64_t, ExperimentStatus> experiments;
  auto experiment = [&](std::int64_t id) -> ExperimentStatus& {
    ExperimentStatus& e = experiments[id];
    e.id = id;
    if (auto it = m.experiment_names.find(id); it != m.experiment_names.end()) e.name = it->second;
    return e;
  };
  for (const auto& [key, g] : m.grounds) {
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
  for (const PromotionHeard& p : m.promotions) {
    add_promotion(experiment(p.experiment), p);
  }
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

  const dds_time_t now = dds_time();
  for (const auto& [id, w] : m.workers) {
    WorkerStatusRow r;
    r.name = w.latest.name;
    r.id = id;
    r.alive = w.alive;
    r.busy = !w.latest.in_hand.empty();
    r.evaluations = static_cast<std::int64_t>(w.latest.creatures_done);
    const double window = static_cast<double>(now - w.first_heard) / static_cast<double>(DDS_NSECS_IN_SEC);
    if (window >= kMinRateWindowS && w.latest.creatures_done >= w.first_creatures) {
      r.evaluations_per_s = static_cast<double>(w.latest.creatures_done - w.first_creatures) / window;
    }
    r.last_seen = iso_utc(w.last_sample);
    report.workers.push_back(std::move(r));
  }
  std::stable_sort(report.workers.begin(), report.workers.end(),
                   [](const WorkerStatusRow& a, const WorkerStatusRow& b) { return a.name < b.name; });
  for (const auto& [session, c] : m.coordinators) {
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
    report.coordinators.push_back(std::move(row));
  }
  std::sort(report.coordinators.begin(), report.coordinators.end(),
            [](const CoordinatorStatusRow& a, const CoordinatorStatusRow& b) {
              return std::tie(a.host, a.pid) < std::tie(b.host, b.pid);
            });
  return report;
}

std::uint64_t DdsStatusReader::rejected() const { return impl_->rejected; }
std::uint64_t DdsStatusReader::dropped() const { return impl_->dropped; }

Result<std::unique_ptr<StatusSource>> open_cluster_status(std::uint32_t domain,
                                                          std::optional<std::int64_t> experiment,
                                                          const std::string& security) {
  auto reader = DdsStatusReader::create(domain, security);
  MG_RETURN_IF_ERROR(reader);
  return StatusSource::open_feed(std::move(reader).value(), experiment);
}

}  // namespace mg::coordinator
