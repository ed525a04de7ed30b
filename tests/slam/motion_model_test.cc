// Specifies slam/motion_model.h: SPEC §5.1 odometry, its Jacobians and noise.
#include "slam/motion_model.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"
#include "tests/slam/numeric_diff.h"

namespace irslam::slam {
namespace {

using testing::NumericJacobian;

TEST(MotionModelTest, EqualCountsDriveStraightAlongHeading) {
  const RobotModel robot;
  const Eigen::Vector3d pose(1.0, 2.0, DegToRad(30.0));
  const Eigen::Vector3d next = PropagatePose(pose, 100.0, 100.0, robot);
  const double travel = 100.0 * 2.0 * kPi * 0.036 / 508.8;  // Θ = 2πr u / C
  EXPECT_NEAR(next(0), 1.0 + travel * std::cos(DegToRad(30.0)), 1e-12);
  EXPECT_NEAR(next(1), 2.0 + travel * std::sin(DegToRad(30.0)), 1e-12);
  EXPECT_NEAR(next(2), DegToRad(30.0), 1e-12);
}

TEST(MotionModelTest, OppositeCountsTurnOnTheSpotCounterClockwiseForRightForward) {
  const RobotModel robot;
  const Eigen::Vector3d next = PropagatePose(Eigen::Vector3d(0.5, -0.5, 0.0), -50.0, 50.0, robot);
  const double travel = 50.0 * 2.0 * kPi * 0.036 / 508.8;
  EXPECT_NEAR(next(0), 0.5, 1e-12);
  EXPECT_NEAR(next(1), -0.5, 1e-12);
  EXPECT_NEAR(next(2), 2.0 * travel / 0.235, 1e-12);  // Δθ = (Θ_R − Θ_L)/b
}

TEST(MotionModelTest, HeadingIsWrapped) {
  const RobotModel robot;
  const Eigen::Vector3d next = PropagatePose(Eigen::Vector3d(0, 0, kPi - 0.01), -200, 200, robot);
  EXPECT_GT(next(2), -kPi);
  EXPECT_LE(next(2), kPi);
  EXPECT_LT(next(2), 0.0);
}

TEST(MotionModelTest, PoseJacobianMatchesFiniteDifferences) {
  const RobotModel robot;
  for (const auto& [l, r] : {std::pair{30.0, 45.0}, {-12.0, 7.0}, {80.0, 80.0}}) {
    const Eigen::Vector3d pose(0.3, -1.2, 2.5);
    const Eigen::Matrix3d F = MotionJacobianPose(pose, l, r, robot);
    const Eigen::MatrixXd Fn = NumericJacobian(
        [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
          return PropagatePose(x, l, r, robot);
        },
        pose);
    EXPECT_LT((F - Fn).cwiseAbs().maxCoeff(), 1e-8) << "u = " << l << ", " << r;
  }
}

TEST(MotionModelTest, CountJacobianMatchesFiniteDifferences) {
  const RobotModel robot;
  for (const auto& [l, r] : {std::pair{30.0, 45.0}, {-12.0, 7.0}, {80.0, 80.0}}) {
    const Eigen::Vector3d pose(0.3, -1.2, -2.9);
    const Eigen::Matrix<double, 3, 2> G = MotionJacobianCounts(pose, l, r, robot);
    const Eigen::MatrixXd Gn = NumericJacobian(
        [&](const Eigen::VectorXd& u) -> Eigen::VectorXd {
          return PropagatePose(pose, u(0), u(1), robot);
        },
        Eigen::Vector2d(l, r), 1e-4);
    EXPECT_LT((G - Gn).cwiseAbs().maxCoeff(), 1e-9) << "u = " << l << ", " << r;
  }
}

TEST(MotionModelTest, NoiseGrowsWithCounts) {
  const OdometryNoise noise{0.05, 0.3};
  const Eigen::Matrix2d Q = OdometryCovariance(100.0, -20.0, noise);
  EXPECT_DOUBLE_EQ(Q(0, 0), std::pow(0.05 * 100.0 + 0.3, 2));
  EXPECT_DOUBLE_EQ(Q(1, 1), std::pow(0.05 * 20.0 + 0.3, 2));
  EXPECT_DOUBLE_EQ(Q(0, 1), 0.0);
}

TEST(MotionModelTest, TurningAndCorrelationFollowEachWheel) {
  // σ_u = a|u| + c t + b with t = |u_R − u_L|/2, by hand; the off-diagonal ρ σ_L σ_R carries
  // the sign of u_L u_R: driving forward both wheels slip alike (+), in a pivot the same
  // slip is opposite in counts (−), a standing wheel has no correlated slip (0).
  OdometryNoise noise{0.05, 0.3};
  noise.c_u = 0.1;
  noise.correlation = 0.5;
  const Eigen::Matrix2d pivot = OdometryCovariance(-10.0, 10.0, noise);
  const double s = 0.05 * 10.0 + 0.1 * 10.0 + 0.3;
  EXPECT_DOUBLE_EQ(pivot(0, 0), s * s);
  EXPECT_DOUBLE_EQ(pivot(1, 1), s * s);
  EXPECT_DOUBLE_EQ(pivot(0, 1), -0.5 * s * s);
  const Eigen::Matrix2d forward = OdometryCovariance(8.0, 12.0, noise);
  const double sl = 0.05 * 8.0 + 0.1 * 2.0 + 0.3, sr = 0.05 * 12.0 + 0.1 * 2.0 + 0.3;
  EXPECT_DOUBLE_EQ(forward(0, 0), sl * sl);
  EXPECT_DOUBLE_EQ(forward(1, 1), sr * sr);
  EXPECT_DOUBLE_EQ(forward(0, 1), 0.5 * sl * sr);
  EXPECT_DOUBLE_EQ(OdometryCovariance(0.0, 6.0, noise)(0, 1), 0.0);
}

}  // namespace
}  // namespace irslam::slam
