#include "coordinator/transport/dds_coordinator_transport.h"

#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <string>

#include "coordinator/transport/dds_participant_watch.h"
#include "proto/assert.h"
#include "proto/idl/dds_handle.h"
#include "proto/idl/dds_security.h"
#include "proto/idl/wire.h"

namespace mg::coordinator {

namespace dds = proto::dds;

namespace {

using ParticipantPrefix = std::array<std::uint8_t, 12>;  // the participant part of a GUID

// Publications whose participant is remembered at most (a map cleared
// when full: a lookup is cheap, the bound is what matters).
constexpr std::size_t kMaxPublications = 4096;

struct WorkerLink {
  dds::Entity publisher;  // in the worker's partition; owns the writer
  dds_entity_t writer = 0;
  bool matched = false;   // the writer has matched the worker's reader
  bool announced = false; // a status was passed on
  std::optional<proto::WorkerStatus> pending;  // latest status not yet passed on
  dds_instance_handle_t status_publication = 0;  // the writer of its status
};

}  // namespace

struct DdsCoordinatorTransport::Impl {
  dds::EventFd notify;
  dds::Entity domain_entity;  // only with an explicit configuration; deleted last
  dds::Entity participant;
  dds_entity_t status_topic = 0;
  dds_entity_t batch_topic = 0;
  dds_entity_t result_topic = 0;
  dds_entity_t ground_topic = 0;
  dds_entity_t status_reader = 0;
  dds_entity_t result_reader = 0;
  dds_entity_t ground_writer = 0;
  dds_entity_t promotion_topic = 0;
  dds_entity_t promotion_writer = 0;
  dds_entity_t coordinator_topic = 0;
  dds_entity_t coordinator_writer = 0;
  std::unique_ptr<DdsParticipantWatch> watch;  // only when secured
  std::map<std::string, WorkerLink, std::less<>> workers;
  std::map<dds_instance_handle_t, std::string> instances;  // status instance -> worker id
  std::map<dds_instance_handle_t, ParticipantPrefix> publishers;  // publication -> its participant

  Status start(std::uint32_t domain, const std::string& config, const std::string& security);
  Status open_link(const std::string& worker_id);
  void status_sample(const mg_idl_WorkerStatus& sample, const dds_sample_info_t& info,
                     std::vector<TransportEvent>& out);
  std::optional<ParticipantPrefix> participant_of(dds_entity_t reader, dds_instance_handle_t publication);
  void result_sample(const mg_idl_BatchResult& sample, const dds_sample_info_t& info,
                     std::vector<TransportEvent>& out);
};

// The participant of a writer matched with `reader`, or nullopt when
// Cyclone no longer knows the writer.
std::optional<ParticipantPrefix> DdsCoordinatorTransport::Impl::participant_of(dds_entity_t reader,
                                                                              dds_instance_handle_t publication) {
  if (auto it = publishers.find(publication); it != publishers.end()) return it->second;
  dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader, publication);
  if (e == nullptr) return std::nullopt;
  ParticipantPrefix p{};
  std::copy_n(e->participant_key.v, p.size(), p.begin());
  dds_builtintopic_free_endpoint(e);
  if (publishers.size() >= kMaxPublications) publishers.clear();
  publishers.emplace(publication, p);
  return p;
}

// A result for an announced worker is dropped when it comes from another
// participant than the one that announced that worker: a participant that
// may publish results cannot answer for another worker, even knowing its
// id and the session. When Cyclone cannot tell either participant (a
// writer that is gone) the result goes on, and the scheduler's checks
// decide, so a lookup never costs a real result. Results for workers not
// (or no longer) announced go on to the scheduler, which ignores them.
void DdsCoordinatorTransport::Impl::result_sample(const mg_idl_BatchResult& sample, const dds_sample_info_t& info,
                                                  std::vector<TransportEvent>& out) {
  if (!info.valid_data) return;
  auto r = proto::wire::from_wire(sample);
  if (!r.ok()) {
    out.push_back(wire_refusal(proto::Incoming::kBatchResult, sample.protocol, r.status()));
    return;
  }
  if (auto w = workers.find(r->worker_id); w != workers.end()) {
    const std::optional<ParticipantPrefix> worker = participant_of(status_reader, w->second.status_publication);
    const std::optional<ParticipantPrefix> from = participant_of(result_reader, info.publication_handle);
    if (worker && from && *from != *worker) {
      out.push_back(TransportRefusal{proto::Incoming::kBatchResult, proto::Refusal::kImpostor,
                                     "batch " + std::to_string(r->batch_id) + " for worker " + r->worker_id +
                                         ": published by another participant than the worker's"});
      return;
    }
  }
  out.push_back(std::move(r).value());
}

