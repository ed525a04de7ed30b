// Specifies slam/wall_model.h: SPEC §5.2 wall range with the sensor mount offset.
#include "slam/wall_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"
#include "tests/slam/numeric_diff.h"

namespace irslam::slam {
namespace {

using testing::NumericJacobian;

// Ray–line intersection written independently: o + t·u(β) on the line through q along d.
double RayLineDistance(Vec2 o, double beam_rad, Vec2 q, Vec2 d) {
  const Vec2 u = UnitVector(beam_rad);
  return Cross(q - o, d) / Cross(u, d);
}

TEST(WallModelTest, RangeEqualsRayLineIntersection) {
  const SensorModel sensor{Pose2{0.1, -0.12, DegToRad(-45.0)}};
  const Eigen::Vector3d pose(1.0, 0.5, DegToRad(10.0));
  // The floor wall y = 0 runs along +x with free space above: (r, φ) = (0, 0).
  const RangePrediction p = PredictWallRange(pose, Eigen::Vector2d(0.0, 0.0), sensor);
  const Pose2 world_from_robot{pose(0), pose(1), pose(2)};
  const Vec2 o = world_from_robot * Vec2{0.1, -0.12};
  EXPECT_NEAR(p.range_m, RayLineDistance(o, pose(2) + DegToRad(-45.0), {0, 0}, {1, 0}), 1e-12);
  EXPECT_TRUE(p.valid);
}

TEST(WallModelTest, RangeIsInvariantToFlippingTheLineButValidityIsNot) {
  const SensorModel sensor{Pose2{0.0, -0.17, DegToRad(-90.0)}};
  const Eigen::Vector3d pose(0.4, 2.0, DegToRad(-90.0));  // facing −y, right side looks to −x
  // Wall x = 0 with free space at x > 0: direction −90° (n(−90°) = (1, 0)), r = 0.
  const Eigen::Vector2d wall(0.0, DegToRad(-90.0));
  const RangePrediction p = PredictWallRange(pose, wall, sensor);
  EXPECT_NEAR(p.range_m, 0.4 - 0.17, 1e-12);
  EXPECT_TRUE(p.valid);
  const RangePrediction flipped = PredictWallRange(pose, Eigen::Vector2d(0.0, DegToRad(90.0)), sensor);
  EXPECT_NEAR(flipped.range_m, p.range_m, 1e-12);
  EXPECT_FALSE(flipped.valid);  // the sensor would be on the solid side
}

TEST(WallModelTest, GrazingBeamIsInvalid) {
  const SensorModel sensor{Pose2{0.0, 0.0, 0.0}};
  // Beam at 80° from the wall normal: incidence beyond 70°.
  const Eigen::Vector3d pose(0.0, 0.5, DegToRad(-10.0));
  const RangePrediction p = PredictWallRange(pose, Eigen::Vector2d(0.0, 0.0), sensor);
  EXPECT_GT(p.range_m, 0.0);
  EXPECT_FALSE(p.valid);
  const RangePrediction steep = PredictWallRange(Eigen::Vector3d(0.0, 0.5, DegToRad(-30.0)),
                                                 Eigen::Vector2d(0.0, 0.0), sensor);
  EXPECT_TRUE(steep.valid);
}

TEST(WallModelTest, BeamPointingAwayGivesNegativeRangeAndIsInvalid) {
  const SensorModel sensor{Pose2{0.0, 0.0, 0.0}};
  const RangePrediction p = PredictWallRange(Eigen::Vector3d(0.0, 0.5, DegToRad(60.0)),
                                             Eigen::Vector2d(0.0, 0.0), sensor);
  EXPECT_LT(p.range_m, 0.0);
  EXPECT_FALSE(p.valid);
}

TEST(WallModelTest, JacobiansMatchFiniteDifferences) {
  const SensorModel sensor{Pose2{0.12, -0.12, DegToRad(-45.0)}};
  const Eigen::Vector3d pose(0.7, 1.1, DegToRad(200.0 - 360.0));
  for (const Eigen::Vector2d& wall : {Eigen::Vector2d(-1.3, DegToRad(25.0)),
                                     Eigen::Vector2d(0.8, DegToRad(-120.0)),
                                     Eigen::Vector2d(2.0, DegToRad(90.0))}) {
    const RangePrediction p = PredictWallRange(pose, wall, sensor);
    const Eigen::MatrixXd Hx = NumericJacobian(
        [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          return Eigen::VectorXd::Constant(1, PredictWallRange(x, wall, sensor).range_m);
        },
        pose);
    const Eigen::MatrixXd Hf = NumericJacobian(
        [&](const Eigen::VectorXd& w) -> Eigen::VectorXd {
          return Eigen::VectorXd::Constant(1, PredictWallRange(pose, w, sensor).range_m);
        },
        wall);
    const double scale = 1.0 + std::abs(p.range_m);
    EXPECT_LT((p.H_pose - Hx).cwiseAbs().maxCoeff(), 1e-6 * scale);
    EXPECT_LT((p.H_feature.head<2>() - Hf).cwiseAbs().maxCoeff(), 1e-6 * scale);
  }
}

}  // namespace
}  // namespace irslam::slam
