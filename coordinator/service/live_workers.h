// The workers a coordinator's scheduler sees, as the dashboard shows them
// (dashboard_wiring.h, /api/status "workers"), shared by `morphogrid run`
// (with workers) and `morphogrid coordinator`.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coordinator/scheduler/scheduler.h"
#include "proto/rejections.h"

namespace mg::coordinator {

// The workers the scheduler sees, as the dashboard shows them:
// [{"name", "alive", "busy", "evaluations", "evaluations_per_s"}] by
// name. A worker that was seen and then lost stays in the list with alive
// false and busy false. "busy": it holds at least one batch;
// "evaluations": creatures it reports done; "evaluations_per_s": over
// roughly the last kRateWindow (0 until two updates are that far apart).
//
// Thread rules: update() from the thread that drives the scheduler;
// snapshot() (and the function from getter()) from any thread.
class LiveWorkers {
 public:
  static constexpr std::chrono::seconds kRateWindow{5};

  void update(const Scheduler& scheduler,
              std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now());
  nlohmann::json snapshot() const;
  // A function returning snapshot(); REQUIRES: this object outlives it.
  std::function<nlohmann::json()> getter() const;

 private:
  struct Sample {
    std::chrono::steady_clock::time_point at;
    std::uint64_t evaluations = 0;
  };
  struct Entry {
    bool alive = false;
    bool busy = false;
    std::uint64_t evaluations = 0;
    double per_s = 0.0;
    std::vector<Sample> samples;  // within about kRateWindow, oldest first
  };
  mutable std::mutex mutex_;
  std::map<std::string, Entry> workers_;  // by name (worker id when a name repeats)
};

// The messages the coordinator has refused (CoordinatorService::
// rejections()), as the dashboard shows them (/api/status "rejected"):
// [{"message", "kind", "count"}] in the ledger's order.
//
// Thread rules: as LiveWorkers.
class LiveRejections {
 public:
  void update(std::vector<proto::RejectionCount> counts);
  nlohmann::json snapshot() const;
  // A function returning snapshot(); REQUIRES: this object outlives it.
  std::function<nlohmann::json()> getter() const;

 private:
  mutable std::mutex mutex_;
  std::vector<proto::RejectionCount> counts_;
};

}  // namespace mg::coordinator
