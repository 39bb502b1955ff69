// The dashboard's grouped view of an experiment (docs/dashboard.md,
// "Groups"): its ground instances grouped by ground name (one [[grounds]]
// entry of the topology: a Tier-2 setting, a Tier-1 baseline or seed
// group), each group summarised over its replicas, and a group's summary
// fitness curve over its replicas' stored curves. At study scale (hundreds
// of replicas per name) the page draws these instead of one node and one
// curve per instance. Internal to coordinator/dashboard/; pure functions
// over values, so they work for any source of the status model.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/status/status.h"
#include "coordinator/store/store.h"

namespace mg::coordinator {

// The ground states a group counts, in the order the page lists them.
inline constexpr const char* kGroundStates[] = {"waiting", "running", "finished", "failed", "cancelled"};

struct GroundGroup {
  std::string name;
  // Of the first instance (every instance of a name shares its topology
  // entry, so these agree).
  std::optional<int> tier;
  std::optional<std::string> task;
  std::optional<VisionList> vision;
  std::optional<std::string> source_pool;
  std::optional<std::string> promotion_pool;

  std::vector<std::size_t> members;     // indices into ExperimentStatus::grounds, in its order
  std::map<std::string, int> states;    // every kGroundStates key (0 when none), plus any other state seen
  std::int64_t tournaments_done = 0;    // summed over the replicas
  std::int64_t tournaments_total = 0;
  std::int64_t evaluations = 0;         // summed over the replicas that know theirs
  // Over the replicas whose population has a valid individual now
  // (GroundStatusRow::best): their number, the highest best and the median.
  int with_best = 0;
  std::optional<double> best;
  std::optional<double> median;
  std::string best_label;  // the replica with the highest best ("" when none)
  int seeded = 0;          // replicas that know the individual they were seeded from
  int promotions = 0;      // promotions made by its replicas (into any pool)
};

// The median of `values` (the mean of the two middle ones for an even
// count); nullopt for none.
std::optional<double> median_of(std::vector<double> values);

// One state for a whole group, for its colour: "running" when any replica
// runs, else "waiting" when any waits, else "failed", else "cancelled",
// else "finished" (so a group is finished only when every replica is).
std::string group_state(const GroundGroup& group);

// The experiment's grounds grouped by name, groups in the order of their
// first instance (the topology's order for a database).
std::vector<GroundGroup> group_grounds(const ExperimentStatus& experiment);

// A point of a group's summary curve: over the replicas with a stored
// point at `tournaments`, how many there are, and over those with a valid
// individual then, the lowest, median and highest best and the median of
// their means.
struct GroupCurvePoint {
  std::int64_t tournaments = 0;
  int replicas = 0;  // replicas with a point here
  int valid = 0;     // of them, with a valid best
  std::optional<double> best_min;
  std::optional<double> best_median;
  std::optional<double> best_max;
  std::optional<double> mean_median;
};

// The most points a group curve has (group_curve thins longer ones).
inline constexpr std::size_t kMaxGroupCurvePoints = 400;

// The summary curve of `curves` (one per replica, each by tournaments, as
// Store::fitness_curve returns them) at every tournaments value that some
// replica has; when there are more than `max_points` (>= 2) such values,
// `max_points` of them evenly spaced, the first and the last included.
// Replicas of one ground name share a schedule, so each point summarises
// every replica that has got that far.
std::vector<GroupCurvePoint> group_curve(const std::vector<std::vector<CurvePoint>>& curves,
                                         std::size_t max_points = kMaxGroupCurvePoints);

}  // namespace mg::coordinator
