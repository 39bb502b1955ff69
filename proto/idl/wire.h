// Conversion between the plain messages (messages.h) and the idlc-generated
// DDS types. Only the transport parts (worker/transport,
// coordinator/transport) include this header: it brings in dds/dds.h.
//
// Writing: a *View builds a DDS sample that points into a plain message
// (strings, genome bytes and sequences are not copied). REQUIRES: the
// message outlives the view and is not changed while the view is used (a
// view of a temporary does not compile).
//
// Reading: from_wire() copies a received sample into a plain message and
// checks what a sender could get wrong: the protocol version, enumeration
// values, counts and sizes (messages.h), and that every string is
// well-formed UTF-8 (proto/utf8.h). Errors name the field: kOverBudget for
// a sequence or genome past its bound, e.g.
//   "tournaments[1].creatures[0].genome: 300000 bytes, more than 262144",
// kCorruption or kInvalidArgument for the rest.
// A sample from a misbehaving writer never crashes the reader.
#pragma once

#include <vector>

#include "proto/idl/batch.h"
#include "proto/idl/coordinator.h"
#include "proto/idl/ground.h"
#include "proto/idl/messages.h"
#include "proto/idl/worker.h"
#include "proto/status.h"

namespace mg::proto::wire {

class WorkerStatusView {
 public:
  explicit WorkerStatusView(const WorkerStatus& status);
  WorkerStatusView(const WorkerStatus&&) = delete;  // a view of a temporary would dangle
  WorkerStatusView(const WorkerStatusView&) = delete;
  WorkerStatusView& operator=(const WorkerStatusView&) = delete;
  const mg_idl_WorkerStatus* sample() const { return &sample_; }

 private:
  mg_idl_WorkerStatus sample_{};
};

class BatchView {
 public:
  explicit BatchView(const BatchAssignment& batch);
  BatchView(const BatchAssignment&&) = delete;  // a view of a temporary would dangle
  BatchView(const BatchView&) = delete;
  BatchView& operator=(const BatchView&) = delete;
  const mg_idl_Batch* sample() const { return &sample_; }

 private:
  mg_idl_Batch sample_{};
  std::vector<mg_idl_Tournament> tournaments_;
  std::vector<mg_idl_Creature> creatures_;
};

class BatchResultView {
 public:
  explicit BatchResultView(const BatchResult& result);
  BatchResultView(const BatchResult&&) = delete;  // a view of a temporary would dangle
  BatchResultView(const BatchResultView&) = delete;
  BatchResultView& operator=(const BatchResultView&) = delete;
  const mg_idl_BatchResult* sample() const { return &sample_; }

 private:
  mg_idl_BatchResult sample_{};
  std::vector<mg_idl_CreatureResult> creatures_;
};

class GroundStatusView {
 public:
  explicit GroundStatusView(const GroundStatus& status);
  GroundStatusView(const GroundStatus&&) = delete;  // a view of a temporary would dangle
  GroundStatusView(const GroundStatusView&) = delete;
  GroundStatusView& operator=(const GroundStatusView&) = delete;
  const mg_idl_GroundStatus* sample() const { return &sample_; }

 private:
  mg_idl_GroundStatus sample_{};
};

class PromotionEventView {
 public:
  explicit PromotionEventView(const PromotionEvent& event);
  PromotionEventView(const PromotionEvent&&) = delete;  // a view of a temporary would dangle
  PromotionEventView(const PromotionEventView&) = delete;
  PromotionEventView& operator=(const PromotionEventView&) = delete;
  const mg_idl_PromotionEvent* sample() const { return &sample_; }

 private:
  mg_idl_PromotionEvent sample_{};
  std::vector<mg_idl_PromotedCreature> creatures_;
};

Result<WorkerStatus> from_wire(const mg_idl_WorkerStatus& sample);
Result<BatchAssignment> from_wire(const mg_idl_Batch& sample);
Result<BatchResult> from_wire(const mg_idl_BatchResult& sample);
Result<GroundStatus> from_wire(const mg_idl_GroundStatus& sample);

class CoordinatorStatusView {
 public:
  explicit CoordinatorStatusView(const CoordinatorStatus& status);
  CoordinatorStatusView(const CoordinatorStatus&&) = delete;  // a view of a temporary would dangle
  CoordinatorStatusView(const CoordinatorStatusView&) = delete;
  CoordinatorStatusView& operator=(const CoordinatorStatusView&) = delete;
  const mg_idl_CoordinatorStatus* sample() const { return &sample_; }

 private:
  mg_idl_CoordinatorStatus sample_{};
  std::vector<mg_idl_RejectionCount> rejected_;
};

// Checks: host not empty, at most kMaxRejectionKinds rejection counts, each
// with a message type and a kind.
Result<CoordinatorStatus> from_wire(const mg_idl_CoordinatorStatus& sample);
// Checks: pool and ground not empty, at most kMaxPromotedCreatures
// creatures, each genome at most kMaxWireGenomeBytes and not empty, finite
// fitness.
Result<PromotionEvent> from_wire(const mg_idl_PromotionEvent& sample);

// The identifying fields of a batch (worker, session, batch id, attempt,
// ground, round; no settings or creatures), readable even when from_wire()
// rejects the sample, so the worker can answer it with an error result.
BatchAssignment batch_header(const mg_idl_Batch& sample);

}  // namespace mg::proto::wire
