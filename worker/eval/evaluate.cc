// The evaluation sequence of evaluate.h: settings check, phenotype, world,
// settling, measurement, result. One Evaluation object per call; nothing
// outlives it.
#include "worker/eval/evaluate.h"

#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "proto/genome/binary_codec.h"
#include "worker/brain/brain.h"
#include "worker/eval/guards.h"
#include "worker/eval/observer.h"
#include "worker/eval/task_fitness.h"
#include "worker/phenotype/phenotype.h"
#include "worker/physics/world.h"
#include "worker/vision/vision.h"

namespace mg::worker {
namespace {

using proto::EvalResult;
using proto::Failure;

// Whole steps covering `seconds` (a hair of tolerance so 0.5 / 0.01 is 50).
std::int64_t steps_covering(double seconds, double dt) {
  return static_cast<std::int64_t>(std::ceil(seconds / dt - 1e-9));
}

// The digest of "no bodies, no steps", for results where no world was built.
Digest128 empty_state_digest() {
  Digest d;
  d.u64(0).i64(0);
  return d.finish();
}

EvalResult failed_before_simulation(Failure failure, std::string detail) {
  EvalResult r;
  r.valid = false;
  r.fitness = 0.0;
  r.failure = failure;
  r.detail = std::move(detail);
  r.state_digest = empty_state_digest();
  return r;
}

class Evaluation {
 public:
  Evaluation(const Phenotype& phenotype, World& world, const proto::TaskSpec& task,
             const proto::PhysicsSettings& physics, std::uint64_t env_seed, int trial, EvalObserver& observer)
      : ph_(phenotype),
        world_(world),
        task_(task),
        physics_(physics),
        env_seed_(env_seed),
        trial_(trial),
        observer_(observer),
        brain_(phenotype.brain),
        sensors_(phenotype.parts.size(), 0.0),
        effectors_(phenotype.parts.size(), 0.0) {}

  EvalResult run() {
    observer_.on_world_created(ph_, world_);
    if (settle()) measure();
    // Finite states give a finite fitness; should a task's measure still
    // give NaN or an infinity, the creature fails here rather than the
    // whole batch being refused by the coordinator (wire.h).
    if (!failure_ && !std::isfinite(fitness_)) failure_ = GuardTrip{Failure::kNonFinite, "fitness is not finite"};
    EvalResult r;
    r.valid = !failure_.has_value();
    r.failure = failure_ ? failure_->failure : Failure::kNone;
    r.detail = failure_ ? failure_->detail : std::string();
    r.fitness = r.valid ? fitness_ : 0.0;
    r.steps = world_.steps();
    r.settle_steps = settle_steps_;
    r.bodies = world_.body_count();
    r.state_digest = world_.state_digest();
    return r;
  }

 private:
  // One physics step and the guards; false (with failure_ set) when the
  // creature has failed and must not be simulated further.
  bool physics_step(EvalPhase phase) {
    observer_.before_physics_step(phase, world_);
    const Status st = world_.step();
    if (!st.is_ok()) {
      failure_ = GuardTrip{Failure::kOdeError, st.message()};
      return false;
    }
    if (std::optional<GuardTrip> trip = check_guards(world_, ph_, physics_)) {
      failure_ = std::move(trip);
      return false;
    }
    observer_.after_physics_step(phase, world_);
    return true;
  }

  // Motors hold still, the brain does not run. Ends once the root has been
  // at rest for rest_time_s and at least min_s has passed, or at max_s.
  bool settle() {
    const proto::SettleSpec& s = task_.settle;
    const double dt = physics_.dt_s;
    const std::int64_t min_steps = steps_covering(s.min_s, dt);
    const std::int64_t max_steps = steps_covering(s.max_s, dt);
    const std::int64_t rest_steps = steps_covering(s.rest_time_s, dt);
    const double rest_v2 = s.rest_speed * s.rest_speed;
    const double rest_w2 = s.rest_angular_speed * s.rest_angular_speed;
    world_.hold_motors();
    std::int64_t at_rest = 0;
    bool alive = true;
    for (std::int64_t n = 1; n <= max_steps; ++n) {
      if (!physics_step(EvalPhase::kSettle)) {
        alive = false;
        break;
      }
      const bool resting = world_.linear_velocity(0).squaredNorm() <= rest_v2 &&
                           world_.angular_velocity(0).squaredNorm() <= rest_w2;
      at_rest = resting ? at_rest + 1 : 0;
      if (n >= min_steps && at_rest >= rest_steps) break;
    }
    settle_steps_ = world_.steps();
    return alive;
  }

