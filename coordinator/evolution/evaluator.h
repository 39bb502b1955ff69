// The coordinator's view of evaluation: a batch of creatures in, one
// EvalResult per creature out. The GA (ground.h) depends only on this
// interface; `cli` wires it to the worker library for in-process runs
// (cli/local_evaluator.h) and the distributed runtime implements it over
// DDS. The coordinator never includes worker/.
//
// Contract for implementations:
// - evaluate() returns exactly batch.items.size() results, result i for
//   item i, whatever order the evaluations finish in;
// - each result is a pure function of (item.genome, batch.task,
//   batch.physics, item.env_seed, batch.budget), so the GA's outcome never
//   depends on where or when an item was evaluated;
// - a creature that fails (bad genome, explosion) is an invalid result,
//   not an error; a non-ok Status means the batch could not be evaluated at
//   all (transport down, worker pool gone) and leaves the GA unchanged.
#pragma once

#include <cstdint>
#include <vector>

#include "proto/eval_result.h"
#include "proto/genome/limits.h"
#include "proto/status.h"
#include "proto/task.h"

namespace mg::coordinator {

struct EvalItem {
  std::vector<std::uint8_t> genome;  // proto::encode_genome bytes
  std::uint64_t env_seed = 0;
};

struct EvalBatch {
  proto::TaskSpec task;
  proto::PhysicsSettings physics;
  proto::GenomeBudget budget;
  std::vector<EvalItem> items;
};

class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual Result<std::vector<proto::EvalResult>> evaluate(const EvalBatch& batch) = 0;
};

}  // namespace mg::coordinator
