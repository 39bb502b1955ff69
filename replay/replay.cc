#include "replay/replay.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <nlohmann/json.hpp>

#include "proto/eval_result.h"
#include "proto/task.h"
#include "replay/stored_individual.h"
#include "worker/eval/observer.h"

namespace mg::replay {
namespace {

// Records the measurement's poses of one trial (out.trial); reads the world only.
class TrajectoryRecorder final : public worker::EvalObserver {
 public:
  TrajectoryRecorder(Trajectory& out, std::int64_t stride, double physics_dt, double control_dt)
      : out_(out), stride_(stride), physics_dt_(physics_dt), control_dt_(control_dt) {}

  void on_trial_start(int trial, int /*trials*/) override { recording_ = trial == out_.trial; }

  void on_trial_end(int /*trial*/, const proto::EvalResult& result) override {
    if (!recording_) return;
    flush();
    if (result.valid) out_.trial_fitness = result.fitness;
    recording_ = false;
  }

  // Every trial grows the same body: recorded once, also when the trial
  // drawn never runs (an earlier one failed).
  void on_world_created(const worker::Phenotype& phenotype, const worker::World& /*world*/) override {
    if (!out_.bodies.empty()) return;
    for (const worker::PartModel& part : phenotype.parts) {
      const Eigen::Vector3d size = 2.0 * part.half_extents;
      out_.bodies.push_back(TrajectoryBody{{size.x(), size.y(), size.z()}, part.parent});
    }
  }

  void on_measurement_start(const worker::MeasurementStart& start, const worker::World& world) override {
    if (!recording_) return;
    measuring_ = true;
    if (start.has_light) {
      const Eigen::Vector3d& l = start.light_position;
      out_.light = std::array<double, 3>{l.x(), l.y(), l.z()};
    }
    record(world);
  }

  void on_control_step(const worker::ControlStepView& view, const worker::World& /*world*/) override {
    if (!recording_ || !view.light_relocated) return;
    const Eigen::Vector3d& l = view.light_position;
    out_.light_moves.push_back(
        LightMove{static_cast<double>(view.index - 1) * control_dt_, {l.x(), l.y(), l.z()}});
  }

  void after_physics_step(worker::EvalPhase phase, const worker::World& world) override {
    if (!recording_ || phase != worker::EvalPhase::kMeasure || !measuring_) return;
    ++steps_;
    if (steps_ % stride_ == 0) {
      out_.frames.push_back(capture(world));
      pending_.reset();
    } else {
      pending_ = capture(world);
    }
  }

  // An evaluation that ends before any trial ran (bad settings or genome).
  void on_finish(const proto::EvalResult& /*result*/, const worker::World* /*world*/) override { flush(); }

 private:
  // The last good state (the final one of a valid creature) is always a
  // frame; the state after a failed step is never recorded.
  void flush() {
    if (pending_) out_.frames.push_back(std::move(*pending_));
    pending_.reset();
  }

  void record(const worker::World& world) { out_.frames.push_back(capture(world)); }

  TrajectoryFrame capture(const worker::World& world) const {
    TrajectoryFrame frame;
    frame.t = static_cast<double>(steps_) * physics_dt_;
    frame.bodies.reserve(out_.bodies.size());
    for (int part = 0; part < world.body_count(); ++part) {
      const worker::BodyState s = world.body_state(part);
      frame.bodies.push_back(BodyPose{{s.position.x(), s.position.y(), s.position.z()},
                                      {s.orientation.w(), s.orientation.x(), s.orientation.y(),
                                       s.orientation.z()}});
    }
    return frame;
  }

