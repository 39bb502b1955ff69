// The in-process Evaluator: evaluates a batch one creature at a time with
// the worker library (worker::evaluate_encoded), in item order. Used by
// `evolve` and tests; the distributed runtime provides another Evaluator.
//
// Thread rules: one LocalEvaluator per thread, and one evaluating thread per
// process (QuickStep worlds reset ODE's process-global seed, evaluate.h).
#pragma once

#include <cstdint>
#include <vector>

#include "coordinator/evolution/evaluator.h"

namespace mg::cli {

class LocalEvaluator : public coordinator::Evaluator {
 public:
  Result<std::vector<proto::EvalResult>> evaluate(const coordinator::EvalBatch& batch) override;
  std::uint64_t evaluations() const { return evaluations_; }

 private:
  std::uint64_t evaluations_ = 0;
};

}  // namespace mg::cli
