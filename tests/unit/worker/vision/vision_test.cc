// sense_light() against hand-computed poses (docs/model.md, "Vision").
// Default spec: r = 20, so log(r) = 2.995732. World z is the ground normal n;
// with x forward and z up, +y is the creature's left.
#include "worker/vision/vision.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "proto/rng.h"

namespace mg::worker {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kTol = 1e-6;

Matrix3d rot(double angle, const Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

proto::LightSpec spec_r20() {
  proto::LightSpec s;
  s.sensing_radius_m = 20.0;
  s.angles_beyond_radius = true;
  return s;
}

TEST(Vision, AlignedLightGivesZeroAlpha) {
  // v = (10, 0, 0): d = 10, d_n = ln 11 / ln 20 = 2.397895 / 2.995732 = 0.800437.
  // v_p = x_p = +x: alpha = (1 - 1) / 2 = 0. cross(v, x) = 0 -> s_alpha = sign(0) = +1.
  // z = +z is perpendicular to the plane: beta = 1; s_beta = sign(1) = +1.
  const VisionReading r = sense_light(Vector3d::Zero(), Matrix3d::Identity(),
                                      Vector3d(10, 0, 0), spec_r20());
  EXPECT_NEAR(r.distance_m, 10.0, kTol);
  EXPECT_NEAR(r.d_n, 0.800437, kTol);
  EXPECT_NEAR(r.alpha, 0.0, kTol);
  EXPECT_EQ(r.s_alpha, 1.0);
  EXPECT_NEAR(r.beta, 1.0, kTol);
  EXPECT_EQ(r.s_beta, 1.0);
  EXPECT_TRUE(r.in_range);
  EXPECT_NEAR(r.sva, 0.0, kTol);
  EXPECT_NEAR(r.svd, 0.800437, kTol);
  EXPECT_NEAR(r.svaz, 1.0, kTol);
}

TEST(Vision, LightToTheLeftGivesNegativeSign) {
  // v = (0, 10, 0), x = (1, 0, 0): cross(v, x) = (0, 0, -10), dot n = -10 ->
  // s_alpha = -1 (x lies to the right of the light direction).
  // alpha = (1 - 0) / 2 = 0.5; svd = -d_n = -0.800437.
  const VisionReading r = sense_light(Vector3d::Zero(), Matrix3d::Identity(),
                                      Vector3d(0, 10, 0), spec_r20());
  EXPECT_NEAR(r.alpha, 0.5, kTol);
  EXPECT_EQ(r.s_alpha, -1.0);
  EXPECT_NEAR(r.svd, -0.800437, kTol);
}

TEST(Vision, LightToTheRightGivesPositiveSign) {
  // v = (0, -10, 0): cross(v, x) = (0, 0, 10) -> s_alpha = +1; alpha = 0.5.
  const VisionReading r = sense_light(Vector3d::Zero(), Matrix3d::Identity(),
                                      Vector3d(0, -10, 0), spec_r20());
  EXPECT_NEAR(r.alpha, 0.5, kTol);
  EXPECT_EQ(r.s_alpha, 1.0);
  EXPECT_NEAR(r.svd, 0.800437, kTol);
}

TEST(Vision, LightFortyFiveDegreesLeftAndRaised) {
  // Sensor at (3, 4, 0.5), light at (13, 14, 0.5): v = (10, 10, 0), d = 14.142136,
  // d_n = ln 15.142136 / ln 20 = 2.717481 / 2.995732 = 0.907118.
  // cos = 1/sqrt 2: alpha = (1 - 0.707107) / 2 = 0.146447; cross z = -10 -> s_alpha -1.
  const VisionReading r = sense_light(Vector3d(3, 4, 0.5), Matrix3d::Identity(),
                                      Vector3d(13, 14, 0.5), spec_r20());
  EXPECT_NEAR(r.distance_m, 14.142136, kTol);
  EXPECT_NEAR(r.d_n, 0.907118, kTol);
  EXPECT_NEAR(r.alpha, 0.146447, kTol);
  EXPECT_EQ(r.s_alpha, -1.0);
  EXPECT_NEAR(r.svd, -0.907118, kTol);

  // Same bearing, light 10 m higher: d = sqrt(300) = 17.320508 changes d_n
  // (ln 18.320508 / ln 20 = 0.970721), the planar angle does not.
  const VisionReading high = sense_light(Vector3d(3, 4, 0.5), Matrix3d::Identity(),
                                         Vector3d(13, 14, 10.5), spec_r20());
  EXPECT_NEAR(high.distance_m, 17.320508, kTol);
  EXPECT_NEAR(high.d_n, 0.970721, kTol);
  EXPECT_NEAR(high.alpha, 0.146447, kTol);
}

TEST(Vision, LightBehindGivesAlphaOne) {
  // v = (-10, 0, 0): cos = -1 -> alpha = (1 + 1) / 2 = 1; cross = 0 -> s_alpha +1.
  const VisionReading r = sense_light(Vector3d::Zero(), Matrix3d::Identity(),
                                      Vector3d(-10, 0, 0), spec_r20());
  EXPECT_NEAR(r.alpha, 1.0, kTol);
  EXPECT_EQ(r.s_alpha, 1.0);
  EXPECT_NEAR(r.sva, 1.0, kTol);
}

TEST(Vision, YawedBodyMeasuresHeadingFromItsOwnXAxis) {
  // Body yawed +90 deg: x = (0, 1, 0). Light at (10, 0, 0): alpha = 0.5;
  // cross(v, x) = (10,0,0) x (0,1,0) = (0, 0, 10) -> s_alpha +1 (x is left of v).
  const VisionReading r = sense_light(Vector3d::Zero(), rot(std::numbers::pi / 2, Vector3d::UnitZ()),
                                      Vector3d(10, 0, 0), spec_r20());
  EXPECT_NEAR(r.alpha, 0.5, kTol);
  EXPECT_EQ(r.s_alpha, 1.0);
  // Yawed 180 deg: x = (-1, 0, 0) points away from the light: alpha 1.
  const VisionReading away = sense_light(Vector3d::Zero(), rot(std::numbers::pi, Vector3d::UnitZ()),
                                         Vector3d(10, 0, 0), spec_r20());
  EXPECT_NEAR(away.alpha, 1.0, kTol);
}

TEST(Vision, FlippedBodyGivesNegativeBetaSign) {
  // Rolled 180 deg about x: z = (0, 0, -1). z_p = 0 -> beta = 1; s_beta = sign(-1) = -1.
  // svaz = -1. x is unchanged, so the heading is still aligned (alpha 0).
  const VisionReading r = sense_light(Vector3d::Zero(), rot(std::numbers::pi, Vector3d::UnitX()),
                                      Vector3d(10, 0, 0), spec_r20());
  EXPECT_NEAR(r.beta, 1.0, kTol);
  EXPECT_EQ(r.s_beta, -1.0);
  EXPECT_NEAR(r.svaz, -1.0, kTol);
  EXPECT_NEAR(r.alpha, 0.0, kTol);
}

TEST(Vision, BodyLyingOnItsSideGivesBetaZero) {
  // Rolled 90 deg about x: z = (0, -1, 0) lies in the plane: z_p = z ->
  // beta = 1 - 1 = 0; dot(z, n) = 0 -> s_beta = +1; svaz = 0.
  const VisionReading r = sense_light(Vector3d::Zero(), rot(std::numbers::pi / 2, Vector3d::UnitX()),
                                      Vector3d(10, 0, 0), spec_r20());
  EXPECT_NEAR(r.beta, 0.0, kTol);
  EXPECT_EQ(r.s_beta, 1.0);
  EXPECT_NEAR(r.svaz, 0.0, kTol);
}

TEST(Vision, TiltedBodyGivesIntermediateBeta) {
  // Pitched 60 deg about y: z = (sin 60, 0, cos 60) = (0.866025, 0, 0.5),
  // unit(z_p) = (1, 0, 0): beta = 1 - 0.866025 = 0.133975; s_beta = +1.
  // x = (cos 60, 0, -sin 60) projects to +x: alpha 0 toward (10, 0, 0).
  const VisionReading r = sense_light(Vector3d::Zero(), rot(std::numbers::pi / 3, Vector3d::UnitY()),
                                      Vector3d(10, 0, 0), spec_r20());
  EXPECT_NEAR(r.beta, 0.133975, kTol);
  EXPECT_EQ(r.s_beta, 1.0);
  EXPECT_NEAR(r.svaz, 0.133975, kTol);
  EXPECT_NEAR(r.alpha, 0.0, kTol);
}

TEST(Vision, BeyondRadiusDistanceSaturatesAndAnglesFollowTheSetting) {
  // v = (0, 30, 0): d = 30 > r; ln 31 / ln 20 = 1.146 -> d_n = 1.
  // alpha = 0.5, s_alpha = -1 (light on the left).
  proto::LightSpec spec = spec_r20();
  VisionReading r = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(0, 30, 0), spec);
  EXPECT_FALSE(r.in_range);
  EXPECT_EQ(r.d_n, 1.0);
  EXPECT_NEAR(r.sva, 0.5, kTol);
  EXPECT_EQ(r.svd, -1.0);

  spec.angles_beyond_radius = false;
  r = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(0, 30, 0), spec);
  EXPECT_FALSE(r.in_range);
  EXPECT_EQ(r.sva, 0.0);  // no direction beyond r
  EXPECT_EQ(r.svd, 1.0);  // distance only: d_n
  EXPECT_NEAR(r.svaz, 1.0, kTol);  // tilt does not depend on the light

