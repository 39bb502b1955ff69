// The worker's side of the runtime over Cyclone DDS (docs/runtime.md): a
// batch reader in the worker's own partition "mg.worker.<id>", a result
// writer, and a status writer (KEEP_LAST(1), TRANSIENT_LOCAL, AUTOMATIC
// liveliness with a short lease) whose instance is the worker's presence.
// Configuration comes from CYCLONEDDS_URI (deploy/dds/loopback.xml for
// tests and local runs).
//
// REQUIRES: the evaluator processes are forked before create() (the
// participant starts DDS threads; process_pool.h).
//
// Thread rules: one thread calls the methods; DDS listeners only make
// notify_fd() readable.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "proto/status.h"
#include "worker/service/transport.h"

namespace mg::worker {

inline constexpr std::uint32_t kDefaultDomain = 0xFFFFFFFFu;  // the domain of the configuration

class DdsWorkerTransport : public WorkerTransport {
 public:
  // `security`: empty, or an identity directory (a worker's, whose
  // permissions grant the partitions of `worker_id`).
  // Errors: a DDS entity could not be made (named, with dds_strretcode).
  static Result<std::unique_ptr<DdsWorkerTransport>> create(const std::string& worker_id,
                                                            std::uint32_t domain = kDefaultDomain,
                                                            const std::string& security = {});
  ~DdsWorkerTransport() override;

  int notify_fd() const override;
  Status take_batches(std::vector<IncomingBatch>& out) override;
  Status publish_status(const proto::WorkerStatus& status) override;
  Status publish_result(const proto::BatchResult& result) override;
  Status withdraw_status(const proto::WorkerStatus& status) override;

 private:
  struct Impl;
  explicit DdsWorkerTransport(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mg::worker
