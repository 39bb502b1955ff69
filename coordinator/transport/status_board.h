// What `morphogrid status` and `watch` have heard of the cluster, without
// DDS: the latest status of every ground instance, worker and coordinator,
// and the promotion events, each as it came out of proto::wire::from_wire;
// report() assembles the StatusReport that DdsStatusReader (which feeds a
// board from the status topics) serves. The report's rules and the bounds
// are DdsStatusReader's (dds_status_reader.h); times are nanoseconds since
// the epoch.
//
// Thread rules: one thread uses a board.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/status/status.h"
#include "proto/idl/messages.h"

namespace mg::coordinator {

inline constexpr std::size_t kMaxStatusGrounds = 4096;
inline constexpr std::size_t kMaxStatusWorkers = 1024;
inline constexpr std::size_t kMaxStatusPromotions = 4096;

class StatusBoard {
 public:
  void ground(proto::GroundStatus status);
  void promotion(proto::PromotionEvent event);
  void coordinator(proto::CoordinatorStatus status);
  // The coordinator's instance was disposed or lost its writer.
  void coordinator_gone(std::uint64_t session);
  // A worker's status, from the DDS instance `instance` (a handle the
  // reader keeps), written at `source_ns`, heard at `now_ns`.
  void worker(proto::WorkerStatus status, std::uint64_t instance, std::int64_t source_ns, std::int64_t now_ns);
  // The worker's instance was disposed or lost its writer.
  void worker_gone(std::uint64_t instance);
  // A sample that from_wire refused.
  void rejected() { ++rejected_; }

  StatusReport report(std::int64_t now_ns) const;
  std::uint64_t rejected_count() const { return rejected_; }
  std::uint64_t dropped_count() const { return dropped_; }

 private:
  struct WorkerSeen {
    proto::WorkerStatus latest;
    bool alive = true;
    std::int64_t first_heard = 0;         // this reader's clock
    std::uint64_t first_creatures = 0;    // creatures_done then
    std::int64_t last_sample = 0;         // source timestamp of the latest sample
    std::uint64_t order = 0;              // when last heard (for dropping the oldest dead)
  };
  struct PromotionHeard {
    std::int64_t experiment = 0;
    std::string pool;
    std::string ground;
    std::vector<std::pair<std::int64_t, double>> creatures;  // user-facing id, fitness; best first
  };

  void add_experiments(StatusReport& report) const;
  void add_workers(StatusReport& report, std::int64_t now_ns) const;
  void add_coordinators(StatusReport& report) const;

  std::map<std::uint64_t, proto::CoordinatorStatus> coordinators_;            // by session
  std::map<std::pair<std::int64_t, std::string>, proto::GroundStatus> grounds_;  // (experiment, label)
  std::map<std::int64_t, std::string> experiment_names_;
  std::deque<PromotionHeard> promotions_;                                    // arrival order
  std::map<std::string, WorkerSeen> workers_;                                // by worker id
  std::map<std::uint64_t, std::string> worker_instances_;
  std::uint64_t heard_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace mg::coordinator