  Trajectory& out_;
  std::int64_t stride_;
  double physics_dt_;
  double control_dt_;
  bool recording_ = false;
  bool measuring_ = false;
  std::int64_t steps_ = 0;
  std::optional<TrajectoryFrame> pending_;
};

double rounded(double v, double quantum) {
  const double r = std::round(v / quantum) * quantum;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

nlohmann::json vec_json(const std::array<double, 3>& v, double quantum) {
  return nlohmann::json::array({rounded(v[0], quantum), rounded(v[1], quantum), rounded(v[2], quantum)});
}

}  // namespace

Result<Trajectory> replay_individual(const coordinator::Store& store, std::int64_t individual_id,
                                     const ReplayOptions& options) {
  if (!(options.frame_interval_s > 0.0 && options.frame_interval_s <= 10.0)) {
    return Status::invalid_argument("frame_interval_s: must be in (0, 10], got " +
                                    std::to_string(options.frame_interval_s));
  }
  auto stored = load_stored_individual(store, individual_id);
  MG_RETURN_IF_ERROR(stored);
  const StoredIndividual& ind = *stored;

  Trajectory t;
  t.individual = ind.ref.id;
  t.number = ind.ref.number;
  t.experiment = ind.experiment.id;
  t.experiment_name = ind.experiment.name;
  t.ground = ind.ground.label;
  t.tier = ind.ground.tier;
  t.task = std::string(proto::task_name(ind.spec.task.kind));
  t.vision = coordinator::format_vision_list(ind.ground.vision);
  t.eval_seconds = ind.spec.task.eval_seconds;

  if (options.seed) {
    t.seed = *options.seed;
    t.seed_source = "option";
  } else if (auto e = default_replay_evaluation(ind)) {
    t.seed = e->env_seed;
    t.seed_source = e->valid ? "best_evaluation" : "first_evaluation";
  } else {
    t.seed = 0;
    t.seed_source = "none";
  }

  proto::TaskSpec task = ind.spec.task;
  t.light_off = !options.light && task.kind == proto::TaskKind::kLight;
  if (t.light_off) task.kind = proto::TaskKind::kWalk;
  t.fitness_task = std::string(proto::task_name(task.kind));
  t.trials = task.kind == proto::TaskKind::kLight ? task.light.trials : 1;
  if (!(options.trial >= 0 && options.trial < t.trials)) {
    return Status::invalid_argument("trial: must lie in [0, " + std::to_string(t.trials - 1) + "], got " +
                                    std::to_string(options.trial) + " (the evaluation has " +
                                    std::to_string(t.trials) + (t.trials == 1 ? " trial)" : " trials)"));
  }
  t.trial = options.trial;
  if (!t.light_off) {
    if (auto e = evaluation_with_seed(ind, t.seed)) t.stored_fitness = e->fitness;
  }

  const proto::PhysicsSettings& physics = ind.spec.physics;
  const std::int64_t stride = std::max<std::int64_t>(1, std::llround(options.frame_interval_s / physics.dt_s));
  t.physics_dt = physics.dt_s;
  t.dt = static_cast<double>(stride) * physics.dt_s;
  TrajectoryRecorder recorder(t, stride, physics.dt_s,
                              physics.dt_s * static_cast<double>(physics.control_period_steps));
  const proto::EvalResult r =
      worker::evaluate_observed(ind.genome, task, physics, t.seed, ind.spec.budget, recorder);
  t.fitness = r.fitness;
  t.valid = r.valid;
  t.failure = std::string(proto::failure_name(r.failure));
  t.detail = r.detail;
  return t;
}

std::string trajectory_json(const Trajectory& t) {
  nlohmann::json j;
  j["format"] = "morphogrid-trajectory/1";
  j["individual"] = t.individual;
  j["number"] = t.number;
  j["experiment"] = t.experiment;
  j["experiment_name"] = t.experiment_name;
  j["ground"] = t.ground;
  j["tier"] = t.tier;
  j["task"] = t.task;
  j["vision"] = t.vision;
  j["seed"] = t.seed;
  j["seed_text"] = std::to_string(t.seed);  // exact where JSON numbers are doubles (JavaScript)
  j["seed_source"] = t.seed_source;
  j["eval_seconds"] = t.eval_seconds;
  j["light_off"] = t.light_off;
  j["fitness_task"] = t.fitness_task;
  j["fitness"] = t.fitness;
  j["valid"] = t.valid;
  j["failure"] = t.failure;
  j["detail"] = t.detail;
  j["stored_fitness"] = t.stored_fitness ? nlohmann::json(*t.stored_fitness) : nlohmann::json(nullptr);
  j["trial"] = t.trial;
  j["trials"] = t.trials;
  j["trial_fitness"] = t.trial_fitness ? nlohmann::json(*t.trial_fitness) : nlohmann::json(nullptr);
  j["physics_dt"] = t.physics_dt;
  j["dt"] = t.dt;
  nlohmann::json bodies = nlohmann::json::array();
  for (const TrajectoryBody& b : t.bodies) {
    bodies.push_back({{"size", vec_json(b.size, 1e-6)}, {"parent", b.parent}});
  }
  j["bodies"] = std::move(bodies);
  nlohmann::json frames = nlohmann::json::array();
  for (const TrajectoryFrame& f : t.frames) {
    nlohmann::json poses = nlohmann::json::array();
    for (const BodyPose& p : f.bodies) {
      poses.push_back({{"p", vec_json(p.p, 1e-5)},
                       {"q", {rounded(p.q[0], 1e-6), rounded(p.q[1], 1e-6), rounded(p.q[2], 1e-6),
                              rounded(p.q[3], 1e-6)}}});
    }
    frames.push_back({{"t", rounded(f.t, 1e-9)}, {"bodies", std::move(poses)}});
  }
  j["frames"] = std::move(frames);
  if (t.light) {
    nlohmann::json moves = nlohmann::json::array();
    for (const LightMove& m : t.light_moves) {
      moves.push_back({{"t", rounded(m.t, 1e-9)}, {"position", vec_json(m.position, 1e-5)}});
    }
    j["light"] = {{"position", vec_json(*t.light, 1e-5)}, {"moves", std::move(moves)}};
  } else {
    j["light"] = nullptr;
  }
  return j.dump();
}

Result<std::string> replay_trajectory_json(const coordinator::Store& store, std::int64_t individual_id,
                                           const ReplayOptions& options) {
  auto t = replay_individual(store, individual_id, options);
  MG_RETURN_IF_ERROR(t);
  return trajectory_json(*t);
}

}  // namespace mg::replay
