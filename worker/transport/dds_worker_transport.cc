#include "worker/transport/dds_worker_transport.h"

#include <string>

#include "proto/idl/dds_handle.h"
#include "proto/idl/dds_security.h"
#include "proto/idl/wire.h"

namespace mg::worker {

namespace dds = proto::dds;

struct DdsWorkerTransport::Impl {
  dds::EventFd notify;
  dds::Entity participant;
  dds_entity_t batch_reader = 0;
  dds_entity_t result_writer = 0;
  dds_entity_t status_writer = 0;

  Status start(const std::string& worker_id, std::uint32_t domain, const std::string& security);
};

Status DdsWorkerTransport::Impl::start(const std::string& worker_id, std::uint32_t domain,
                                      const std::string& security) {
  if (!notify.ok()) return Status::internal("eventfd: cannot create");
  auto p = dds::create_participant(domain, security);
  if (!p.ok()) return p.status();
  participant = std::move(p).value();
  const dds_entity_t pp = participant.get();

  const dds_entity_t status_topic =
      dds_create_topic(pp, &mg_idl_WorkerStatus_desc, proto::kWorkerStatusTopic, nullptr, nullptr);
  MG_RETURN_IF_ERROR(dds::check(status_topic, "dds_create_topic mg_worker_status"));
  const dds_entity_t batch_topic = dds_create_topic(pp, &mg_idl_Batch_desc, proto::kBatchTopic, nullptr, nullptr);
  MG_RETURN_IF_ERROR(dds::check(batch_topic, "dds_create_topic mg_batch"));
  const dds_entity_t result_topic =
      dds_create_topic(pp, &mg_idl_BatchResult_desc, proto::kBatchResultTopic, nullptr, nullptr);
  MG_RETURN_IF_ERROR(dds::check(result_topic, "dds_create_topic mg_batch_result"));

  // Batches: only this worker's partition.
  dds::Qos sub_qos;
  const std::string partition = proto::worker_partition(worker_id);
  dds_qset_partition1(sub_qos.get(), partition.c_str());
  const dds_entity_t subscriber = dds_create_subscriber(pp, sub_qos.get(), nullptr);
  MG_RETURN_IF_ERROR(dds::check(subscriber, "dds_create_subscriber " + partition));
  dds::Qos event_qos;
  dds::set_event_qos(event_qos);
  dds::Listener listener(&notify);
  dds_lset_data_available(listener.get(), dds::EventFd::on_data_available);
  batch_reader = dds_create_reader(subscriber, batch_topic, event_qos.get(), listener.get());
  MG_RETURN_IF_ERROR(dds::check(batch_reader, "dds_create_reader mg_batch"));

  result_writer = dds_create_writer(pp, result_topic, event_qos.get(), nullptr);
  MG_RETURN_IF_ERROR(dds::check(result_writer, "dds_create_writer mg_batch_result"));

  dds::Qos status_qos;
  dds::set_status_qos(status_qos);
  dds_qset_liveliness(status_qos.get(), DDS_LIVELINESS_AUTOMATIC,
                      static_cast<dds_duration_t>(dds::kWorkerLivelinessLeaseS * 1e9));
  status_writer = dds_create_writer(pp, status_topic, status_qos.get(), nullptr);
  MG_RETURN_IF_ERROR(dds::check(status_writer, "dds_create_writer mg_worker_status"));
  return Status::ok();
}

DdsWorkerTransport::DdsWorkerTransport(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
DdsWorkerTransport::~DdsWorkerTransport() = default;

Result<std::unique_ptr<DdsWorkerTransport>> DdsWorkerTransport::create(const std::string& worker_id,
                                                                       std::uint32_t domain,
                                                                       const std::string& security) {
  auto impl = std::make_unique<Impl>();
  MG_RETURN_IF_ERROR(impl->start(worker_id, domain, security));
  return std::unique_ptr<DdsWorkerTransport>(new DdsWorkerTransport(std::move(impl)));
}

int DdsWorkerTransport::notify_fd() const { return impl_->notify.fd(); }

Status DdsWorkerTransport::take_batches(std::vector<IncomingBatch>& out) {
  impl_->notify.drain();
  return dds::take_all<mg_idl_Batch>(impl_->batch_reader, "dds_take mg_batch",
                                     [&](const mg_idl_Batch& sample, const dds_sample_info_t& info) {
                                       if (!info.valid_data) return;
                                       auto batch = proto::wire::from_wire(sample);
                                       if (batch.ok()) {
                                         out.push_back({std::move(batch).value(), Status::ok()});
                                       } else {
                                         out.push_back({proto::wire::batch_header(sample), batch.status()});
                                       }
                                     });
}

Status DdsWorkerTransport::publish_status(const proto::WorkerStatus& status) {
  const proto::wire::WorkerStatusView view(status);
  return dds::check(dds_write(impl_->status_writer, view.sample()), "dds_write mg_worker_status");
}

Status DdsWorkerTransport::publish_result(const proto::BatchResult& result) {
  const proto::wire::BatchResultView view(result);
  return dds::check(dds_write(impl_->result_writer, view.sample()), "dds_write mg_batch_result");
}

Status DdsWorkerTransport::withdraw_status(const proto::WorkerStatus& status) {
  const proto::wire::WorkerStatusView view(status);
  return dds::check(dds_writedispose(impl_->status_writer, view.sample()), "dds_writedispose mg_worker_status");
}

}  // namespace mg::worker
