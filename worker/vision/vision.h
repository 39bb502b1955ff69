// The light sensor of docs/model.md, "Vision": a pure function of the root's
// pose and the light position. The sensor sits at the root's centre and shares
// the root's axes (x forward, z the root's up); the ground plane's normal
// is world +z.
//
// Degenerate geometry (a zero-length vector where the formulas project or
// normalise) is defined, never NaN:
// - light at the sensor (d = 0) or straight above/below it (v_p = 0), or the
//   body's x axis vertical (x_p = 0): alpha is the middle of its range, 0.5
//   (alpha_range "half") or 1 ("full"): no heading information;
// - sign(0) is +1 for both s_alpha and s_beta.
//
// The readings of proto::LightSpec (docs/model.md, "Vision"):
// - distance: "log" svd = s_alpha * d_n; "inverse" svd = s_alpha * (1 - d_n);
// - alpha_range: "half" alpha = (1 - dot) / 2; "full" alpha = 1 - dot;
// - beta_signed: true svaz = s_beta * beta; false svaz = beta;
// - angles_beyond_radius: false, beyond r sva = 0 and svd = the distance
//   reading unsigned (1 for "log", 0 for "inverse").
#pragma once

#include <Eigen/Core>

#include "proto/task.h"

namespace mg::worker {

struct VisionReading {
  double distance_m = 0.0;  // d = |v|
  double d_n = 1.0;         // min(1, log(d + 1) / log(r)), in [0, 1]
  double distance_reading = 1.0;  // d_n ("log") or 1 - d_n ("inverse")
  // (1 - dot(unit(v_p), unit(x_p))) / 2 in [0, 1] ("half"), or without the
  // halving in [0, 2] ("full").
  double alpha = 0.0;
  double s_alpha = 1.0;     // sign(dot(cross(v, x), n)), +1 or -1
  double beta = 0.0;        // 1 - dot(unit(z), unit(z_p)), in [0, 1]
  double s_beta = 1.0;      // sign(dot(z, n)), +1 or -1
  bool in_range = true;     // d <= r
  // The three neuron outputs. Beyond r with angles_beyond_radius = false,
  // sva = 0 and svd = distance_reading: distance only, no direction.
  double sva = 0.0;
  double svd = 0.0;
  double svaz = 0.0;
};

// `root_rotation` maps root-frame vectors to world vectors (columns are the
// root's x, y, z axes in world coordinates).
// REQUIRES: spec.sensing_radius_m > 1.
VisionReading sense_light(const Eigen::Vector3d& sensor_position,
                          const Eigen::Matrix3d& root_rotation,
                          const Eigen::Vector3d& light_position,
                          const proto::LightSpec& spec);

}  // namespace mg::worker
