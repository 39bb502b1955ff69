#include "coordinator/transport/dds_status_reader.h"

#include <poll.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "proto/idl/dds_handle.h"
#include "proto/idl/dds_security.h"
#include "proto/idl/wire.h"

namespace mg::coordinator {

namespace dds = proto::dds;

struct DdsStatusReader::Impl {
  dds::EventFd notify;
  dds::Entity participant;
  dds_entity_t ground_reader = 0;
  dds_entity_t promotion_reader = 0;
  dds_entity_t worker_reader = 0;
  dds_entity_t coordinator_reader = 0;
  StatusBoard board;

  Status start(std::uint32_t domain, const std::string& security);
  Status take();
  void worker_sample(const mg_idl_WorkerStatus& sample, const dds_sample_info_t& info);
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
    if (!status.ok()) return board.rejected();
    board.worker(std::move(status).value(), info.instance_handle, info.source_timestamp, dds_time());
    return;
  }
  // Disposed (a clean exit) or without writers (its lease expired).
  if (info.instance_state != DDS_IST_ALIVE) board.worker_gone(info.instance_handle);
}

// Every sample goes through proto::wire::from_wire; one it refuses is
// counted and skipped.
Status DdsStatusReader::Impl::take() {
  notify.drain();
  MG_RETURN_IF_ERROR(dds::take_all<mg_idl_CoordinatorStatus>(
      coordinator_reader, "dds_take mg_coordinator_status",
      [&](const mg_idl_CoordinatorStatus& s, const dds_sample_info_t& info) {
        if (info.instance_state != DDS_IST_ALIVE) {
          board.coordinator_gone(s.session);  // the key field is set in invalid samples too
          return;
        }
        if (!info.valid_data) return;
        auto c = proto::wire::from_wire(s);
        if (!c.ok()) return board.rejected();
        board.coordinator(std::move(c).value());
      }));
  MG_RETURN_IF_ERROR(dds::take_all<mg_idl_GroundStatus>(
      ground_reader, "dds_take mg_ground_status", [&](const mg_idl_GroundStatus& s, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        auto g = proto::wire::from_wire(s);
        if (!g.ok()) return board.rejected();
        board.ground(std::move(g).value());
      }));
  MG_RETURN_IF_ERROR(dds::take_all<mg_idl_PromotionEvent>(
      promotion_reader, "dds_take mg_promotion", [&](const mg_idl_PromotionEvent& s, const dds_sample_info_t& info) {
        if (!info.valid_data) return;
        auto e = proto::wire::from_wire(s);
        if (!e.ok()) return board.rejected();
        board.promotion(std::move(e).value());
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

StatusReport DdsStatusReader::report() const { return impl_->board.report(dds_time()); }

std::uint64_t DdsStatusReader::rejected() const { return impl_->board.rejected_count(); }
std::uint64_t DdsStatusReader::dropped() const { return impl_->board.dropped_count(); }

Result<std::unique_ptr<StatusSource>> open_cluster_status(std::uint32_t domain,
                                                          std::optional<std::int64_t> experiment,
                                                          const std::string& security) {
  auto reader = DdsStatusReader::create(domain, security);
  MG_RETURN_IF_ERROR(reader);
  return StatusSource::open_feed(std::move(reader).value(), experiment);
}

}  // namespace mg::coordinator
