// What the worker service needs from a transport: its batches in, its
// status and results out. The DDS implementation is
// worker/transport/dds_worker_transport.h; tests may use another. No DDS
// types appear here.
//
// Contract for implementations:
// - take_batches() never blocks; notify_fd() is readable when it may
//   return something;
// - a batch that could not be decoded is still delivered, with `problem`
//   set and only its identifying fields (proto::wire::batch_header), so the
//   service can answer it with an error result;
// - publish_status() replaces the worker's status (KEEP_LAST(1));
//   withdraw_status() disposes it: the coordinator takes the worker as gone.
#pragma once

#include <vector>

#include "proto/idl/messages.h"
#include "proto/status.h"

namespace mg::worker {

struct IncomingBatch {
  proto::BatchAssignment batch;
  Status problem;  // non-ok: the sample was malformed; `batch` holds its header only
};

class WorkerTransport {
 public:
  virtual ~WorkerTransport() = default;
  virtual int notify_fd() const = 0;
  virtual Status take_batches(std::vector<IncomingBatch>& out) = 0;
  virtual Status publish_status(const proto::WorkerStatus& status) = 0;
  virtual Status publish_result(const proto::BatchResult& result) = 0;
  virtual Status withdraw_status(const proto::WorkerStatus& status) = 0;
};

}  // namespace mg::worker
