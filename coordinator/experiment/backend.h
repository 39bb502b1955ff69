// How the experiment runner gets evaluations done: an asynchronous backend.
// The runner submits one ground's step (a RoundPlan) under a key and later
// collects completed batches, in any order; it never has more than one step
// of a ground outstanding, and applies each ground's results in plan order.
//
// Implementations: InProcessBackend (below) over an Evaluator in this
// process; the distributed runtime provides one over its scheduler.
//
// Contract for implementations:
// - every submitted key is returned by collect() exactly once, unless
//   discarded first; results are one per plan item, in item order, each a
//   pure function of the item (evaluator.h), so where and when a batch ran
//   never changes the outcome;
// - a BatchDone with a non-ok `results` means that batch could not be
//   evaluated (the runner may submit it again); an error from collect()
//   means the backend itself is gone.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/evolution/evaluator.h"
#include "coordinator/evolution/ground.h"
#include "proto/eval_result.h"
#include "proto/status.h"

namespace mg::coordinator {

struct BatchDone {
  std::uint64_t key = 0;
  Result<std::vector<proto::EvalResult>> results = Status::internal("not evaluated");
  // Who evaluated it: worker ids (proto/worker_name.h), in any order
  // (metadata, never part of the digest; empty: none named).
  std::vector<std::string> workers;
};

class EvalBackend {
 public:
  virtual ~EvalBackend() = default;
  // How many more steps the backend takes now; 0: collect first.
  virtual std::size_t free_slots() const = 0;
  // Hands over a step; the backend keeps what it needs, and may move the
  // genome bytes out of plan.batch.items (take_batch) rather than copy
  // them: the runner keeps the rest of the plan (ids, slots, seeds) for
  // Ground::apply, which needs no genome. Errors: the backend cannot take
  // it (nothing was queued).
  virtual Status submit(std::uint64_t key, RoundPlan& plan) = 0;
  // The steps completed since the last call; waits at most `max_wait` for
  // the first one when none is ready (an empty vector then).
  virtual Result<std::vector<BatchDone>> collect(std::chrono::milliseconds max_wait) = 0;
  // Forgets a submitted step; it is never returned.
  virtual void discard(std::uint64_t key) = 0;
  // How it evaluates: what the runner records in a new experiment and
  // requires of an experiment it continues.
  virtual EvaluationMode evaluation() const { return EvaluationMode::kPhysics; }
};

// plan.batch with its genome bytes moved out of the plan (left empty there)
// and everything else copied.
inline EvalBatch take_batch(RoundPlan& plan) {
  EvalBatch batch;
  batch.task = plan.batch.task;
  batch.physics = plan.batch.physics;
  batch.budget = plan.batch.budget;
  batch.items.reserve(plan.batch.items.size());
  for (EvalItem& item : plan.batch.items) batch.items.push_back({std::move(item.genome), item.env_seed});
  return batch;
}

// Evaluates in this process with an Evaluator, one step per collect() call
// in submission order (collect does the work, so it may take longer than
// max_wait). `capacity` steps may wait at once.
//
// Thread rules: one thread; the Evaluator's own rules apply.
class InProcessBackend : public EvalBackend {
 public:
  // REQUIRES: `evaluator` outlives the backend; capacity >= 1.
  InProcessBackend(Evaluator& evaluator, std::string worker_name, std::size_t capacity = 1);

  std::size_t free_slots() const override;
  Status submit(std::uint64_t key, RoundPlan& plan) override;
  Result<std::vector<BatchDone>> collect(std::chrono::milliseconds max_wait) override;
  void discard(std::uint64_t key) override;

  std::uint64_t evaluations() const { return evaluations_; }

 private:
  Evaluator& evaluator_;
  std::string worker_;
  std::size_t capacity_;
  std::deque<std::pair<std::uint64_t, EvalBatch>> queue_;
  std::uint64_t evaluations_ = 0;
};

}  // namespace mg::coordinator
