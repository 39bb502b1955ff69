// Shared helpers for the evolution tests: independent budget checks and a
// deterministic fake Evaluator.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "coordinator/evolution/evaluator.h"
#include "proto/genome/binary_codec.h"
#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/genome/random_genome.h"
#include "proto/genome/unroll.h"
#include "proto/genome/validate.h"

namespace mg::coordinator::testing {

// encode_genome(g) in upper-case hex, as SQLite's hex() prints a blob.
inline std::string encoded_hex(const proto::Genome& g) {
  constexpr char kDigits[] = "0123456789ABCDEF";
  std::string hex;
  for (std::uint8_t b : proto::encode_genome(g)) {
    hex += kDigits[b >> 4];
    hex += kDigits[b & 0xF];
  }
  return hex;
}

// Validation plus the budgets re-checked here after unrolling, so a test
// does not rest on validate_genome() alone. Empty string: all fine.
inline std::string budget_problem(const proto::Genome& g, const proto::GenomeBudget& b) {
  const Status s = proto::validate_genome(g, b);
  if (!s.is_ok()) return s.to_string();
  if (static_cast<int>(g.nodes.size()) > b.max_nodes) return "too many nodes";
  auto parts = proto::unroll(g, b.max_parts);
  if (!parts.ok()) return parts.status().to_string();
  if (static_cast<int>(parts->size()) > b.max_parts) return "too many parts";
  long long neurons = static_cast<long long>(g.global.neurons.size());
  for (const auto& p : *parts) neurons += static_cast<long long>(g.nodes[static_cast<std::size_t>(p.node)].brain.neurons.size());
  if (neurons > b.max_total_neurons) return "too many neurons after unrolling";
  for (const auto& n : g.nodes) {
    if (static_cast<int>(n.links.size()) > b.max_links_per_node) return "too many links";
    if (static_cast<int>(n.brain.neurons.size()) > b.max_neurons_per_node) return "too many neurons";
    if (static_cast<int>(n.brain.links.size()) > b.max_links_per_subnetwork) return "too many neural links";
  }
  return "";
}

// A deterministic stand-in for the worker: fitness grows with the number of
// unrolled parts and the sum of neural weights, plus a small term from the
// environment seed; genomes whose bytes hash to 0 mod 13 are "explosions"
// (invalid). Counts the items it evaluated.
class FakeEvaluator : public Evaluator {
 public:
  // Evaluates sub-batches of `chunk` items, last chunk first (chunk 0: in
  // order), to show that the GA does not depend on evaluation order.
  explicit FakeEvaluator(std::size_t chunk = 0) : chunk_(chunk) {}

  static proto::EvalResult score(const EvalItem& item, const proto::GenomeBudget& budget) {
    proto::EvalResult r;
    auto g = proto::decode_and_validate_genome(item.genome, budget);
    if (!g.ok()) {
      r.failure = proto::Failure::kInvalidGenome;
      return r;
    }
    std::uint64_t h = 1469598103934665603ULL;
    for (std::uint8_t b : item.genome) h = (h ^ b) * 1099511628211ULL;
    if (h % 13 == 0) {
      r.failure = proto::Failure::kJointExplosion;
      return r;
    }
    auto parts = proto::unroll(*g, budget.max_parts);
    double w = 0.0;
    for (const auto& n : g->nodes) {
      for (const auto& l : n.brain.links) w += l.weight;
    }
    r.valid = true;
    r.fitness = static_cast<double>(parts->size()) + 0.05 * w +
                static_cast<double>(item.env_seed % 1000) * 1e-4;
    return r;
  }

  Result<std::vector<proto::EvalResult>> evaluate(const EvalBatch& batch) override {
    std::vector<proto::EvalResult> out(batch.items.size());
    const std::size_t n = batch.items.size();
    const std::size_t chunk = chunk_ == 0 ? (n == 0 ? 1 : n) : chunk_;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    for (std::size_t c = chunks; c-- > 0;) {
      for (std::size_t i = c * chunk; i < std::min(n, (c + 1) * chunk); ++i) {
        out[i] = score(batch.items[i], batch.budget);
        ++evaluations;
      }
    }
    return out;
  }

  std::size_t evaluations = 0;

 private:
  std::size_t chunk_;
};

}  // namespace mg::coordinator::testing