  void measure() {
    const int period = physics_.control_period_steps;
    const double control_dt = physics_.dt_s * period;
    const auto control_steps = static_cast<std::int64_t>(std::llround(task_.eval_seconds / control_dt));
    const Eigen::Vector3d settled = world_.position(0);
    TaskFitness task_fitness(task_, control_dt, env_seed_, settled, trial_);
    brain_.reset();
    {
      MeasurementStart start;
      start.settle_steps = settle_steps_;
      start.settled_root_position = settled;
      start.settled_root_rotation = world_.rotation(0);
      start.has_light = task_fitness.has_light();
      if (start.has_light) start.light_position = task_fitness.light_position();
      observer_.on_measurement_start(start, world_);
    }

    const std::size_t parts = sensors_.size();
    for (std::int64_t i = 1; i <= control_steps; ++i) {
      const bool relocated = task_fitness.begin_control_step(i, world_.position(0));
      for (std::size_t p = 1; p < parts; ++p) sensors_[p] = world_.joint_sensor(static_cast<int>(p));
      SensorFrame frame;
      frame.joint_angles = sensors_;
      if (task_fitness.has_light()) {
        const VisionReading v =
            sense_light(world_.position(0), world_.rotation(0), task_fitness.light_position(), task_.light);
        frame.sva = v.sva;
        frame.svd = v.svd;
        frame.svaz = v.svaz;
      }
      brain_.step(frame, control_dt);
      for (std::size_t p = 0; p < parts; ++p) effectors_[p] = brain_.effector(static_cast<int>(p));
      world_.drive_motors(effectors_);
      {
        ControlStepView view;
        view.index = i;
        view.joint_sensors = sensors_;
        view.sva = frame.sva;
        view.svd = frame.svd;
        view.svaz = frame.svaz;
        view.has_light = task_fitness.has_light();
        if (view.has_light) view.light_position = task_fitness.light_position();
        view.light_relocated = relocated;
        view.effectors = effectors_;
        view.brain_outputs = brain_.outputs();
        observer_.on_control_step(view, world_);
      }
      for (int k = 0; k < period; ++k) {
        if (!physics_step(EvalPhase::kMeasure)) return;
        task_fitness.after_physics_step(world_.position(0));
      }
      task_fitness.end_control_step(world_.position(0));
    }
    fitness_ = task_fitness.fitness(world_.position(0), control_steps);
  }

