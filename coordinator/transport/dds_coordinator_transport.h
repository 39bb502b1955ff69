// The coordinator's side of the runtime over Cyclone DDS (docs/runtime.md):
// reads worker statuses and batch results, writes batches into each
// worker's own partition, ground statuses and promotion events. Configuration (interfaces,
// leases, peers) comes from CYCLONEDDS_URI, e.g. deploy/dds/loopback.xml.
//
// Workers: a worker's first status creates a writer in its partition
// "mg.worker.<id>"; the status is passed on once that writer has matched
// the worker's batch reader, so no batch is sent into the void. When the
// worker's status instance is disposed (clean exit) or loses its writers
// (participant or liveliness lease expired: killed, stopped, unplugged),
// WorkerLost is passed on and the writer deleted.
//
// Thread rules: one thread calls the methods; DDS listeners only make
// notify_fd() readable.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "coordinator/scheduler/transport.h"
#include "proto/status.h"

namespace mg::coordinator {

inline constexpr std::uint32_t kDefaultDomain = 0xFFFFFFFFu;  // the domain of the configuration

class DdsCoordinatorTransport : public CoordinatorTransport {
 public:
  // `config` (optional): a Cyclone DDS configuration (XML text or file
  // URIs, as CYCLONEDDS_URI takes) for `domain`, used instead of
  // CYCLONEDDS_URI; the transport creates that domain and owns it.
  // REQUIRES: a non-empty config comes with an explicit domain id, and no
  // other entity of this process uses that domain id.
  // `security`: empty, or an identity directory (proto/security_identity.h)
  // for DDS Security.
  // Errors: a DDS entity could not be made (the message names it and gives
  // dds_strretcode), e.g. a configuration that does not parse.
  static Result<std::unique_ptr<DdsCoordinatorTransport>> create(std::uint32_t domain = kDefaultDomain,
                                                                 const std::string& config = {},
                                                                 const std::string& security = {});
  ~DdsCoordinatorTransport() override;

  int notify_fd() const override;
  Status take_events(std::vector<TransportEvent>& out) override;
  Status send_batch(const proto::BatchAssignment& batch) override;
  Status publish_ground_status(const proto::GroundStatus& status) override;
  // RELIABLE, KEEP_LAST(1) per (experiment, pool), TRANSIENT_LOCAL
  // (ground.idl), so a watcher started later sees each pool's latest.
  Status publish_promotion(const proto::PromotionEvent& event) override;

  // coordinator.idl: RELIABLE, KEEP_LAST(1), TRANSIENT_LOCAL; the instance
  // goes when the transport does.
  Status publish_coordinator_status(const proto::CoordinatorStatus& status);
  // Whether the participant was made with an identity (create's `security`).
  bool secured() const;
  // With security: participants refused so far (dds_participant_watch.h);
  // without: 0.
  Result<std::uint64_t> participants_refused();

 private:
  struct Impl;
  explicit DdsCoordinatorTransport(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mg::coordinator
