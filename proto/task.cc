#include "proto/task.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace mg::proto {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

Status check_settings_field(bool ok, const char* field, const char* rule, double value) {
  if (ok) return Status::ok();
  return Status::invalid_argument(std::string("physics.") + field + ": " + rule + ", got " + num(value));
}

}  // namespace

std::string_view task_name(TaskKind kind) {
  switch (kind) {
    case TaskKind::kWalk: return "walk";
    case TaskKind::kJump: return "jump";
    case TaskKind::kLight: return "light";
  }
  return "unknown";
}

std::optional<TaskKind> parse_task(std::string_view name) {
  if (name == "walk") return TaskKind::kWalk;
  if (name == "jump") return TaskKind::kJump;
  if (name == "light") return TaskKind::kLight;
  return std::nullopt;
}

std::string_view distance_reading_name(DistanceReading reading) {
  switch (reading) {
    case DistanceReading::kLog: return "log";
    case DistanceReading::kInverse: return "inverse";
  }
  return "unknown";
}

std::optional<DistanceReading> parse_distance_reading(std::string_view name) {
  if (name == "log") return DistanceReading::kLog;
  if (name == "inverse") return DistanceReading::kInverse;
  return std::nullopt;
}

std::string_view alpha_range_name(AlphaRange range) {
  switch (range) {
    case AlphaRange::kHalf: return "half";
    case AlphaRange::kFull: return "full";
  }
  return "unknown";
}

std::optional<AlphaRange> parse_alpha_range(std::string_view name) {
  if (name == "half") return AlphaRange::kHalf;
  if (name == "full") return AlphaRange::kFull;
  return std::nullopt;
}

Status validate_physics_settings(const PhysicsSettings& s) {
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  MG_RETURN_IF_ERROR(check_settings_field(pos(s.dt_s) && s.dt_s <= 0.1, "dt_s", "must be finite, > 0 and <= 0.1", s.dt_s));
  MG_RETURN_IF_ERROR(check_settings_field(s.control_period_steps >= 1 && s.control_period_steps <= 1000,
                                          "control_period_steps", "must lie in [1, 1000]", s.control_period_steps));
  MG_RETURN_IF_ERROR(check_settings_field(nonneg(s.gravity), "gravity", "must be finite and >= 0", s.gravity));
  MG_RETURN_IF_ERROR(check_settings_field(pos(s.density), "density", "must be finite and > 0", s.density));
  MG_RETURN_IF_ERROR(check_settings_field(nonneg(s.friction), "friction", "must be finite and >= 0", s.friction));
  MG_RETURN_IF_ERROR(check_settings_field(nonneg(s.max_motor_speed), "max_motor_speed", "must be finite and >= 0", s.max_motor_speed));
  MG_RETURN_IF_ERROR(check_settings_field(nonneg(s.torque_scale), "torque_scale", "must be finite and >= 0", s.torque_scale));
  MG_RETURN_IF_ERROR(check_settings_field(static_cast<int>(s.stepper) <= static_cast<int>(Stepper::kQuickStep), "stepper", "must be auto, step or quickstep", static_cast<int>(s.stepper)));
  MG_RETURN_IF_ERROR(check_settings_field(s.auto_quickstep_bodies >= 0, "auto_quickstep_bodies", "must be >= 0", s.auto_quickstep_bodies));
  MG_RETURN_IF_ERROR(check_settings_field(s.quickstep_iterations >= 1 && s.quickstep_iterations <= 10000,
                                          "quickstep_iterations", "must lie in [1, 10000]", s.quickstep_iterations));
  MG_RETURN_IF_ERROR(check_settings_field(std::isfinite(s.erp) && s.erp >= 0.0 && s.erp <= 1.0, "erp", "must lie in [0, 1]", s.erp));
  MG_RETURN_IF_ERROR(check_settings_field(nonneg(s.cfm), "cfm", "must be finite and >= 0", s.cfm));
  MG_RETURN_IF_ERROR(check_settings_field(nonneg(s.spawn_clearance_m), "spawn_clearance_m", "must be finite and >= 0", s.spawn_clearance_m));
  MG_RETURN_IF_ERROR(check_settings_field(pos(s.max_body_speed), "max_body_speed", "must be finite and > 0", s.max_body_speed));
  MG_RETURN_IF_ERROR(check_settings_field(pos(s.max_body_angular_speed), "max_body_angular_speed", "must be finite and > 0", s.max_body_angular_speed));
  MG_RETURN_IF_ERROR(check_settings_field(pos(s.max_anchor_separation_m), "max_anchor_separation_m", "must be finite and > 0", s.max_anchor_separation_m));
  return Status::ok();
}

}  // namespace mg::proto
