#include "coordinator/scheduler/runtime_evaluator.h"

#include <optional>
#include <utility>

namespace mg::coordinator {

RuntimeEvaluator::RuntimeEvaluator(Runtime& runtime, std::string name, RunLimits limits)
    : runtime_(runtime), job_(runtime.scheduler().add_job(std::move(name))), limits_(limits) {}

RuntimeEvaluator::~RuntimeEvaluator() { runtime_.scheduler().cancel_job(job_); }

Result<std::vector<proto::EvalResult>> RuntimeEvaluator::evaluate(const EvalBatch& batch) {
  if (batch.items.empty()) return std::vector<proto::EvalResult>{};
  RoundWork work;
  work.round = calls_++;
  work.batch = batch;
  std::optional<Result<std::vector<proto::EvalResult>>> outcome;
  MG_RETURN_IF_ERROR(runtime_.scheduler().submit(
      job_, std::move(work),
      [&outcome](RoundOutcome r) { outcome.emplace(std::move(r.results)); }));
  const Status s = runtime_.run_until([&] { return outcome.has_value(); }, limits_);
  if (!s.is_ok()) {
    // The callback points at this frame: drop the round before returning.
    runtime_.scheduler().cancel_job(job_);
    job_ = runtime_.scheduler().add_job("evaluator");
    return s;
  }
  return std::move(*outcome);
}

}  // namespace mg::coordinator
