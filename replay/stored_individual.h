// An individual as stored, with everything needed to evaluate it again
// exactly as its ground did: the genome, the ground's settings (task,
// physics, budget from the experiment's stored topology text) and its
// stored evaluations. Shared by `export` and `replay` (replay.h).
//
// Errors: an unknown individual id is kNotFound naming the id; a ground
// or experiment row that the individual refers to but the file lacks, or
// a stored topology that no longer parses, is kCorruption naming the row;
// store read failures pass through.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/evolution/ground.h"
#include "coordinator/store/store.h"
#include "proto/genome/genome.h"
#include "proto/status.h"

namespace mg::replay {

struct StoredIndividual {
  coordinator::IndividualRef ref;        // ref.id: the user-facing id
  coordinator::ExperimentRow experiment;
  coordinator::GroundRow ground;
  coordinator::GroundSpec spec;          // instance_spec of its ground
  proto::Genome genome;
  std::vector<coordinator::EvaluationRow> evaluations;  // by (step, item)
};

Result<StoredIndividual> load_stored_individual(const coordinator::Store& store, std::int64_t individual_id);

// The evaluation a replay reproduces by default: the individual's best
// valid evaluation (highest fitness, the earliest of equals); without a
// valid one its first evaluation; nullopt when it was never evaluated.
std::optional<coordinator::EvaluationRow> default_replay_evaluation(const StoredIndividual& individual);

// The first stored evaluation with environment seed `seed`, if any.
std::optional<coordinator::EvaluationRow> evaluation_with_seed(const StoredIndividual& individual,
                                                               std::uint64_t seed);

}  // namespace mg::replay
