#include "coordinator/scheduler/batching.h"

#include <string>

#include "proto/assert.h"

namespace mg::coordinator {

Result<std::vector<ItemSpan>> round_spans(const EvalBatch& batch,
                                          std::span<const TournamentSize> tournaments) {
  const std::size_t n = batch.items.size();
  if (n == 0) return Status::invalid_argument("round: no items");
  std::vector<ItemSpan> spans;
  if (tournaments.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      if (spans.empty() || spans.back().env_seed != batch.items[i].env_seed) {
        spans.push_back({-1, batch.items[i].env_seed, i, 0});
      }
      ++spans.back().count;
    }
    return spans;
  }
  std::size_t first = 0;
  for (std::size_t t = 0; t < tournaments.size(); ++t) {
    const TournamentSize& ts = tournaments[t];
    const std::string path = "round.tournaments[" + std::to_string(t) + "]";
    if (ts.size == 0 || first + ts.size > n) {
      return Status::invalid_argument(path + ": " + std::to_string(ts.size) +
                                      " items do not fit the round's " + std::to_string(n));
    }
    const std::uint64_t seed = batch.items[first].env_seed;
    for (std::size_t i = first; i < first + ts.size; ++i) {
      if (batch.items[i].env_seed != seed) {
        return Status::invalid_argument(path + ": item " + std::to_string(i) +
                                        " has another environment seed than its tournament");
      }
    }
    spans.push_back({ts.index, seed, first, ts.size});
    first += ts.size;
  }
  if (first != n) {
    return Status::invalid_argument("round.tournaments: cover " + std::to_string(first) + " of " +
                                    std::to_string(n) + " items");
  }
  return spans;
}

std::vector<std::vector<ItemSpan>> split_round(const EvalBatch& batch,
                                               std::span<const ItemSpan> spans,
                                               const BatchLimits& limits) {
  MG_ASSERT(limits.max_creatures > 0 && limits.max_bytes > 0, "split_round: zero limit");
  // Pieces: spans cut so that none exceeds a limit on its own.
  std::vector<ItemSpan> pieces;
  std::vector<std::size_t> piece_bytes;
  std::size_t total = 0;
  for (const ItemSpan& s : spans) {
    ItemSpan cur{s.tournament, s.env_seed, s.first, 0};
    std::size_t bytes = 0;
    for (std::size_t i = s.first; i < s.first + s.count; ++i) {
      const std::size_t b = batch.items[i].genome.size();
      if (cur.count > 0 && (cur.count + 1 > limits.max_creatures || bytes + b > limits.max_bytes)) {
        pieces.push_back(cur);
        piece_bytes.push_back(bytes);
        cur = {s.tournament, s.env_seed, i, 0};
        bytes = 0;
      }
      ++cur.count;
      bytes += b;
    }
    pieces.push_back(cur);
    piece_bytes.push_back(bytes);
    total += s.count;
  }
  // Each batch's share: the round over the fewest batches the limit allows.
  const std::size_t batches = (total + limits.max_creatures - 1) / limits.max_creatures;
  const std::size_t share = (total + batches - 1) / batches;

  std::vector<std::vector<ItemSpan>> out;
  std::size_t count = 0;
  std::size_t bytes = 0;
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const bool over = count + pieces[p].count > share || bytes + piece_bytes[p] > limits.max_bytes;
    if (out.empty() || (count > 0 && over)) {
      out.emplace_back();
      count = 0;
      bytes = 0;
    }
    out.back().push_back(pieces[p]);
    count += pieces[p].count;
    bytes += piece_bytes[p];
  }
  return out;
}

}  // namespace mg::coordinator