  // Inside the radius the setting changes nothing: v = (0, 10, 0) as before.
  r = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(0, 10, 0), spec);
  EXPECT_TRUE(r.in_range);
  EXPECT_NEAR(r.sva, 0.5, kTol);
  EXPECT_NEAR(r.svd, -0.800437, kTol);
}

TEST(Vision, AtTheRadiusDistanceIsOne) {
  // d = 19: ln 20 / ln 20 = 1 exactly at d + 1 = r.
  const VisionReading r = sense_light(Vector3d::Zero(), Matrix3d::Identity(),
                                      Vector3d(19, 0, 0), spec_r20());
  EXPECT_NEAR(r.d_n, 1.0, 1e-12);
  EXPECT_TRUE(r.in_range);
}

TEST(Vision, DegenerateGeometryIsDefined) {
  // Light straight above: v = (0, 0, 5), v_p = 0 -> alpha 0.5;
  // cross(v, x) = (0, 5, 0), dot n = 0 -> s_alpha +1; d_n = ln 6 / ln 20 = 0.598104.
  VisionReading r = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(0, 0, 5), spec_r20());
  EXPECT_NEAR(r.alpha, 0.5, kTol);
  EXPECT_EQ(r.s_alpha, 1.0);
  EXPECT_NEAR(r.d_n, 0.598104, kTol);
  EXPECT_NEAR(r.svd, 0.598104, kTol);

  // Light at the sensor: d = 0, d_n = ln 1 / ln 20 = 0, alpha 0.5.
  r = sense_light(Vector3d(1, 2, 3), Matrix3d::Identity(), Vector3d(1, 2, 3), spec_r20());
  EXPECT_EQ(r.distance_m, 0.0);
  EXPECT_EQ(r.d_n, 0.0);
  EXPECT_NEAR(r.alpha, 0.5, kTol);
  EXPECT_EQ(r.svd, 0.0);

  // Body x axis vertical (pitched -90 deg about y: x = (0, 0, 1)): x_p = 0 -> alpha 0.5.
  // z = (-1, 0, 0) lies in the plane: beta 0.
  r = sense_light(Vector3d::Zero(), rot(-std::numbers::pi / 2, Vector3d::UnitY()),
                  Vector3d(10, 0, 0), spec_r20());
  EXPECT_NEAR(r.alpha, 0.5, kTol);
  EXPECT_NEAR(r.beta, 0.0, kTol);
}

