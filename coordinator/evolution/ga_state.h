// The whole changing state of one Training Ground's GA, as a plain struct
// with deterministic binary serialisations, so a restarted coordinator
// continues bit-identically: encode_state() is complete (genomes
// included); encode_snapshot() (below) leaves out what the store keeps
// once per individual, and is what the store writes after every step.
//
// There is no live random generator in the state: every random draw of a
// ground comes from a stream derived from (ground_key, counter, purpose)
// (streams.h), so the key and the counters below are the complete RNG state.
//
// Serialised layout (little-endian): magic "MGGA", format version u8, then
// the fields in declaration order; genomes as u32 length + encode_genome()
// bytes; doubles as IEEE-754 bits. decode_state() never reads past its input
// and reports truncation, bad magic/version, unknown enum values and
// undecodable genomes as Status::Code::kCorruption with the byte offset;
// it does not validate genomes against a budget (Ground::resume does).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "coordinator/evolution/offspring.h"
#include "proto/digest.h"
#include "proto/genome/genome.h"
#include "proto/status.h"

namespace mg::coordinator {

inline constexpr std::uint8_t kGaStateFormatVersion = 1;

struct Lineage {
  std::uint64_t parent_a = 0;           // id of the first parent, 0 for none
  std::uint64_t parent_b = 0;           // id of the second parent (crossover, graft), 0 for none
  Operator op = Operator::kRandom;
  std::int64_t birth_tournament = -1;   // tournament that made it; -1: initial population or census
  friend bool operator==(const Lineage&, const Lineage&) = default;
};

struct Individual {
  std::uint64_t id = 0;                // unique within the ground, from 1, in birth order
  proto::Genome genome;
  bool evaluated = false;              // has a fitness (census or a tournament)
  bool valid = false;                  // its latest evaluation was valid
  double fitness = 0.0;                // latest fitness (0 when invalid or not evaluated)
  std::int64_t evaluated_in = -1;      // tournament of the latest evaluation, -1 census
  Lineage lineage;
  friend bool operator==(const Individual&, const Individual&) = default;
};

enum class Phase : std::uint8_t {
  kCensus = 0,    // initial population being evaluated (and topped up)
  kEvolving = 1,  // tournament rounds
};

struct GaState {
  std::uint64_t ground_key = 0;  // Rng key of the ground (streams.h)
  int tier = 1;                  // 1: from random genotypes; 2: clones of a seed
  Phase phase = Phase::kCensus;
  int census_passes = 0;         // census evaluation passes applied
  std::int64_t rounds = 0;       // tournament rounds applied
  std::int64_t tournaments = 0;  // tournaments applied
  std::uint64_t next_id = 1;
  std::vector<Individual> population;  // by slot; a slot's occupant changes when it loses
  friend bool operator==(const GaState&, const GaState&) = default;
};

std::vector<std::uint8_t> encode_state(const GaState& state);
Result<GaState> decode_state(std::span<const std::uint8_t> bytes);

// The per-step snapshot the store keeps (docs/schema.md, ground_states):
// the GaState without genomes and lineages, which the store holds once per
// individual (its individuals table), so a step's snapshot costs 26 bytes
// per slot instead of a genome each.
//
// Layout (little-endian): magic "MGGS", format version u8
// (kGaSnapshotFormatVersion), ground_key u64, tier u8, phase u8,
// census_passes u32, rounds i64, tournaments i64, next_id u64, population
// size u32, then per slot: id u64, evaluated u8, valid u8, fitness (IEEE-754
// bits) u64, evaluated_in i64.
//
// decode_snapshot() returns a GaState whose individuals have empty genomes
// and default lineages, for the caller to fill in; its errors are those of
// decode_state() (kCorruption with the byte offset).
inline constexpr std::uint8_t kGaSnapshotFormatVersion = 1;
std::vector<std::uint8_t> encode_snapshot(const GaState& state);
Result<GaState> decode_snapshot(std::span<const std::uint8_t> bytes);

// Digest128 over the population in id order: per individual its id,
// encoded genome, evaluated and valid flags and the fitness bits.
Digest128 population_digest(const GaState& state);

// Best and mean fitness over the individuals that are evaluated and valid.
struct PopulationStats {
  int evaluated = 0;
  int valid = 0;      // the count the best and mean are taken over
  double best = 0.0;  // 0 when valid == 0
  double mean = 0.0;  // 0 when valid == 0
  friend bool operator==(const PopulationStats&, const PopulationStats&) = default;
};
PopulationStats population_stats(const GaState& state);

}  // namespace mg::coordinator
