// What the coordinator's runtime needs from a transport: worker statuses,
// lost workers and batch results in, batches, ground statuses and promotion
// events out. The
// DDS implementation is coordinator/transport/dds_coordinator_transport.h;
// tests use an in-memory one. No DDS types appear here.
//
// Contract for implementations:
// - a WorkerStatus event is delivered only once a batch sent to that
//   worker would reach it (the DDS transport waits for its writer to match
//   the worker's reader), and again on every change;
// - WorkerLost is delivered when the worker's status instance is disposed
//   or loses its last writer (lease or liveliness expiry);
// - events are delivered in the order they were observed;
// - notify_fd() becomes readable when take_events() may return something;
//   take_events() never blocks and resets that readiness.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "proto/idl/messages.h"
#include "proto/rejections.h"
#include "proto/status.h"

namespace mg::coordinator {

struct WorkerLost {
  std::string worker_id;
};

// A DDS call that failed; logged and counted.
struct TransportProblem {
  std::string message;
};

// A sample refused before it became a message: it failed
// proto::wire::from_wire (malformed, oversized, another protocol), or came
// from an impostor. Counted by kind (proto/rejections.h), never applied.
struct TransportRefusal {
  proto::Incoming message = proto::Incoming::kBatchResult;
  proto::Refusal kind = proto::Refusal::kMalformed;
  std::string detail;  // names the sample and the field
};

// The refusal of a sample from_wire rejected with `why`: a sample of
// another protocol is `protocol` (its layout may differ beyond the
// header), a bound passed is `oversized`, the rest `malformed`.
inline TransportRefusal wire_refusal(proto::Incoming message, std::uint32_t protocol, const Status& why) {
  if (protocol != proto::kRuntimeProtocol) {
    return {message, proto::Refusal::kProtocol,
            "protocol: " + std::to_string(protocol) + ", this build speaks " + std::to_string(proto::kRuntimeProtocol)};
  }
  return {message, why.code() == Status::Code::kOverBudget ? proto::Refusal::kOversized : proto::Refusal::kMalformed,
          why.message()};
}

using TransportEvent =
    std::variant<proto::WorkerStatus, WorkerLost, proto::BatchResult, TransportProblem, TransportRefusal>;

class CoordinatorTransport {
 public:
  virtual ~CoordinatorTransport() = default;
  virtual int notify_fd() const = 0;
  virtual Status take_events(std::vector<TransportEvent>& out) = 0;
  // Publishes `batch` to the worker named in batch.worker_id. Errors: the
  // worker is unknown to the transport, or the write failed.
  virtual Status send_batch(const proto::BatchAssignment& batch) = 0;
  virtual Status publish_ground_status(const proto::GroundStatus& status) = 0;
  // Publishes a finished ground's promotion into one seed pool (topic
  // proto::kPromotionTopic). Errors: the write failed.
  virtual Status publish_promotion(const proto::PromotionEvent& event) = 0;
};

}  // namespace mg::coordinator
