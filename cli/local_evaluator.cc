#include "cli/local_evaluator.h"

#include "worker/eval/evaluate.h"

namespace mg::cli {

Result<std::vector<proto::EvalResult>> LocalEvaluator::evaluate(const coordinator::EvalBatch& batch) {
  std::vector<proto::EvalResult> results;
  results.reserve(batch.items.size());
  for (const coordinator::EvalItem& item : batch.items) {
    results.push_back(worker::evaluate_encoded(item.genome, batch.task, batch.physics, item.env_seed,
                                               batch.budget));
    ++evaluations_;
  }
  return results;
}

}  // namespace mg::cli