Status DdsCoordinatorTransport::Impl::start(std::uint32_t domain, const std::string& config,
                                             const std::string& security) {
  if (!notify.ok()) return Status::internal("eventfd: cannot create");
  if (!config.empty()) {
    MG_ASSERT(domain != kDefaultDomain, "an explicit configuration needs an explicit domain id");
    auto d = dds::make_entity(dds_create_domain(domain, config.c_str()), "dds_create_domain");
    if (!d.ok()) return d.status();
    domain_entity = std::move(d).value();
  }
  auto p = dds::create_participant(domain, security);
  if (!p.ok()) return p.status();
  participant = std::move(p).value();
  const dds_entity_t pp = participant.get();

  struct TopicSpec {
    dds_entity_t* out;
    const dds_topic_descriptor_t* desc;
    const char* name;
  };
  for (const TopicSpec& t : {TopicSpec{&status_topic, &mg_idl_WorkerStatus_desc, proto::kWorkerStatusTopic},
                             TopicSpec{&batch_topic, &mg_idl_Batch_desc, proto::kBatchTopic},
                             TopicSpec{&result_topic, &mg_idl_BatchResult_desc, proto::kBatchResultTopic},
                             TopicSpec{&ground_topic, &mg_idl_GroundStatus_desc, proto::kGroundStatusTopic},
                             TopicSpec{&promotion_topic, &mg_idl_PromotionEvent_desc, proto::kPromotionTopic},
                             TopicSpec{&coordinator_topic, &mg_idl_CoordinatorStatus_desc,
                                       proto::kCoordinatorStatusTopic}}) {
    *t.out = dds_create_topic(pp, t.desc, t.name, nullptr, nullptr);
    MG_RETURN_IF_ERROR(dds::check(*t.out, std::string("dds_create_topic ") + t.name));
  }

  dds::Listener data_listener(&notify);
  dds_lset_data_available(data_listener.get(), dds::EventFd::on_data_available);

  dds::Qos status_qos;
  dds::set_status_qos(status_qos);
  status_reader = dds_create_reader(pp, status_topic, status_qos.get(), data_listener.get());
  MG_RETURN_IF_ERROR(dds::check(status_reader, "dds_create_reader mg_worker_status"));

  dds::Qos event_qos;
  dds::set_event_qos(event_qos);
  result_reader = dds_create_reader(pp, result_topic, event_qos.get(), data_listener.get());
  MG_RETURN_IF_ERROR(dds::check(result_reader, "dds_create_reader mg_batch_result"));

  ground_writer = dds_create_writer(pp, ground_topic, status_qos.get(), nullptr);
  MG_RETURN_IF_ERROR(dds::check(ground_writer, "dds_create_writer mg_ground_status"));
  promotion_writer = dds_create_writer(pp, promotion_topic, status_qos.get(), nullptr);
  MG_RETURN_IF_ERROR(dds::check(promotion_writer, "dds_create_writer mg_promotion"));
  coordinator_writer = dds_create_writer(pp, coordinator_topic, status_qos.get(), nullptr);
  MG_RETURN_IF_ERROR(dds::check(coordinator_writer, "dds_create_writer mg_coordinator_status"));
  if (!security.empty()) {
    auto w = DdsParticipantWatch::create(pp);
    MG_RETURN_IF_ERROR(w);
    watch = std::move(w).value();
  }
  return Status::ok();
}

Status DdsCoordinatorTransport::Impl::open_link(const std::string& worker_id) {
  WorkerLink link;
  dds::Qos pub_qos;
  const std::string partition = proto::worker_partition(worker_id);
  dds_qset_partition1(pub_qos.get(), partition.c_str());
  auto pub = dds::make_entity(dds_create_publisher(participant.get(), pub_qos.get(), nullptr),
                              "dds_create_publisher " + partition);
  if (!pub.ok()) return pub.status();
  link.publisher = std::move(pub).value();
  dds::Qos qos;
  dds::set_event_qos(qos);
  dds::Listener listener(&notify);
  dds_lset_publication_matched(listener.get(), dds::EventFd::on_publication_matched);
  link.writer = dds_create_writer(link.publisher.get(), batch_topic, qos.get(), listener.get());
  MG_RETURN_IF_ERROR(dds::check(link.writer, "dds_create_writer mg_batch for " + worker_id));
  workers[worker_id] = std::move(link);
  return Status::ok();
}

