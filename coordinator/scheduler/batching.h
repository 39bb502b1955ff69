// Cutting a round's evaluations into batches (docs/architecture.md,
// "Data flow", step 3).
//
// A round is a list of items (creatures with their environment seeds) made
// of consecutive tournaments. A batch holds whole tournaments when it can:
// tournaments are packed in order until the batch reaches its share of the
// round (the round divided into as few batches as the creature limit
// allows, evenly), or its creature or genome-byte limit. A tournament (or a
// census pass, which is one long run of items) larger than a limit is cut
// into pieces that keep its index and seed. Every item lands in exactly one
// batch, in item order.
//
// How a round is cut changes nothing in the results: each evaluation is a
// pure function of its item.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "coordinator/evolution/evaluator.h"
#include "proto/idl/messages.h"
#include "proto/status.h"

namespace mg::coordinator {

// A run of consecutive items of a round sharing one tournament.
struct ItemSpan {
  std::int64_t tournament = -1;  // tournament number; -1 for census or unknown
  std::uint64_t env_seed = 0;
  std::size_t first = 0;         // first item
  std::size_t count = 0;
};

struct BatchLimits {
  std::size_t max_creatures = 24;
  std::size_t max_bytes = proto::kTargetBatchBytes;  // genome bytes per batch
};

// The tournaments of a round as spans. `tournaments` gives them explicitly
// (from a RoundPlan: index and size, in item order); when it is empty every
// run of consecutive items with the same env_seed is one span with index -1.
// Errors: the spans do not cover the items exactly, a span's items do not
// share its seed, or the round is empty.
struct TournamentSize {
  std::int64_t index = -1;
  std::size_t size = 0;
};
Result<std::vector<ItemSpan>> round_spans(const EvalBatch& batch,
                                          std::span<const TournamentSize> tournaments);

// The batches of a round: each a list of spans. REQUIRES: limits nonzero,
// spans as returned by round_spans().
std::vector<std::vector<ItemSpan>> split_round(const EvalBatch& batch,
                                               std::span<const ItemSpan> spans,
                                               const BatchLimits& limits);

}  // namespace mg::coordinator
