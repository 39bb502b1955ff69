#include "worker/vision/vision.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "proto/assert.h"

namespace mg::worker {
namespace {

constexpr double kTiny = 1e-12;

// Projection onto the ground plane (normal +z).
Eigen::Vector3d project(const Eigen::Vector3d& a) { return {a.x(), a.y(), 0.0}; }

double sign_or_plus(double x) { return x < 0.0 ? -1.0 : 1.0; }

}  // namespace

VisionReading sense_light(const Eigen::Vector3d& sensor_position,
                          const Eigen::Matrix3d& root_rotation,
                          const Eigen::Vector3d& light_position,
                          const proto::LightSpec& spec) {
  MG_ASSERT(spec.sensing_radius_m > 1.0, "sensing radius must exceed 1 for log(r) > 0");
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x = root_rotation.col(0);
  const Eigen::Vector3d z = root_rotation.col(2);
  const Eigen::Vector3d v = light_position - sensor_position;

  VisionReading r;
  r.distance_m = v.norm();
  r.d_n = std::min(1.0, std::log(r.distance_m + 1.0) / std::log(spec.sensing_radius_m));
  r.in_range = r.distance_m <= spec.sensing_radius_m;

  const Eigen::Vector3d v_p = project(v);
  const Eigen::Vector3d x_p = project(x);
  const double v_p_norm = v_p.norm();
  const double x_p_norm = x_p.norm();
  if (v_p_norm > kTiny && x_p_norm > kTiny) {
    const double c = std::clamp(v_p.dot(x_p) / (v_p_norm * x_p_norm), -1.0, 1.0);
    r.alpha = 1.0 - c;
  } else {
    r.alpha = 1.0;  // no heading information: the middle of [0, 2]
  }
  // Halved (the default) keeps alpha in [0, 1]; x / 2 is exact, so the
  // default reading is bit for bit (1 - c) / 2.
  if (spec.alpha_range == proto::AlphaRange::kHalf) r.alpha /= 2.0;
  r.s_alpha = sign_or_plus(v.cross(x).dot(n));

  const Eigen::Vector3d z_p = project(z);
  const double z_p_norm = z_p.norm();
  if (z_p_norm > kTiny) {
    const double c = std::clamp(z.dot(z_p) / (z.norm() * z_p_norm), -1.0, 1.0);
    r.beta = 1.0 - c;
  } else {
    r.beta = 1.0;
  }
  r.s_beta = sign_or_plus(z.dot(n));

  r.distance_reading = spec.distance == proto::DistanceReading::kInverse ? 1.0 - r.d_n : r.d_n;
  const bool sees_direction = r.in_range || spec.angles_beyond_radius;
  r.sva = sees_direction ? r.alpha : 0.0;
  r.svd = sees_direction ? r.s_alpha * r.distance_reading : r.distance_reading;
  r.svaz = spec.beta_signed ? r.s_beta * r.beta : r.beta;
  return r;
}

}  // namespace mg::worker
