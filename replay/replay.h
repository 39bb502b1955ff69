// Replaying a stored individual: the creature is evaluated again through
// the worker library exactly as its ground evaluated it (the ground's
// task, physics settings, eval_seconds and genome budget, from the
// experiment's stored topology) while every body's pose is recorded.
// docs/replay.md documents the trajectory and its JSON form.
//
// Determinism: a replay is a pure function of the database content, the
// individual id and the options. Replayed with the environment seed of a
// stored evaluation, the fitness equals that evaluation's bit for bit
// (evaluate_observed with a read-only observer is evaluate()).
//
// Seeds: options.seed, else the seed of the individual's best valid
// evaluation (highest fitness, earliest of equals), else of its first
// evaluation, else 0 (never evaluated).
//
// Light off (options.light false) on a light-task creature: evaluated as
// the walk task with the same settings, so there is no light at all
// (vision inputs read 0) and the fitness is the walked distance [m]
// (`fitness_task` "walk"). On another task it changes nothing.
//
// Light trials (a light ground with trials = K > 1): the whole evaluation
// is run, so `fitness` is the evaluation's (the mean over the K trials,
// equal to the stored one), and the frames, light and relocations recorded
// are those of trial options.trial (default 0), whose own score is
// `trial_fitness`. A trial outside [0, K) is kInvalidArgument; a task
// without a light (or light off) has one trial, 0. When an earlier trial
// failed, the trial drawn never ran: no frames, no trial_fitness.
//
// Frames: the measurement only (settling is not recorded). Frame 0 is
// the settled pose at t = 0; then one frame every `stride` physics steps,
// stride = max(1, round(frame_interval_s / physics dt)), so dt = stride *
// physics dt; the final state is always the last frame. A valid
// evaluation of N measured physics steps has ceil(N / stride) + 1 frames;
// a creature that failed stops at its last good step; one that failed
// while settling has no frames.
//
// Errors: unknown id kNotFound, options out of range kInvalidArgument,
// stored rows that do not read back kCorruption (load_stored_individual).
// Writing a replay to a file (a time-lapse figure, the JSON, the HTML
// page) is plot/replay_file.h.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "coordinator/store/store.h"
#include "proto/status.h"

namespace mg::replay {

struct ReplayOptions {
  bool light = true;                    // false: no light source (light task only)
  std::optional<std::uint64_t> seed;    // environment seed; default above
  double frame_interval_s = 1.0 / 30.0; // in (0, 10]; rounded to whole physics steps
  int trial = 0;                        // the light trial recorded, in [0, trials)
};

struct TrajectoryBody {
  std::array<double, 3> size{};  // box edge lengths [m]
  int parent = -1;               // part index, -1 for the root
};

struct BodyPose {
  std::array<double, 3> p{};          // box centre, world [m], z up
  std::array<double, 4> q{1, 0, 0, 0};  // body-to-world rotation, w x y z
};

struct TrajectoryFrame {
  double t = 0.0;                // [s] since measurement start
  std::vector<BodyPose> bodies;  // per part
};

struct LightMove {
  double t = 0.0;                   // [s] since measurement start
  std::array<double, 3> position{}; // [m]
};

struct Trajectory {
  std::int64_t individual = 0;   // user-facing id (individuals row id)
  std::uint64_t number = 0;      // GA number within its ground
  std::int64_t experiment = 0;
  std::string experiment_name;
  std::string ground;            // ground label
  int tier = 1;
  std::string task;              // the ground's task
  std::string vision;            // e.g. "sva,svd" (format_vision_list); empty: none
  std::uint64_t seed = 0;        // environment seed replayed
  std::string seed_source;       // "option", "best_evaluation", "first_evaluation", "none"
  double eval_seconds = 0.0;
  bool light_off = false;        // a light task replayed without its light
  std::string fitness_task;      // the task whose fitness `fitness` is
  double fitness = 0.0;
  bool valid = false;
  std::string failure;           // failure_name
  std::string detail;
  std::optional<double> stored_fitness;  // the stored evaluation with this seed, if any
  int trial = 0;                 // the light trial recorded
  int trials = 1;                // light trials of the evaluation (1 for other tasks)
  std::optional<double> trial_fitness;  // that trial's own score; none when it did not run or failed
  double physics_dt = 0.0;       // [s]
  double dt = 0.0;               // [s] between frames
  std::vector<TrajectoryBody> bodies;
  std::vector<TrajectoryFrame> frames;
  std::optional<std::array<double, 3>> light;  // at measurement start; none without a light
  std::vector<LightMove> light_moves;          // relocations, in time order
};

Result<Trajectory> replay_individual(const coordinator::Store& store, std::int64_t individual_id,
                                     const ReplayOptions& options);

// The trajectory as JSON (docs/replay.md, "morphogrid-trajectory/1"),
// positions rounded to 1e-5 m and quaternions to 1e-6.
std::string trajectory_json(const Trajectory& trajectory);
Result<std::string> replay_trajectory_json(const coordinator::Store& store, std::int64_t individual_id,
                                           const ReplayOptions& options);

}  // namespace mg::replay
