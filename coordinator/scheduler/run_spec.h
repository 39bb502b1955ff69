// The grounds a coordinator runs until topology files exist (a later
// issue): independent Tier-1 grounds, one per task in a list, sharing the
// population, tournament count, round size and measured time. Ground i gets
// index i and the experiment seed, so its random streams are its own
// (coordinator/evolution/streams.h).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "coordinator/scheduler/ground_driver.h"
#include "proto/status.h"
#include "proto/task.h"

namespace mg::coordinator {

struct RunSpec {
  std::uint64_t seed = 1;
  std::vector<proto::TaskKind> tasks = {proto::TaskKind::kWalk, proto::TaskKind::kJump};
  int population = 12;
  std::int64_t tournaments = 24;
  int round_size = 0;          // 0: the GA's default (population / (2 * tournament size))
  double eval_seconds = 2.0;   // measured simulated seconds per evaluation
};

// "walk,jump" -> tasks. Errors name the unknown entry.
Result<std::vector<proto::TaskKind>> parse_task_list(std::string_view text);

// The spec of ground `index`. REQUIRES: index < spec.tasks.size().
GroundSpec ground_spec(const RunSpec& spec, std::size_t index);
// Every ground, created (Tier 1). Errors: an invalid spec, naming the ground.
Result<std::vector<GroundRun>> make_grounds(const RunSpec& spec);

}  // namespace mg::coordinator
