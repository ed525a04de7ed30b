// Specifies slam/trajectory_evaluation.h: ATE, RPE and pose NEES (SPEC §6).
#include "slam/trajectory_evaluation.h"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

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

// IsPositiveDefinite decides "smallest eigenvalue of the correlation matrix above 1e-9"; it
// skips the eigenvalue solver where the answer is certain. Against the solver itself, on
// covariances built with a known smallest correlation eigenvalue from 1e-13 to 1, both
// sides of the threshold, over every scale and orientation: the same answer every time.
TEST(TrajectoryEvaluationTest, PositiveDefinitenessAgreesWithTheEigenvaluesAtTheThreshold) {
  auto by_solver = [](const Eigen::Matrix3d& P) {
    const Eigen::Vector3d s = P.diagonal().cwiseSqrt().cwiseInverse();
    const Eigen::Matrix3d C = s.asDiagonal() * P * s.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (C + C.transpose()),
                                                             Eigen::EigenvaluesOnly);
    return eig.eigenvalues()(0) > 1e-9;
  };
  std::uint64_t state = 12345;
  auto uniform = [&state] {  // SplitMix64 → [0, 1)
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  int positive = 0, negative = 0;
  for (int n = 0; n < 20000; ++n) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5,
                                                    uniform() - 0.5).normalized();
    const double smallest = std::pow(10.0, -13.0 + 13.0 * uniform());
    const Eigen::Vector3d lambda(smallest, 0.05 + 2.0 * uniform(), 0.05 + 2.0 * uniform());
    const Eigen::Matrix3d C = q.toRotationMatrix() * lambda.asDiagonal() * q.toRotationMatrix().transpose();
    // Any per-axis scale (metres and radians, tiny to large): the decision is scale-free.
    const Eigen::Vector3d scale(std::pow(10.0, -6.0 + 6.0 * uniform()), std::pow(10.0, -6.0 + 6.0 * uniform()),
                                std::pow(10.0, -4.0 + 4.0 * uniform()));
    const Eigen::Matrix3d P = scale.asDiagonal() * C * scale.asDiagonal();
    const bool expected = by_solver(P);
    ASSERT_EQ(IsPositiveDefinite(P), expected) << "case " << n << ", smallest eigenvalue " << smallest;
    (expected ? positive : negative) += 1;
  }
  // Both answers occur often: the threshold was crossed, not avoided.
  EXPECT_GT(positive, 5000);
  EXPECT_GT(negative, 5000);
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
