// Specifies slam/corner_model.h: SPEC §5.2 corner segments A / B, concave and convex.
#include "slam/corner_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"
#include "tests/slam/numeric_diff.h"

namespace irslam::slam {
namespace {

using testing::NumericJacobian;

double RayLineDistance(Vec2 o, double beam_rad, Vec2 q, Vec2 d) {
  return Cross(q - o, d) / Cross(UnitVector(beam_rad), d);
}

Vec2 SensorOrigin(const Eigen::Vector3d& pose, const SensorModel& s) {
  return Pose2{pose(0), pose(1), pose(2)} * Vec2{s.robot_from_sensor.x, s.robot_from_sensor.y};
}

// A room's corner at (4, 0): walls y = 0 (incoming, along +x) and x = 4 (outgoing, along +y).
// As a concave corner: φ_c = 90° so that A runs up along x = 4 and B runs along −x on y = 0.
const Eigen::Vector3d kRoomCorner(4.0, 0.0, DegToRad(90.0));

TEST(CornerModelTest, ConcaveSegmentsAreTheTwoRoomWalls) {
  const SensorModel sensor{Pose2{0.12, -0.12, DegToRad(-45.0)}};
  const Eigen::Vector3d pose(3.6, 0.35, DegToRad(0.0));
  const Vec2 o = SensorOrigin(pose, sensor);
  const double beam = pose(2) + sensor.robot_from_sensor.theta_rad;
  const RangePrediction on_b = PredictCornerRange(pose, kRoomCorner, CornerType::kConcave,
                                                  CornerSegment::kB, sensor);
  EXPECT_NEAR(on_b.range_m, RayLineDistance(o, beam, {4, 0}, {1, 0}), 1e-12);
  EXPECT_TRUE(on_b.valid);
  EXPECT_NEAR(on_b.along_m, 4.0 - (o.x + on_b.range_m * std::cos(beam)), 1e-12);

  const Eigen::Vector3d facing_corner(3.7, 0.35, DegToRad(40.0));
  const Vec2 o2 = SensorOrigin(facing_corner, sensor);
  const RangePrediction on_a = PredictCornerRange(facing_corner, kRoomCorner,
                                                  CornerType::kConcave, CornerSegment::kA, sensor);
  EXPECT_NEAR(on_a.range_m, RayLineDistance(o2, DegToRad(-5.0), {4, 0}, {0, 1}), 1e-12);
  EXPECT_TRUE(on_a.valid);
  EXPECT_GT(on_a.along_m, 0.0);
}

TEST(CornerModelTest, ConvexCornerIsSeenFromOutsideOnly) {
  // A box occupying x ≥ 4, y ≥ 0 (Q solid) with φ_c = 0: A along +x on y = 0, B along +y on x = 4.
  const Eigen::Vector3d box(4.0, 0.0, 0.0);
  const SensorModel sensor{Pose2{0.0, -0.17, DegToRad(-90.0)}};
  // Robot below the box (y < 0), driving −x, its right side looks at +y.
  const Eigen::Vector3d pose(4.5, -0.4, DegToRad(180.0));
  const RangePrediction a = PredictCornerRange(pose, box, CornerType::kConvex, CornerSegment::kA, sensor);
  EXPECT_NEAR(a.range_m, 0.4 - 0.17, 1e-12);
  EXPECT_TRUE(a.valid);
  EXPECT_NEAR(a.along_m, 0.5, 1e-12);
  // The same geometry read as a concave corner puts the sensor on the solid side.
  EXPECT_FALSE(PredictCornerRange(pose, box, CornerType::kConcave, CornerSegment::kA, sensor).valid);
  // Robot left of the box looking +x at x = 4 hits B.
  const Eigen::Vector3d left(3.5, 0.6, DegToRad(90.0));
  const RangePrediction b = PredictCornerRange(left, box, CornerType::kConvex, CornerSegment::kB, sensor);
  EXPECT_NEAR(b.range_m, 0.5 - 0.17, 1e-12);
  EXPECT_TRUE(b.valid);
  EXPECT_NEAR(b.along_m, 0.6, 1e-12);
}

TEST(CornerModelTest, SegmentWallsAreCanonical) {
  // Concave room corner: B comes in along +x (r = 0, φ = 0), A goes out along +y (x = 4).
  const Eigen::Vector2d b = CornerSegmentWall(kRoomCorner, CornerType::kConcave, CornerSegment::kB);
  EXPECT_NEAR(b(0), 0.0, 1e-12);
  EXPECT_NEAR(b(1), 0.0, 1e-12);
  const Eigen::Vector2d a = CornerSegmentWall(kRoomCorner, CornerType::kConcave, CornerSegment::kA);
  EXPECT_NEAR(a(1), DegToRad(90.0), 1e-12);
  EXPECT_NEAR(a(0), -4.0, 1e-12);  // n(90°) = (−1, 0): −x = r on x = 4
}

TEST(CornerModelTest, JacobiansMatchFiniteDifferencesForAllSegmentsAndTypes) {
  const SensorModel sensor{Pose2{0.12, -0.12, DegToRad(-45.0)}};
  const Eigen::Vector3d pose(0.3, -0.4, DegToRad(75.0));
  const Eigen::Vector3d corner(1.1, 0.9, DegToRad(-160.0));
  for (CornerType type : {CornerType::kConcave, CornerType::kConvex}) {
    for (CornerSegment segment : {CornerSegment::kA, CornerSegment::kB}) {
      const RangePrediction p = PredictCornerRange(pose, corner, type, segment, sensor);
      const Eigen::MatrixXd Hx = NumericJacobian(
          [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
            return Eigen::VectorXd::Constant(
                1, PredictCornerRange(x, corner, type, segment, sensor).range_m);
          },
          pose);
      const Eigen::MatrixXd Hf = NumericJacobian(
          [&](const Eigen::VectorXd& c) -> Eigen::VectorXd {
            return Eigen::VectorXd::Constant(
                1, PredictCornerRange(pose, c, type, segment, sensor).range_m);
          },
          corner);
      const double scale = 1.0 + std::abs(p.range_m);
      EXPECT_LT((p.H_pose - Hx).cwiseAbs().maxCoeff(), 1e-6 * scale);
      EXPECT_LT((p.H_feature - Hf).cwiseAbs().maxCoeff(), 1e-6 * scale);
    }
  }
}

}  // namespace
}  // namespace irslam::slam
