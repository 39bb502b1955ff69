// An experiment's topology (docs/model.md, "Tiers"): Training Grounds, the
// seed pools that connect them, promotion rules and replicas, parsed from a
// TOML file (docs/topology.md) and validated completely before anything is
// stored.
//
// Errors: every problem is a Status (kInvalidArgument) whose message reads
//   "<file>:<line>:<column>: <key.path>: <message>"
// e.g. "smoke.toml:14:14: grounds[0].population: must be at least 3, got 1".
// The position is the offending value's (for a missing key: its table's
// header; for a syntax error: where the TOML parser stopped, with the key
// path "toml"). Checked: syntax, unknown keys, types, ranges, names
// (unique, [A-Za-z0-9_-]), references to undeclared pools, a pool nobody
// fills, a cycle ground -> pool -> ground, a Tier-1 ground with a pool
// source, a Tier-2 ground without one, and GroundSpec consistency
// (validate_spec).
//
// Seeds (docs/architecture.md, "Determinism contract"): a ground instance
// (ground g, replica r) evolves with
//   instance seed  = Rng::derive(experiment seed, "replica", {g, r})
//   GroundSpec     { experiment_seed = instance seed, ground = g }
//   seed choice    = Rng::derive(instance seed, "seed-choice")  (Tier 2)
// so replicas differ and nothing depends on other experiments or on time.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "coordinator/evolution/ground.h"
#include "proto/status.h"

namespace mg::coordinator {

// Where a definition was written, for messages after parsing.
struct SourcePos {
  int line = 0;
  int column = 0;
};

struct PoolDef {
  std::string name;
  // 0: the pool is ready when every ground filling it has finished. N > 0:
  // ready as soon as the fillers, taken in declaration order (ground, then
  // replica), have all finished up to the first point where their
  // promotions reach N members; consumers draw from exactly those members.
  // Either way the draw is independent of finishing order.
  int min_members = 0;
  SourcePos pos;
};

struct PromotionRule {
  std::string pool;                 // empty: the ground promotes nothing
  std::optional<int> best;          // at most this many, best first
  std::optional<double> threshold;  // only individuals with fitness >= threshold
};

struct GroundDef {
  std::string name;
  int index = 0;               // declaration order in the file
  int tier = 1;
  int replicas = 1;
  std::string source_pool;     // empty: random genotypes (Tier 1)
  // source.paired: replica r starts from the member replica r of every
  // other paired ground of the same pool starts from (seed_draw_seed).
  bool paired = false;
  PromotionRule promotion;
  // Everything but experiment_seed and ground, which instance_spec() fills.
  GroundSpec spec;
  SourcePos pos;
};

struct Topology {
  std::string file;            // as named in messages
  std::string text;            // the TOML source, stored with the experiment
  std::string name;
  std::uint64_t seed = 0;
  std::string description;
  std::vector<PoolDef> pools;
  std::vector<GroundDef> grounds;

  const PoolDef* find_pool(std::string_view pool) const;
};

// Parses and validates a whole topology; `file` names it in messages.
Result<Topology> parse_topology(std::string_view text, std::string_view file);
// Reads `path` and parses it (the file name in messages is `path`).
// Errors: the file cannot be read (kIoError), or parse_topology's.
Result<Topology> load_topology_file(const std::string& path);

// One evolutionary run: a ground definition and a replica number.
struct GroundInstance {
  int ground = 0;             // index into Topology::grounds
  int replica = 0;            // 0 .. replicas-1
  std::uint64_t seed = 0;     // instance seed (above)
  std::string label;          // "name" when the ground has one replica, else "name#r"
};

// Every instance in (ground, replica) order; this order is also the order in
// which pool fillers are taken (PoolDef::min_members) and the digest walks.
std::vector<GroundInstance> expand_instances(const Topology& topology);
std::uint64_t instance_seed(std::uint64_t experiment_seed, int ground, int replica);
std::uint64_t seed_choice_key(std::uint64_t instance_seed);
// The seed a Tier-2 instance's draw from its pool derives from
// (choose_seed_member): its instance seed; for a paired ground (source.paired)
// one seed per pool and replica number, Rng::derive(experiment seed,
// "paired-seed", {pool index, replica}), so replica r of every paired ground
// of a pool draws the same member. REQUIRES: the instance's ground has a
// source pool of `topology`.
std::uint64_t seed_draw_seed(const Topology& topology, const GroundInstance& instance);
// The GroundSpec an instance runs with. REQUIRES: instance from expand_instances(topology).
GroundSpec instance_spec(const Topology& topology, const GroundInstance& instance);

// Limits the parser enforces (docs/topology.md).
inline constexpr int kMaxReplicas = 10000;
inline constexpr int kMaxGroundInstances = 100000;
inline constexpr std::int64_t kMaxTournaments = 1000000000;
inline constexpr std::size_t kMaxNameLength = 64;

}  // namespace mg::coordinator
