// Driving Training Grounds through the runtime: every ground is a job of its
// own, so they share the workers fairly and advance concurrently. For each
// ground: plan() its next step, submit the step's evaluations as one round,
// and when the round completes apply() the results in tournament order
// (the GA's rule, coordinator/evolution/ground.h), tell the observer,
// publish the ground's status, and plan the next step, until finished().
// A round that fails (coordinator/scheduler/scheduler.h) or a plan that
// does not apply fails that ground only; the others go on.
//
// The outcome is a pure function of the ground specs and seeds: the same
// for any number of workers, any batch order, any lost or restarted worker.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "coordinator/evolution/ground.h"
#include "coordinator/scheduler/runtime.h"
#include "proto/idl/messages.h"
#include "proto/status.h"

namespace mg::coordinator {

struct GroundRun {
  std::string name;
  Ground ground;
  proto::GroundState state = proto::GroundState::kRunning;
  std::string message;  // why it failed
};

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  // After `outcome` was applied to run.ground; `results` are the step's
  // evaluations in plan item order.
  virtual void on_step(std::size_t index, const GroundRun& run, const RoundPlan& plan,
                       std::span<const proto::EvalResult> results, const StepOutcome& outcome) = 0;
};

// The ground status message for `run` (index = the run's position).
proto::GroundStatus ground_status(const GroundRun& run);

// Runs every ground until it is finished or failed. `observer` may be null.
// Errors: the runtime's (transport failure, stop requested, timeout); the
// grounds then keep the state of their last applied step.
Status run_grounds(Runtime& runtime, std::vector<GroundRun>& grounds, StepObserver* observer,
                   const RunLimits& limits);

}  // namespace mg::coordinator
