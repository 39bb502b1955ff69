// The summary `morphogrid run` prints on standard output at its end
// (docs/cli.md "run"): per experiment its status, per ground (by tier) its
// state, tournaments, evaluations, best and mean of the final population,
// every promotion (the promoted individual's user-facing id, the ground it
// came from, the pool it went into, its fitness), the experiment digest;
// then the database path and the figures written, if any.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "coordinator/store/store.h"
#include "proto/status.h"

namespace mg::cli {

// One experiment's part. Errors: the store's.
Status print_experiment_summary(const coordinator::Store& store, std::int64_t experiment, std::ostream& out);

// The closing lines: "database PATH", "figure PATH  (what)" per figure written,
// and how to draw more.
void print_summary_footer(const std::string& db_path, const std::vector<std::string>& figures, std::ostream& out);

}  // namespace mg::cli