// The readings of LightSpec (distance, alpha_range, beta_signed); each test
// takes a pose computed above and changes one reading.

TEST(VisionReadings, InverseDistanceGrowsAsTheLightNears) {
  // Light 10 m to the left, v = (0, 10, 0): d_n = ln 11 / ln 20 = 0.800437,
  // s_alpha = -1 (LightToTheLeftGivesNegativeSign). Inverse reading:
  // 1 - 0.800437 = 0.199563, svd = -0.199563.
  proto::LightSpec spec = spec_r20();
  spec.distance = proto::DistanceReading::kInverse;
  const VisionReading far = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(0, 10, 0), spec);
  EXPECT_NEAR(far.d_n, 0.800437, kTol);  // d_n itself is unchanged
  EXPECT_NEAR(far.distance_reading, 0.199563, kTol);
  EXPECT_NEAR(far.svd, -0.199563, kTol);
  // 2 m to the left: d_n = ln 3 / ln 20 = 1.098612 / 2.995732 = 0.366726;
  // 1 - 0.366726 = 0.633274: nearer reads larger (the log reading reads smaller).
  const VisionReading near = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(0, 2, 0), spec);
  EXPECT_NEAR(near.svd, -0.633274, kTol);
  EXPECT_GT(std::abs(near.svd), std::abs(far.svd));
  // Light at the sensor: d_n = 0, so the inverse reading is 1 (s_alpha +1).
  const VisionReading at = sense_light(Vector3d(1, 2, 3), Matrix3d::Identity(), Vector3d(1, 2, 3), spec);
  EXPECT_EQ(at.svd, 1.0);
  // The other neurons do not depend on the distance reading.
  EXPECT_NEAR(far.sva, 0.5, kTol);
  EXPECT_NEAR(far.svaz, 1.0, kTol);
}

