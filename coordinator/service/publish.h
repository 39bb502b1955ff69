// What the coordinator process tells the outside while the experiment
// runner works, shared by `morphogrid run` (with workers) and `morphogrid
// coordinator` (docs/runtime.md "Ground status and promotion events"):
//
// - publish_runner_event(): every RunnerEvent of a ground becomes a
//   GroundStatus on mg_ground_status; a finished ground's promotions
//   (already committed with its last step) become one PromotionEvent per
//   pool on mg_promotion, its creatures best first with their user-facing
//   ids (IndividualRef::id) and genomes read back from the store.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "coordinator/experiment/runner.h"
#include "coordinator/scheduler/transport.h"
#include "coordinator/store/store.h"
#include "proto/idl/messages.h"
#include "proto/status.h"

namespace mg::coordinator {

// The GroundStatus of a ground event. REQUIRES: ev.kind is not
// kExperimentFinished.
proto::GroundStatus ground_status_of(const RunnerEvent& ev);

// The promotions made by the ground instance `ground_label` of
// `experiment`, one event per pool (by pool_index), creatures by rank.
// Empty when it made none. Errors: the store's (an unknown ground label is
// kNotFound).
Result<std::vector<proto::PromotionEvent>> promotion_events(const Store& store,
                                                            std::int64_t experiment,
                                                            std::string_view ground_label);

// Publishes the ground status of `ev` and, for kGroundFinished, its
// promotion events; nothing for kExperimentFinished. Returns the first
// error (the others are still attempted).
Status publish_runner_event(CoordinatorTransport& transport, const Store& store,
                            const RunnerEvent& ev);

}  // namespace mg::coordinator
