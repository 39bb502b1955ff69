// The JSON documents the dashboard serves (dashboard.h), read from a
// read-only Store. Internal to coordinator/dashboard/.
#pragma once

#include <cstdint>
#include <optional>

#include <nlohmann/json.hpp>

#include "coordinator/store/store.h"
#include "proto/status.h"

namespace mg::coordinator {

// /api/status: status_json(status_from_store(...)) (coordinator/status/status.h)
// of every experiment (or of the one given;
// kNotFound for an unknown id) with the store's workers. Each ground also
// carries "best_individual": the user-facing id (IndividualRef::id) of its
// best valid evaluation so far, or null.
Result<nlohmann::json> dashboard_status_json(const Store& store, std::optional<std::int64_t> experiment);

// /api/curve: {"ground": id, "label": ..., "points": [{"tournaments",
// "evaluated", "valid", "best", "mean"}]}; kNotFound for an unknown ground.
Result<nlohmann::json> dashboard_curve_json(const Store& store, std::int64_t ground_id);

}  // namespace mg::coordinator
