// What an evaluation simulates: the task (docs/model.md, "Tasks and fitness")
// and the physics settings ("Physics"). Plain settings structs with defaults
// and units; the worker turns them into an ODE world. Both travel on the wire
// with every batch, so an evaluation is a pure function of (genome, TaskSpec,
// PhysicsSettings, environment seed).
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "proto/status.h"

namespace mg::proto {

enum class TaskKind : std::uint8_t { kWalk = 0, kJump = 1, kLight = 2 };

// "walk", "jump", "light".
std::string_view task_name(TaskKind kind);
std::optional<TaskKind> parse_task(std::string_view name);

// Readings of the vision neurons (docs/model.md, "Vision"); the first
// value of each is the default.
enum class DistanceReading : std::uint8_t {
  kLog = 0,      // svd from d_n = min(1, log(d + 1) / log(r)): grows with distance
  kInverse = 1,  // svd from 1 - d_n: grows as the light gets nearer
};
enum class AlphaRange : std::uint8_t {
  kHalf = 0,  // alpha = (1 - dot) / 2, in [0, 1]
  kFull = 1,  // alpha = 1 - dot, in [0, 2]
};

// "log", "inverse" / "half", "full".
std::string_view distance_reading_name(DistanceReading reading);
std::optional<DistanceReading> parse_distance_reading(std::string_view name);
std::string_view alpha_range_name(AlphaRange range);
std::optional<AlphaRange> parse_alpha_range(std::string_view name);

inline constexpr int kMaxLightTrials = 64;

struct LightSpec {
  double start_distance_m = 10.0;  // D0: distance from the settled root at measurement start
  double height_m = 0.0;           // light height above the ground plane
  double sensing_radius_m = 20.0;  // r in d_n = min(1, log(d + 1) / log(r)); > 1
  bool angles_beyond_radius = true;  // whether sva/svd report direction beyond r
  double relocation_period_s = 0.0;  // > 0: move the light to a new bearing every period (off: 0)
  // Trials per evaluation, 1..kMaxLightTrials: the light is placed at K
  // evenly spaced bearings (offset + 2 pi k / K, the offset drawn from the
  // environment seed) and the fitness is the mean of the K trial scores.
  int trials = 1;
  DistanceReading distance = DistanceReading::kLog;
  AlphaRange alpha_range = AlphaRange::kHalf;
  bool beta_signed = true;  // svaz = s_beta * beta; false: svaz = beta
};

struct SettleSpec {
  double min_s = 0.5;              // always settle at least this long
  double max_s = 3.0;              // and at most this long
  double rest_speed = 0.05;        // root linear speed [m/s] counted as rest
  double rest_angular_speed = 0.2; // root angular speed [rad/s] counted as rest
  double rest_time_s = 0.2;        // rest must hold this long to end settling
};

struct TaskSpec {
  TaskKind kind = TaskKind::kWalk;
  double eval_seconds = 10.0;  // measured simulated time after settling
  SettleSpec settle;
  LightSpec light;             // used only by kLight; no light exists otherwise
};

enum class Stepper : std::uint8_t {
  kAuto = 0,       // dWorldStep up to auto_quickstep_bodies bodies, QuickStep above
  kStep = 1,       // dWorldStep (exact LCP; never reads ODE's random seed)
  kQuickStep = 2,  // dWorldQuickStep (iterative; ODE's seed reset per evaluation)
};

struct PhysicsSettings {
  double dt_s = 0.01;             // fixed time step
  int control_period_steps = 1;   // physics steps per brain update
  double gravity = 9.81;          // [m/s^2], along -z
  double density = 1000.0;        // [kg/m^3] of every box
  double friction = 1.0;          // Coulomb friction coefficient with the ground
  double max_motor_speed = 5.0;   // [rad/s] at effector output +-1
  // Maximum motor torque of a joint is strength * torque_scale * g * m * L,
  // m the mass and L the longest edge of the part the joint moves: strength 1
  // holds the part out horizontally torque_scale / 0.5 times over.
  double torque_scale = 2.0;
  Stepper stepper = Stepper::kAuto;
  int auto_quickstep_bodies = 5;  // measured crossover, docs/performance.md
  int quickstep_iterations = 20;
  double erp = 0.2;
  double cfm = 1e-5;
  double spawn_clearance_m = 0.05;  // lowest point of the body above the ground at spawn
  // Exploit and explosion guards (docs/model.md, "Exploits and guards"),
  // checked every step.
  double max_body_speed = 30.0;           // [m/s] any body
  double max_body_angular_speed = 100.0;  // [rad/s] any body
  double max_anchor_separation_m = 0.1;   // hinge anchor drift between the two bodies
};

// The first field of `settings` out of range, e.g.
// "physics.dt_s: must be finite, > 0 and <= 0.1, got 0". Every consumer of
// PhysicsSettings (phenotype, world, evaluation) checks through this one gate.
Status validate_physics_settings(const PhysicsSettings& settings);

}  // namespace mg::proto
