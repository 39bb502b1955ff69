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
#include <optional>
#include <string_view>
#include <vector>

#include "proto/eval_result.h"
#include "proto/genome/limits.h"
#include "proto/status.h"
#include "proto/task.h"

namespace mg::coordinator {

// How creatures are evaluated. kPhysics: the simulation (the study's
// fitness). kStandIn: the benchmark stand-in of `--bench-stand-in`, a
// fitness hashed from genome and seed with no physics at all, for
// measuring the runtime only; its results mean nothing. An experiment
// records its mode (experiments.evaluation, docs/schema.md) and is only
// ever continued in it.
enum class EvaluationMode : std::uint8_t { kPhysics = 0, kStandIn = 1 };

// "physics", "stand_in": the stored and printed names.
constexpr std::string_view evaluation_mode_name(EvaluationMode m) {
  return m == EvaluationMode::kStandIn ? "stand_in" : "physics";
}
// The inverse of evaluation_mode_name; empty for any other text.
constexpr std::optional<EvaluationMode> parse_evaluation_mode(std::string_view name) {
  if (name == "physics") return EvaluationMode::kPhysics;
  if (name == "stand_in") return EvaluationMode::kStandIn;
  return std::nullopt;
}

// The note every view of a stand-in experiment shows (status, plot,
// digest, dashboard).
inline constexpr std::string_view kStandInNote =
    "BENCHMARK STAND-IN run: fitness is a hash of genome and seed, not physics; the results mean nothing";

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
