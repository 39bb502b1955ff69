// The fitness of each task (docs/model.md, "Tasks and fitness"), accumulated
// over the measurement that follows settling. All positions are the root
// part's centre in world coordinates [m].
//
// - walk:  horizontal distance [m] of the root at the end of the
//          measurement from its settled position (never from spawn, so
//          falling over earns nothing);
// - jump:  maximum of (root z - settled root z) [m] over every physics step
//          of the measurement, and 0 at its start (so never negative);
// - light: mean approach speed [m/s],
//          Omega = sum_{i=1..N} (|v_{i-1}| - |v_i|) / (N * control_dt),
//          v_i the root-to-light vector after control step i, |v_0| at
//          measurement start; a step in which the light was relocated
//          contributes 0.
//
// The light (kLight only; no other task has one) is placed at horizontal
// distance light.start_distance_m from the settled root, at height
// light.height_m, at a bearing uniform in [0, 2 pi) drawn from the stream
// Rng::derive(env_seed, "light_bearing"). With light.relocation_period_s > 0
// it moves every period (at control steps 1 + k * period_steps, k >= 1,
// period_steps = max(1, round(period / control_dt))) to the next bearing of
// that stream, at the same distance from the root's position then.
//
// Trials (light.trials = K > 1): trial k in [0, K) adds 2 pi k / K to every
// bearing it draws, so the K trials place the first light at evenly spaced
// bearings offset + 2 pi k / K (offset the stream's first draw, today's
// single bearing) and rotate any relocation bearings the same way.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "proto/rng.h"
#include "proto/status.h"
#include "proto/task.h"

namespace mg::worker {

// The first field out of range, e.g. "task.settle.max_s: must be >= min_s, got 0.1".
Status validate_task(const proto::TaskSpec& task);

class TaskFitness {
 public:
  // At measurement start. REQUIRES: validate_task(task) is ok, control_dt > 0.
  // `trial` in [0, task.light.trials) for the light task (ignored otherwise).
  TaskFitness(const proto::TaskSpec& task, double control_dt, std::uint64_t env_seed,
              const Eigen::Vector3d& settled_root, int trial = 0);

  bool has_light() const { return has_light_; }
  // REQUIRES: has_light().
  const Eigen::Vector3d& light_position() const { return light_; }

  // Before sensing in control step `index` (1-based). Relocates the light
  // when due; returns whether it did.
  bool begin_control_step(std::int64_t index, const Eigen::Vector3d& root);
  // After every physics step of the measurement.
  void after_physics_step(const Eigen::Vector3d& root);
  // After the physics steps of the control step begun last.
  void end_control_step(const Eigen::Vector3d& root);

  // The task's fitness after `control_steps` control steps ending with the
  // root at `final_root`.
  double fitness(const Eigen::Vector3d& final_root, std::int64_t control_steps) const;

 private:
  void place_light(const Eigen::Vector3d& root);

  proto::TaskKind kind_;
  proto::LightSpec light_spec_;
  double control_dt_;
  Eigen::Vector3d settled_;
  Rng bearings_;
  double trial_rotation_ = 0.0;  // [rad] added to every bearing of this trial
  bool has_light_ = false;
  Eigen::Vector3d light_ = Eigen::Vector3d::Zero();
  std::int64_t relocation_period_steps_ = 0;  // 0: never
  bool relocated_this_step_ = false;
  double previous_distance_ = 0.0;
  double approach_sum_ = 0.0;  // [m]
  double max_height_gain_ = 0.0;
};

}  // namespace mg::worker