void DdsCoordinatorTransport::Impl::status_sample(const mg_idl_WorkerStatus& sample,
                                                  const dds_sample_info_t& info,
                                                  std::vector<TransportEvent>& out) {
  // A withdrawn status (dds_writedispose) arrives as valid data of a
  // disposed instance: it is a departure, not an update.
  if (info.valid_data && info.instance_state == DDS_IST_ALIVE) {
    auto status = proto::wire::from_wire(sample);
    if (!status.ok()) {
      // Protocol is the scheduler's check for a status that decodes: it
      // names the worker that needs another build.
      out.push_back(wire_refusal(proto::Incoming::kWorkerStatus, proto::kRuntimeProtocol, status.status()));
      return;
    }
    const std::string id = status->worker_id;
    instances[info.instance_handle] = id;
    auto it = workers.find(id);
    if (it == workers.end()) {
      const Status s = open_link(id);
      if (!s.is_ok()) {
        out.push_back(TransportProblem{s.message()});
        return;
      }
      it = workers.find(id);
    }
    it->second.pending = std::move(status).value();
    it->second.status_publication = info.publication_handle;
    return;
  }
  if (info.instance_state == DDS_IST_ALIVE) return;
  // Disposed (the worker left) or no writers (its lease expired).
  auto inst = instances.find(info.instance_handle);
  if (inst == instances.end()) return;
  const std::string id = inst->second;
  instances.erase(inst);
  auto it = workers.find(id);
  if (it == workers.end()) return;
  if (it->second.announced) out.push_back(WorkerLost{id});
  workers.erase(it);  // deletes its publisher and writer
}

DdsCoordinatorTransport::DdsCoordinatorTransport(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsCoordinatorTransport::~DdsCoordinatorTransport() = default;

Result<std::unique_ptr<DdsCoordinatorTransport>> DdsCoordinatorTransport::create(std::uint32_t domain,
                                                                                const std::string& config,
                                                                                const std::string& security) {
  auto impl = std::make_unique<Impl>();
  MG_RETURN_IF_ERROR(impl->start(domain, config, security));
  return std::unique_ptr<DdsCoordinatorTransport>(new DdsCoordinatorTransport(std::move(impl)));
}

int DdsCoordinatorTransport::notify_fd() const { return impl_->notify.fd(); }

Status DdsCoordinatorTransport::take_events(std::vector<TransportEvent>& out) {
  Impl& m = *impl_;
  m.notify.drain();
  MG_RETURN_IF_ERROR(dds::take_all<mg_idl_WorkerStatus>(
      m.status_reader, "dds_take mg_worker_status",
      [&](const mg_idl_WorkerStatus& s, const dds_sample_info_t& info) { m.status_sample(s, info, out); }));
  // Pass on statuses of workers whose batch writer has matched.
  for (auto& [id, link] : m.workers) {
    if (!link.matched) {
      dds_publication_matched_status_t st;
      const Status s = dds::check(dds_get_publication_matched_status(link.writer, &st),
                                  "dds_get_publication_matched_status " + id);
      if (!s.is_ok()) {
        out.push_back(TransportProblem{s.message()});
        continue;
      }
      link.matched = st.current_count > 0;
    }
    if (link.matched && link.pending) {
      out.push_back(std::move(*link.pending));
      link.pending.reset();
      link.announced = true;
    }
  }
  return dds::take_all<mg_idl_BatchResult>(
      m.result_reader, "dds_take mg_batch_result",
      [&](const mg_idl_BatchResult& sample, const dds_sample_info_t& info) { m.result_sample(sample, info, out); });
}

Status DdsCoordinatorTransport::send_batch(const proto::BatchAssignment& batch) {
  auto it = impl_->workers.find(batch.worker_id);
  if (it == impl_->workers.end() || !it->second.matched) {
    return Status::not_found("send_batch: no matched writer for worker " + batch.worker_id);
  }
  const proto::wire::BatchView view(batch);
  return dds::check(dds_write(it->second.writer, view.sample()),
                    "dds_write mg_batch to " + batch.worker_id);
}

Status DdsCoordinatorTransport::publish_ground_status(const proto::GroundStatus& status) {
  const proto::wire::GroundStatusView view(status);
  return dds::check(dds_write(impl_->ground_writer, view.sample()), "dds_write mg_ground_status");
}

Status DdsCoordinatorTransport::publish_promotion(const proto::PromotionEvent& event) {
  const proto::wire::PromotionEventView view(event);
  return dds::check(dds_write(impl_->promotion_writer, view.sample()), "dds_write mg_promotion");
}

Status DdsCoordinatorTransport::publish_coordinator_status(const proto::CoordinatorStatus& status) {
  const proto::wire::CoordinatorStatusView view(status);
  return dds::check(dds_write(impl_->coordinator_writer, view.sample()), "dds_write mg_coordinator_status");
}

bool DdsCoordinatorTransport::secured() const { return impl_->watch != nullptr; }

Result<std::uint64_t> DdsCoordinatorTransport::participants_refused() {
  if (!impl_->watch) return std::uint64_t{0};
  return impl_->watch->refused();
}

}  // namespace mg::coordinator
