// What the coordinator side tells the outside while the experiment runner
// works, shared by `morphogrid run` (with workers) and `morphogrid
// coordinator` (docs/runtime.md "Ground status and promotion events"):
//
// - publish_runner_event(): every RunnerEvent of a ground becomes a
//   GroundStatus on mg_ground_status; a finished ground's promotions
//   (already committed with its last step) become one PromotionEvent per
//   pool on mg_promotion, its creatures best first with their user-facing
//   ids (IndividualRef::id) and genomes read back from the store.
// - LiveWorkers: a thread-safe snapshot of the workers the scheduler sees,
//   for the dashboard (cli/dashboard_wiring.h).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "coordinator/experiment/runner.h"
#include "coordinator/scheduler/scheduler.h"
#include "coordinator/scheduler/transport.h"
#include "coordinator/store/store.h"
#include "proto/idl/messages.h"
#include "proto/status.h"

namespace mg::cli {

// The GroundStatus of a ground event. REQUIRES: ev.kind is not
// kExperimentFinished.
proto::GroundStatus ground_status_of(const coordinator::RunnerEvent& ev);

// The promotions made by the ground instance `ground_label` of
// `experiment`, one event per pool (by pool_index), creatures by rank.
// Empty when it made none. Errors: the store's (an unknown ground label is
// kNotFound).
Result<std::vector<proto::PromotionEvent>> promotion_events(const coordinator::Store& store,
                                                            std::int64_t experiment,
                                                            std::string_view ground_label);

// Publishes the ground status of `ev` and, for kGroundFinished, its
// promotion events; nothing for kExperimentFinished. Returns the first
// error (the others are still attempted).
Status publish_runner_event(coordinator::CoordinatorTransport& transport, const coordinator::Store& store,
                            const coordinator::RunnerEvent& ev);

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

  void update(const coordinator::Scheduler& scheduler,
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

}  // namespace mg::cli