TEST(VisionReadings, InverseDistanceBeyondTheRadius) {
  // v = (0, 30, 0) beyond r = 20: d_n = 1, so the inverse reading is 0;
  // with angles: svd = s_alpha * 0 = -0 (compares equal to 0); without
  // angles: svd = the reading unsigned, 0, and sva = 0.
  proto::LightSpec spec = spec_r20();
  spec.distance = proto::DistanceReading::kInverse;
  VisionReading r = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(0, 30, 0), spec);
  EXPECT_EQ(r.svd, 0.0);
  EXPECT_NEAR(r.sva, 0.5, kTol);
  spec.angles_beyond_radius = false;
  r = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(0, 30, 0), spec);
  EXPECT_EQ(r.svd, 0.0);
  EXPECT_EQ(r.sva, 0.0);
}

TEST(VisionReadings, FullAlphaRangeIsTheUnhalvedHeadingError) {
  proto::LightSpec spec = spec_r20();
  spec.alpha_range = proto::AlphaRange::kFull;
  // 45 deg to the left (LightFortyFiveDegreesLeftAndRaised): 1 - cos 45 =
  // 1 - 0.707107 = 0.292893 (half: 0.146447).
  VisionReading r = sense_light(Vector3d(3, 4, 0.5), Matrix3d::Identity(), Vector3d(13, 14, 0.5), spec);
  EXPECT_NEAR(r.alpha, 0.292893, kTol);
  EXPECT_NEAR(r.sva, 0.292893, kTol);
  // Light behind: 1 - (-1) = 2; to the side: 1 - 0 = 1.
  r = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(-10, 0, 0), spec);
  EXPECT_NEAR(r.sva, 2.0, kTol);
  r = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(0, -10, 0), spec);
  EXPECT_NEAR(r.sva, 1.0, kTol);
  // Degenerate (light straight above): the middle of [0, 2], 1.
  r = sense_light(Vector3d::Zero(), Matrix3d::Identity(), Vector3d(0, 0, 5), spec);
  EXPECT_EQ(r.alpha, 1.0);
  // The signed distance does not depend on alpha's range: -d_n = -0.907118.
  r = sense_light(Vector3d(3, 4, 0.5), Matrix3d::Identity(), Vector3d(13, 14, 0.5), spec);
  EXPECT_NEAR(r.svd, -0.907118, kTol);
}

TEST(VisionReadings, UnsignedBetaDropsTheFlipSign) {
  // Flipped body (FlippedBodyGivesNegativeBetaSign): beta = 1, s_beta = -1;
  // signed svaz = -1, unsigned svaz = beta = 1.
  proto::LightSpec spec = spec_r20();
  spec.beta_signed = false;
  VisionReading r = sense_light(Vector3d::Zero(), rot(std::numbers::pi, Vector3d::UnitX()), Vector3d(10, 0, 0), spec);
  EXPECT_EQ(r.s_beta, -1.0);
  EXPECT_NEAR(r.svaz, 1.0, kTol);
  // Pitched 120 deg about y: z = (sin 120, 0, cos 120) = (0.866025, 0, -0.5):
  // beta = 1 - 0.866025 = 0.133975, s_beta = -1. Signed: -0.133975; unsigned: 0.133975.
  r = sense_light(Vector3d::Zero(), rot(2 * std::numbers::pi / 3, Vector3d::UnitY()), Vector3d(10, 0, 0), spec);
  EXPECT_EQ(r.s_beta, -1.0);
  EXPECT_NEAR(r.svaz, 0.133975, kTol);
  spec.beta_signed = true;
  r = sense_light(Vector3d::Zero(), rot(2 * std::numbers::pi / 3, Vector3d::UnitY()), Vector3d(10, 0, 0), spec);
  EXPECT_NEAR(r.svaz, -0.133975, kTol);
}