  const Phenotype& ph_;
  World& world_;
  const proto::TaskSpec& task_;
  const proto::PhysicsSettings& physics_;
  std::uint64_t env_seed_;
  int trial_;
  EvalObserver& observer_;
  Brain brain_;
  std::vector<double> sensors_;    // per part; the root's stays 0
  std::vector<double> effectors_;  // per part
  std::int64_t settle_steps_ = 0;
  double fitness_ = 0.0;
  std::optional<GuardTrip> failure_;
};

class NullObserver final : public EvalObserver {};

int trial_count(const proto::TaskSpec& task) {
  return task.kind == proto::TaskKind::kLight ? task.light.trials : 1;
}

// The checks and the phenotype, shared by every trial; a failure here is
// the evaluation's result (nothing is simulated).
Result<Phenotype> prepare(const proto::Genome& genome, const proto::TaskSpec& task,
                          const proto::PhysicsSettings& physics, const proto::GenomeBudget& budget,
                          EvalResult& failed) {
  if (Status st = proto::validate_physics_settings(physics); !st.is_ok()) {
    failed = failed_before_simulation(Failure::kInvalidSettings, st.message());
    return st;
  }
  if (Status ts = validate_task(task); !ts.is_ok()) {
    failed = failed_before_simulation(Failure::kInvalidSettings, ts.message());
    return ts;
  }
  Result<Phenotype> ph = build_phenotype(genome, physics, budget);
  if (!ph.ok()) failed = failed_before_simulation(Failure::kInvalidGenome, ph.status().message());
  return ph;
}

// One trial from scratch: its own world, dropped and settled as every
// other trial, then measured with the light of `trial`. `world` keeps the
// trial's world for on_finish (empty when none was built).
EvalResult run_trial(const Phenotype& ph, const proto::TaskSpec& task, const proto::PhysicsSettings& physics,
                     std::uint64_t env_seed, int trial, EvalObserver& observer, std::optional<World>& world) {
  world.reset();
  Result<World> created = World::create(ph, physics);
  if (!created.ok()) {
    // kInternal is ODE refusing the body; anything else is a grown body the
    // physics cannot take, charged to the genome.
    const bool ode = created.status().code() == Status::Code::kInternal;
    return failed_before_simulation(ode ? Failure::kOdeError : Failure::kInvalidGenome,
                                    created.status().message());
  }
  world.emplace(std::move(*created));
  Evaluation evaluation(ph, *world, task, physics, env_seed, trial, observer);
  return evaluation.run();
}

// Trials 0 .. K-1 and their mean (evaluate.h). K = 1 returns the single
// trial's result untouched.
EvalResult run_trials(const Phenotype& ph, const proto::TaskSpec& task, const proto::PhysicsSettings& physics,
                      std::uint64_t env_seed, EvalObserver& observer, std::optional<World>& world) {
  const int trials = trial_count(task);
  if (trials == 1) {
    observer.on_trial_start(0, 1);
    EvalResult r = run_trial(ph, task, physics, env_seed, 0, observer, world);
    observer.on_trial_end(0, r);
    return r;
  }
  EvalResult total;
  Digest digest;
  digest.str("light_trials").i64(trials);
  double sum = 0.0;
  for (int k = 0; k < trials; ++k) {
    observer.on_trial_start(k, trials);
    EvalResult r = run_trial(ph, task, physics, env_seed, k, observer, world);
    observer.on_trial_end(k, r);
    total.steps += r.steps;
    total.settle_steps += r.settle_steps;
    total.bodies = r.bodies;
    digest.u64(r.state_digest.high).u64(r.state_digest.low);
    if (!r.valid) {
      total.valid = false;
      total.fitness = 0.0;
      total.failure = r.failure;
      // A body the world refused fails every trial alike: no trial to name.
      total.detail = world ? "light trial " + std::to_string(k) + " of " + std::to_string(trials) + ": " + r.detail
                           : r.detail;
      total.state_digest = digest.finish();
      return total;
    }
    sum += r.fitness;
  }
  total.valid = true;
  total.fitness = sum / static_cast<double>(trials);
  if (!std::isfinite(total.fitness)) {
    total.valid = false;
    total.fitness = 0.0;
    total.failure = Failure::kNonFinite;
    total.detail = "mean fitness over the light trials is not finite";
  }
  total.state_digest = digest.finish();
  return total;
}

}  // namespace

EvalResult evaluate_observed(const proto::Genome& genome, const proto::TaskSpec& task,
                             const proto::PhysicsSettings& physics, std::uint64_t env_seed,
                             const proto::GenomeBudget& budget, EvalObserver& observer) {
  EvalResult result;
  Result<Phenotype> ph = prepare(genome, task, physics, budget, result);
  if (!ph.ok()) {
    observer.on_finish(result, nullptr);
    return result;
  }
  std::optional<World> world;
  result = run_trials(*ph, task, physics, env_seed, observer, world);
  observer.on_finish(result, world ? &*world : nullptr);
  return result;
}

EvalResult evaluate_light_trial_observed(const proto::Genome& genome, const proto::TaskSpec& task,
                                         const proto::PhysicsSettings& physics, std::uint64_t env_seed, int trial,
                                         const proto::GenomeBudget& budget, EvalObserver& observer) {
  EvalResult result;
  Result<Phenotype> ph = prepare(genome, task, physics, budget, result);
  if (!ph.ok()) {
    observer.on_finish(result, nullptr);
    return result;
  }
  if (!(trial >= 0 && trial < trial_count(task))) {
    result = failed_before_simulation(Failure::kInvalidSettings,
                                      "trial: must lie in [0, " + std::to_string(trial_count(task) - 1) +
                                          "], got " + std::to_string(trial));
    observer.on_finish(result, nullptr);
    return result;
  }
  std::optional<World> world;
  observer.on_trial_start(trial, trial_count(task));
  result = run_trial(*ph, task, physics, env_seed, trial, observer, world);
  observer.on_trial_end(trial, result);
  observer.on_finish(result, world ? &*world : nullptr);
  return result;
}

EvalResult evaluate(const proto::Genome& genome, const proto::TaskSpec& task,
                    const proto::PhysicsSettings& physics, std::uint64_t env_seed,
                    const proto::GenomeBudget& budget) {
  NullObserver none;
  return evaluate_observed(genome, task, physics, env_seed, budget, none);
}

EvalResult evaluate_light_trial(const proto::Genome& genome, const proto::TaskSpec& task,
                                const proto::PhysicsSettings& physics, std::uint64_t env_seed, int trial,
                                const proto::GenomeBudget& budget) {
  NullObserver none;
  return evaluate_light_trial_observed(genome, task, physics, env_seed, trial, budget, none);
}

EvalResult evaluate_encoded(std::span<const std::uint8_t> genome_bytes, const proto::TaskSpec& task,
                            const proto::PhysicsSettings& physics, std::uint64_t env_seed,
                            const proto::GenomeBudget& budget) {
  Result<proto::Genome> genome = proto::decode_and_validate_genome(genome_bytes, budget);
  if (!genome.ok()) return failed_before_simulation(Failure::kInvalidGenome, genome.status().message());
  return evaluate(*genome, task, physics, env_seed, budget);
}

}  // namespace mg::worker
