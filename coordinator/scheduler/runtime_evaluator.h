// The GA's synchronous Evaluator interface (coordinator/evolution/
// evaluator.h) over the distributed runtime: evaluate() submits the batch
// as one round of its own job and turns the runtime until the round is
// back. For code that drives a ground with Ground::step(); the coordinator
// itself runs many grounds at once through the experiment runner and
// RuntimeBackend (runtime_backend.h).
//
// The batch's tournaments are recovered as runs of equal environment seed
// (batching.h), so work is cut at tournament boundaries as with a plan.
#pragma once

#include <string>
#include <vector>

#include "coordinator/evolution/evaluator.h"
#include "coordinator/scheduler/runtime.h"

namespace mg::coordinator {

class RuntimeEvaluator : public Evaluator {
 public:
  // REQUIRES: `runtime` outlives the evaluator.
  RuntimeEvaluator(Runtime& runtime, std::string name, RunLimits limits = {});
  ~RuntimeEvaluator() override;
  RuntimeEvaluator(const RuntimeEvaluator&) = delete;
  RuntimeEvaluator& operator=(const RuntimeEvaluator&) = delete;

  // Errors: the round failed (scheduler.h), or the runtime stopped, timed
  // out or lost its transport; then no result is returned.
  Result<std::vector<proto::EvalResult>> evaluate(const EvalBatch& batch) override;

 private:
  Runtime& runtime_;
  JobId job_;
  RunLimits limits_;
  std::int64_t calls_ = 0;
};

}  // namespace mg::coordinator
