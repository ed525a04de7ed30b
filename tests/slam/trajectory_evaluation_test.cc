// Specifies slam/trajectory_evaluation.h: ATE, RPE and pose NEES (SPEC §6).
#include "slam/trajectory_evaluation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"

namespace irslam::slam {
namespace {

TEST(TrajectoryEvaluationTest, AteOfAConstantOffsetIsTheOffset) {
  std::vector<TrajectorySample> samples;
  for (int k = 0; k < 100; ++k) {
    const Pose2 truth{0.01 * k, 0.0, 0.0};
    samples.push_back({0.1 * k, truth, Pose2{truth.x + 0.03, truth.y - 0.04, 0.0},
                       Eigen::Matrix3d::Identity()});
  }
  const TrajectoryMetrics m = EvaluateTrajectory(samples);
  EXPECT_NEAR(m.ate_rmse_m, 0.05, 1e-12);
  EXPECT_NEAR(m.final_position_error_m, 0.05, 1e-12);
  EXPECT_NEAR(m.distance_m, 0.99, 1e-12);
  EXPECT_NEAR(m.rpe_translation_per_m, 0.0, 1e-12);  // shifted but not deformed: no relative error
}

TEST(TrajectoryEvaluationTest, RpeMeasuresScaleError) {
  std::vector<TrajectorySample> samples;
  for (int k = 0; k <= 300; ++k) {
    const double x = 0.01 * k;
    samples.push_back({0.1 * k, Pose2{x, 0.0, 0.0}, Pose2{1.02 * x, 0.0, 0.0},
                       Eigen::Matrix3d::Identity()});
  }
  EXPECT_NEAR(EvaluateTrajectory(samples).rpe_translation_per_m, 0.02, 1e-9);
}

TEST(TrajectoryEvaluationTest, NeesIsTheMahalanobisDistanceWithWrappedHeading) {
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  P.diagonal() << 0.01, 0.04, 0.0025;
  const Pose2 truth{1.0, 2.0, kPi - 0.02};
  const Pose2 estimate{1.1, 1.8, -kPi + 0.03};  // heading error −0.05 across the ±π seam
  const PoseNees nees = ComputePoseNees(truth, estimate, P);
  ASSERT_TRUE(nees.valid);
  EXPECT_NEAR(nees.pose, 1.0 + 1.0 + 1.0, 1e-9);
  EXPECT_NEAR(nees.position, 2.0, 1e-9);
  EXPECT_NEAR(nees.heading, 1.0, 1e-9);
  EXPECT_FALSE(ComputePoseNees(truth, estimate, Eigen::Matrix3d::Zero()).valid);
}

// The first step's covariance (one interval of encoder noise) is rank 2 and 10⁻⁴⁴ m² in
// size: a plain Cholesky may accept it, its NEES is meaningless. Such steps are left out of
// every average and counted.
TEST(TrajectoryEvaluationTest, StepsWithoutPositiveDefiniteCovarianceAreExcludedAndCounted) {
  Eigen::Matrix3d singular;  // G Q Gᵀ of one interval: rank 2
  const Eigen::Vector3d g1(1e-22, 0.0, 1e-6), g2(1e-22, 0.0, -1e-6);
  singular = g1 * g1.transpose() + g2 * g2.transpose();
  EXPECT_FALSE(IsPositiveDefinite(singular));
  EXPECT_FALSE(IsPositiveDefinite(Eigen::Matrix3d::Zero()));
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(1, 1) = std::nan("");
  EXPECT_FALSE(IsPositiveDefinite(nan));
  const Eigen::Matrix3d P = Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal();
  EXPECT_TRUE(IsPositiveDefinite(P));
  std::vector<TrajectorySample> samples;
  samples.push_back({0.0, Pose2{0.0, 0.0, 0.0}, Pose2{0.001, 0.0, 0.0}, singular});
  samples.push_back({0.1, Pose2{0.0, 0.0, 0.0}, Pose2{0.01, 0.0, 0.0}, P});  // NEES 1
  samples.push_back({0.2, Pose2{0.0, 0.0, 0.0}, Pose2{0.0, 0.02, 0.0}, P});  // NEES 4
  const TrajectoryMetrics m = EvaluateTrajectory(samples);
  EXPECT_EQ(m.nees_steps, 2);
  EXPECT_EQ(m.nees_steps_excluded, 1);
  EXPECT_NEAR(m.mean_nees_pose, 2.5, 1e-9);
}

}  // namespace
}  // namespace irslam::slam
