// The JSON documents the dashboard serves (dashboard.h), read from a
// read-only Store. Internal to coordinator/dashboard/.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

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

// /api/groups: the grouped view (ground_groups.h) of every experiment (or
// of the one given; kNotFound for an unknown id), bounded by the number of
// ground names, not of instances: {"source", "database", "experiments":
// [{"id", "name", "status", "seed", "evaluation", "note", "grounds" (the
// number of instances), "groups": [group_json], "pools" (as in
// /api/status)}], "workers" (as in /api/status)}. A group:
// {"name", "tier", "task", "vision", "source_pool", "promotion_pool",
// "instances", "states": {"waiting", "running", "finished", "failed",
// "cancelled"}, "state" (group_state), "tournaments_done",
// "tournaments_total", "evaluations" (sums over the replicas), "with_best",
// "best", "median", "best_label", "seeded", "promotions", "ground"}, where
// "ground" is the only instance's /api/status ground (with
// "best_individual") for a group of one, else null.
Result<nlohmann::json> dashboard_groups_json(const Store& store, std::optional<std::int64_t> experiment);

// /api/group: one group's replicas: {"experiment", "name", "group" (as in
// /api/groups), "replicas": [the /api/status ground of each instance, with
// "best_individual"]}. kNotFound for an unknown experiment or a name with
// no ground in it.
Result<nlohmann::json> dashboard_group_json(const Store& store, std::int64_t experiment, const std::string& name);

// /api/group-curve: the group's summary curve (group_curve over its
// replicas' stored curves): {"experiment", "name", "instances",
// "tournaments_total" (the largest of a replica), "points": [{"tournaments",
// "replicas", "valid", "best_min", "best_median", "best_max",
// "mean_median"}]}, at most kMaxGroupCurvePoints points. Errors as
// dashboard_group_json.
Result<nlohmann::json> dashboard_group_curve_json(const Store& store, std::int64_t experiment,
                                                  const std::string& name);

}  // namespace mg::coordinator
