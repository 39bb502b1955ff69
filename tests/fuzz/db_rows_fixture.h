// What fuzz_db_rows resumes a decoded snapshot with, shared with the seed
// corpus generator (make_seeds.cc) so that the snapshot seeds are states
// such a ground really reaches.
#pragma once

#include <cstddef>
#include <vector>

#include "coordinator/evolution/evaluator.h"
#include "coordinator/evolution/ground.h"
#include "proto/genome/random_genome.h"
#include "proto/rng.h"

namespace mg::fuzz {

// The first byte of a db_rows input: which column's decoder gets the rest.
enum class Column : std::uint8_t {
  kGaState = 0,    // decode_state
  kSnapshot,       // ground_states.state: decode_snapshot, then Ground::resume
  kGenome,         // individuals.genome: decode_genome
  kWorkers,        // rounds.worker: decode_worker_list
  kVision,         // grounds.vision: parse_vision_list
  kEvaluation,     // experiments.evaluation: parse_evaluation_mode
  kCount,
};

// Valid results whose fitness comes from the genome bytes and the seed.
class RowEvaluator : public coordinator::Evaluator {
 public:
  Result<std::vector<proto::EvalResult>> evaluate(const coordinator::EvalBatch& batch) override {
    std::vector<proto::EvalResult> out;
    for (const coordinator::EvalItem& item : batch.items) {
      proto::EvalResult r;
      r.valid = true;
      r.fitness = static_cast<double>((item.genome.size() * 31 + item.env_seed) % 1000) / 1000.0;
      r.steps = 1;
      out.push_back(r);
    }
    return out;
  }
};

// A small ground of `population` slots, so a step costs little.
inline coordinator::GroundSpec resume_spec(std::size_t population) {
  coordinator::GroundSpec spec;
  spec.experiment_seed = 7;
  spec.ground = 0;
  spec.population = static_cast<int>(population);
  spec.tournament_size = 2;
  spec.tournaments = 6;
  spec.task.eval_seconds = 1.0;
  return spec;
}

// A few valid genomes, made once: the store fills a snapshot's genomes from
// its individuals table, and making one per slot would cost more than the
// rest of an input.
inline const std::vector<proto::Genome>& row_genomes() {
  static const std::vector<proto::Genome> genomes = [] {
    Rng rng(1);
    std::vector<proto::Genome> out;
    for (int i = 0; i < 4; ++i) out.push_back(proto::random_genome(rng));
    return out;
  }();
  return genomes;
}

}  // namespace mg::fuzz
