// Watching an evaluation step by step: the replay command records every
// body's trajectory through this interface, and tests use it to read the
// brain's inputs and outputs and to inject faults.
//
// evaluate_observed() runs exactly the evaluation of evaluate() (same
// result, bit for bit, for an observer that does not touch the world) and
// calls the observer at these points, in this order:
//   on_trial_start         before each light trial (trial 0 .. K-1; once,
//                          trial 0 of 1, for every other task); each trial
//                          builds its own world, so the calls below up to
//                          on_trial_end repeat per trial
//   on_world_created       once per trial, before its first physics step
//   before_physics_step    before every physics step (settling and measurement)
//   after_physics_step     after every physics step that succeeded and passed
//                          the guards
//   on_measurement_start   once, when settling has ended (not when it failed)
//   on_control_step        after each control step's brain update, before its
//                          physics steps
//   on_trial_end           after each trial that was simulated, with that
//                          trial's own result (fitness: the trial's score)
//   on_finish              once, with the evaluation's result (the mean over
//                          the trials; also for a failed creature; `world`
//                          is the last trial's, null when no world was built)
//
// A trial that fails ends the evaluation: later trials are not run.
//
// before_physics_step receives the world mutably: a test may overwrite
// body velocities or provoke an ODE error there. An observer that does so
// changes the evaluation; replay and tracing observers must only read.
//
// Thread rules: callbacks run on the evaluating thread; views are valid
// only during the call.
#pragma once

#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "proto/eval_result.h"
#include "proto/genome/genome.h"
#include "proto/genome/limits.h"
#include "proto/task.h"
#include "worker/phenotype/phenotype.h"
#include "worker/physics/world.h"

namespace mg::worker {

enum class EvalPhase : std::uint8_t { kSettle, kMeasure };

struct MeasurementStart {
  std::int64_t settle_steps = 0;
  Eigen::Vector3d settled_root_position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d settled_root_rotation = Eigen::Matrix3d::Identity();
  bool has_light = false;
  Eigen::Vector3d light_position = Eigen::Vector3d::Zero();  // when has_light
};

struct ControlStepView {
  std::int64_t index = 0;                    // 1-based control step of the measurement
  std::span<const double> joint_sensors;     // per part, in [-1, 1] (root: 0)
  double sva = 0.0, svd = 0.0, svaz = 0.0;   // vision inputs given to the brain (0 without a light)
  bool has_light = false;
  Eigen::Vector3d light_position = Eigen::Vector3d::Zero();
  bool light_relocated = false;              // this step moved the light
  std::span<const double> effectors;         // per part: the effector neuron's output
  std::span<const double> brain_outputs;     // every neuron's output after the update
};

class EvalObserver {
 public:
  virtual ~EvalObserver() = default;
  virtual void on_trial_start(int /*trial*/, int /*trials*/) {}
  virtual void on_world_created(const Phenotype& /*phenotype*/, const World& /*world*/) {}
  virtual void before_physics_step(EvalPhase /*phase*/, World& /*world*/) {}
  virtual void after_physics_step(EvalPhase /*phase*/, const World& /*world*/) {}
  virtual void on_measurement_start(const MeasurementStart& /*start*/, const World& /*world*/) {}
  virtual void on_control_step(const ControlStepView& /*view*/, const World& /*world*/) {}
  virtual void on_trial_end(int /*trial*/, const proto::EvalResult& /*trial_result*/) {}
  virtual void on_finish(const proto::EvalResult& /*result*/, const World* /*world*/) {}
};

// evaluate() (evaluate.h) with an observer.
proto::EvalResult evaluate_observed(const proto::Genome& genome, const proto::TaskSpec& task,
                                    const proto::PhysicsSettings& physics, std::uint64_t env_seed,
                                    const proto::GenomeBudget& budget, EvalObserver& observer);

// Only trial `trial` of a light task's task.light.trials (evaluate.h,
// evaluate_light_trial), observed.
proto::EvalResult evaluate_light_trial_observed(const proto::Genome& genome, const proto::TaskSpec& task,
                                                const proto::PhysicsSettings& physics, std::uint64_t env_seed,
                                                int trial, const proto::GenomeBudget& budget,
                                                EvalObserver& observer);

}  // namespace mg::worker
