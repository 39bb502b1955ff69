// The scientific content of a run, hashed as it happens: for every applied
// step of every ground, each evaluation (individual id, slot, validity,
// fitness bits, failure, steps, bodies, final state digest), each
// tournament record (ranking, loser, offspring, operator) and every birth,
// then the population digest after the step. Until the store exists this
// is what "same digest" means for a run: two runs of the same grounds have
// equal digests only if their fitness histories are bit-identical.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "coordinator/scheduler/ground_driver.h"
#include "proto/digest.h"

namespace mg::coordinator {

class RunHistory : public StepObserver {
 public:
  explicit RunHistory(std::size_t grounds);

  void on_step(std::size_t index, const GroundRun& run, const RoundPlan& plan,
               std::span<const proto::EvalResult> results, const StepOutcome& outcome) override;

  // REQUIRES: index < grounds.
  Digest128 ground_digest(std::size_t index) const;
  // Over every ground's history, its final state (finished or failed) and
  // final population digest. REQUIRES: grounds.size() as constructed.
  Digest128 run_digest(const std::vector<GroundRun>& grounds) const;

  std::uint64_t evaluations() const { return evaluations_; }
  std::uint64_t steps() const { return steps_; }  // physics steps of all evaluations

 private:
  std::vector<std::unique_ptr<Digest>> digests_;
  std::uint64_t evaluations_ = 0;
  std::uint64_t steps_ = 0;
};

}  // namespace mg::coordinator
