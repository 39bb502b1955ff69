#include "worker/eval/task_fitness.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "proto/assert.h"

namespace mg::worker {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;
constexpr double kMaxEvalSeconds = 3600.0;
constexpr double kMaxSettleSeconds = 600.0;

Status field_error(const char* field, const char* rule, double value) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return Status::invalid_argument(std::string("task.") + field + ": " + rule + ", got " + buf);
}

#define MG_CHECK_FIELD(ok, field, rule, value) \
  do {                                         \
    if (!(ok)) return field_error(field, rule, value); \
  } while (false)

bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

double horizontal_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.y() - b.y());
}

}  // namespace

Status validate_task(const proto::TaskSpec& t) {
  MG_CHECK_FIELD(static_cast<int>(t.kind) <= 2, "kind", "must be walk, jump or light", static_cast<int>(t.kind));
  MG_CHECK_FIELD(in(t.eval_seconds, 0.0, kMaxEvalSeconds), "eval_seconds", "must lie in [0, 3600]", t.eval_seconds);
  const proto::SettleSpec& s = t.settle;
  MG_CHECK_FIELD(in(s.min_s, 0.0, kMaxSettleSeconds), "settle.min_s", "must lie in [0, 600]", s.min_s);
  MG_CHECK_FIELD(in(s.max_s, s.min_s, kMaxSettleSeconds), "settle.max_s", "must lie in [settle.min_s, 600]", s.max_s);
  MG_CHECK_FIELD(in(s.rest_speed, 0.0, HUGE_VAL), "settle.rest_speed", "must be finite and >= 0", s.rest_speed);
  MG_CHECK_FIELD(in(s.rest_angular_speed, 0.0, HUGE_VAL), "settle.rest_angular_speed", "must be finite and >= 0",
                 s.rest_angular_speed);
  MG_CHECK_FIELD(in(s.rest_time_s, 0.0, kMaxSettleSeconds), "settle.rest_time_s", "must lie in [0, 600]", s.rest_time_s);
  if (t.kind != proto::TaskKind::kLight) return Status::ok();
  const proto::LightSpec& l = t.light;
  MG_CHECK_FIELD(in(l.start_distance_m, 0.0, 1e6), "light.start_distance_m", "must lie in [0, 1e6]", l.start_distance_m);
  MG_CHECK_FIELD(in(l.height_m, -1e6, 1e6), "light.height_m", "must be finite", l.height_m);
  MG_CHECK_FIELD(in(l.sensing_radius_m, 1.0, 1e9) && l.sensing_radius_m > 1.0, "light.sensing_radius_m",
                 "must be finite and > 1", l.sensing_radius_m);
  MG_CHECK_FIELD(in(l.relocation_period_s, 0.0, HUGE_VAL), "light.relocation_period_s", "must be finite and >= 0",
                 l.relocation_period_s);
  MG_CHECK_FIELD(l.trials >= 1 && l.trials <= proto::kMaxLightTrials, "light.trials", "must lie in [1, 64]", l.trials);
  MG_CHECK_FIELD(static_cast<int>(l.distance) <= static_cast<int>(proto::DistanceReading::kInverse), "light.distance",
                 "must be log or inverse", static_cast<int>(l.distance));
  MG_CHECK_FIELD(static_cast<int>(l.alpha_range) <= static_cast<int>(proto::AlphaRange::kFull), "light.alpha_range",
                 "must be half or full", static_cast<int>(l.alpha_range));
  return Status::ok();
}

#undef MG_CHECK_FIELD

TaskFitness::TaskFitness(const proto::TaskSpec& task, double control_dt, std::uint64_t env_seed,
                         const Eigen::Vector3d& settled_root, int trial)
    : kind_(task.kind),
      light_spec_(task.light),
      control_dt_(control_dt),
      settled_(settled_root),
      bearings_(Rng::derive(env_seed, "light_bearing")) {
  MG_ASSERT(control_dt > 0.0, "control_dt must be positive");
  if (kind_ != proto::TaskKind::kLight) return;
  MG_ASSERT(trial >= 0 && trial < light_spec_.trials, "light trial out of range");
  // Trial 0 adds exactly 0, so a one-trial evaluation keeps its bearings bit for bit.
  trial_rotation_ = kTwoPi * static_cast<double>(trial) / static_cast<double>(light_spec_.trials);
  has_light_ = true;
  if (light_spec_.relocation_period_s > 0.0) {
    relocation_period_steps_ = std::max<std::int64_t>(1, std::llround(light_spec_.relocation_period_s / control_dt_));
  }
  place_light(settled_root);
  previous_distance_ = (light_ - settled_root).norm();
}

void TaskFitness::place_light(const Eigen::Vector3d& root) {
  const double bearing = bearings_.uniform(0.0, kTwoPi) + trial_rotation_;
  const double d = light_spec_.start_distance_m;
  light_ = Eigen::Vector3d(root.x() + d * std::cos(bearing), root.y() + d * std::sin(bearing), light_spec_.height_m);
}

bool TaskFitness::begin_control_step(std::int64_t index, const Eigen::Vector3d& root) {
  relocated_this_step_ = false;
  if (relocation_period_steps_ > 0 && index > 1 && (index - 1) % relocation_period_steps_ == 0) {
    place_light(root);
    relocated_this_step_ = true;
  }
  return relocated_this_step_;
}

void TaskFitness::after_physics_step(const Eigen::Vector3d& root) {
  if (kind_ == proto::TaskKind::kJump) max_height_gain_ = std::max(max_height_gain_, root.z() - settled_.z());
}

void TaskFitness::end_control_step(const Eigen::Vector3d& root) {
  if (!has_light_) return;
  const double d = (light_ - root).norm();
  if (!relocated_this_step_) approach_sum_ += previous_distance_ - d;
  previous_distance_ = d;
}

double TaskFitness::fitness(const Eigen::Vector3d& final_root, std::int64_t control_steps) const {
  switch (kind_) {
    case proto::TaskKind::kWalk: return horizontal_distance(final_root, settled_);
    case proto::TaskKind::kJump: return max_height_gain_;
    case proto::TaskKind::kLight:
      return control_steps > 0 ? approach_sum_ / (static_cast<double>(control_steps) * control_dt_) : 0.0;
  }
  return 0.0;
}

}  // namespace mg::worker