TEST(VisionReadings, DefaultsAreTheFirstReadingBitForBit) {
  // The defaults are log / half / signed; the explicit same values give the
  // same bits as a default-constructed spec over random poses.
  Rng rng(11);
  proto::LightSpec defaults = spec_r20();
  proto::LightSpec explicit_spec = spec_r20();
  explicit_spec.distance = proto::DistanceReading::kLog;
  explicit_spec.alpha_range = proto::AlphaRange::kHalf;
  explicit_spec.beta_signed = true;
  EXPECT_EQ(defaults.distance, proto::DistanceReading::kLog);
  EXPECT_EQ(defaults.alpha_range, proto::AlphaRange::kHalf);
  EXPECT_TRUE(defaults.beta_signed);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
    const Vector3d light(rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(0, 3));
    const VisionReading a = sense_light(Vector3d::Zero(), q.toRotationMatrix(), light, defaults);
    const VisionReading b = sense_light(Vector3d::Zero(), q.toRotationMatrix(), light, explicit_spec);
    ASSERT_EQ(a.sva, b.sva);
    ASSERT_EQ(a.svd, b.svd);
    ASSERT_EQ(a.svaz, b.svaz);
    // The half range is the full one halved, bit for bit.
    proto::LightSpec full = defaults;
    full.alpha_range = proto::AlphaRange::kFull;
    ASSERT_EQ(sense_light(Vector3d::Zero(), q.toRotationMatrix(), light, full).alpha / 2.0, a.alpha);
  }
}

TEST(VisionReadings, OutputsStayInEachReadingsRange) {
  // svd in [-1, 1] either way; sva in [0, 1] ("half") or [0, 2] ("full");
  // svaz in [-1, 1] signed, [0, 1] unsigned.
  Rng rng(13);
  for (int i = 0; i < 1000; ++i) {
    proto::LightSpec spec = spec_r20();
    spec.distance = i % 2 == 0 ? proto::DistanceReading::kLog : proto::DistanceReading::kInverse;
    spec.alpha_range = (i / 2) % 2 == 0 ? proto::AlphaRange::kHalf : proto::AlphaRange::kFull;
    spec.beta_signed = (i / 4) % 2 == 0;
    spec.angles_beyond_radius = (i / 8) % 2 == 0;
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
    const Vector3d light(rng.uniform(-40, 40), rng.uniform(-40, 40), rng.uniform(-2, 5));
    const VisionReading r = sense_light(Vector3d::Zero(), q.toRotationMatrix(), light, spec);
    const double alpha_max = spec.alpha_range == proto::AlphaRange::kFull ? 2.0 : 1.0;
    ASSERT_GE(r.sva, 0.0);
    ASSERT_LE(r.sva, alpha_max);
    ASSERT_GE(r.svd, -1.0);
    ASSERT_LE(r.svd, 1.0);
    ASSERT_GE(r.svaz, spec.beta_signed ? -1.0 : 0.0);
    ASSERT_LE(r.svaz, 1.0);
    ASSERT_NEAR(std::abs(r.svd) + (spec.distance == proto::DistanceReading::kInverse ? r.d_n : -r.d_n),
                spec.distance == proto::DistanceReading::kInverse ? 1.0 : 0.0, 1e-15);
  }
}

TEST(Vision, OutputsAlwaysInRange) {
  Rng rng(7);
  proto::LightSpec spec = spec_r20();
  for (int i = 0; i < 2000; ++i) {
    spec.angles_beyond_radius = (i % 2) == 0;
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(rng.normal(), rng.normal(), rng.normal(), rng.normal()).normalized();
    const Vector3d sensor(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(0, 2));
    // Some lights at the sensor or straight above it, the rest anywhere within 60 m.
    Vector3d light = sensor;
    if (i % 10 == 1) light.z() += rng.uniform(0, 10);
    if (i % 10 > 1) light += Vector3d(rng.uniform(-60, 60), rng.uniform(-60, 60), rng.uniform(-5, 5));
    const VisionReading r = sense_light(sensor, q.toRotationMatrix(), light, spec);
    ASSERT_GE(r.d_n, 0.0);
    ASSERT_LE(r.d_n, 1.0);
    ASSERT_GE(r.alpha, 0.0);
    ASSERT_LE(r.alpha, 1.0);
    ASSERT_GE(r.beta, 0.0);
    ASSERT_LE(r.beta, 1.0);
    ASSERT_TRUE(r.s_alpha == 1.0 || r.s_alpha == -1.0);
    ASSERT_TRUE(r.s_beta == 1.0 || r.s_beta == -1.0);
    for (double out : {r.sva, r.svd, r.svaz}) {
      ASSERT_TRUE(std::isfinite(out));
      ASSERT_GE(out, -1.0);
      ASSERT_LE(out, 1.0);
    }
    ASSERT_GE(r.sva, 0.0);
  }
}

}  // namespace
}  // namespace mg::worker
