// Specifies slam/motion_model.h: SPEC §5.1 odometry, its Jacobians and noise.
#include "slam/motion_model.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"
#include "core/random.h"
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

// Hand computation (motion_model.h): at θ = 0, J's columns are k(1/2, 0, ∓1/b) and the lag's
// second moment is [[1/3, 1/4], [1/4, 1/3]], so
//   xx = (k/2)² (1/3 + 1/3 + 2·1/4) = 7k²/24,  θθ = (k/b)² (1/3 + 1/3 − 2·1/4) = (k/b)²/6,
//   xθ = (k²/2b)(−1/3 − 1/4 + 1/4 + 1/3) = 0, nothing across the heading; at θ = 90° the
// along-heading part moves to yy.
TEST(MotionModelTest, CountQuantisationCovarianceIsTheFloorsLagSecondMoment) {
  const RobotModel robot;
  const double k = robot.metres_per_count(), b = robot.wheel_base_m;
  const Eigen::Matrix3d east = CountQuantisationCovariance(0.0, robot);
  EXPECT_NEAR(east(0, 0), 7.0 * k * k / 24.0, 1e-18);
  EXPECT_NEAR(east(2, 2), (k / b) * (k / b) / 6.0, 1e-15);
  EXPECT_NEAR(east(0, 2), 0.0, 1e-18);
  EXPECT_NEAR(east(1, 1), 0.0, 1e-18);
  EXPECT_NEAR(east(0, 1), 0.0, 1e-18);
  const Eigen::Matrix3d north = CountQuantisationCovariance(kPi / 2.0, robot);
  EXPECT_NEAR(north(1, 1), 7.0 * k * k / 24.0, 1e-18);
  EXPECT_NEAR(north(0, 0), 0.0, 1e-18);
  EXPECT_NEAR(north(2, 2), (k / b) * (k / b) / 6.0, 1e-15);
}

// An independent check, the situation of a run's first second: from the known start pose the
// wheels turn by true counts (c_L, c_R), uniform over [0, 8) (under 4 mm of travel), while the
// encoders report their floors. The pose integrated from the floors differs from the true one
// by about J e; over 20 000 draws its second moments along the heading and in heading are the
// term's, and across the heading it is nearly nothing.
TEST(MotionModelTest, CountQuantisationCovarianceDescribesTheFloorsPoseError) {
  const RobotModel robot;
  RandomStream draws(1, "quantisation_test");
  const Eigen::Vector3d start(1.0, -2.0, 0.7);
  const double c = std::cos(start(2)), s = std::sin(start(2));
  double along2 = 0.0, across2 = 0.0, heading2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double left = draws.Uniform(0.0, 8.0), right = draws.Uniform(0.0, 8.0);
    const Eigen::Vector3d truth = PropagatePose(start, left, right, robot);
    const Eigen::Vector3d counted = PropagatePose(start, std::floor(left), std::floor(right), robot);
    const Eigen::Vector2d d = truth.head<2>() - counted.head<2>();
    const double along = d.x() * c + d.y() * s, across = -d.x() * s + d.y() * c;
    const double dheading = WrapAngle(truth(2) - counted(2));
    along2 += along * along;
    across2 += across * across;
    heading2 += dheading * dheading;
  }
  const Eigen::Matrix3d term = CountQuantisationCovariance(start(2), robot);
  const Eigen::Vector2d heading_dir(c, s);
  const double term_along = heading_dir.dot(term.topLeftCorner<2, 2>() * heading_dir);
  EXPECT_NEAR(along2 / n / term_along, 1.0, 0.03);
  EXPECT_NEAR(heading2 / n / term(2, 2), 1.0, 0.03);
  EXPECT_LT(across2 / n, 0.01 * term_along);
}

// Over a long drive the floors' heading lag stays bounded: the counted heading telescopes, so
// after 20 000 intervals of a curve (4.37 and 3.91 counts per interval) it is still under a
// count's worth, k/b, instead of growing like a random walk.
TEST(MotionModelTest, CountQuantisationHeadingLagIsBounded) {
  const RobotModel robot;
  Eigen::Vector3d truth(0.0, 0.0, 0.3), counted = truth;
  double angle_left = 0.0, angle_right = 0.0, floor_left = 0.0, floor_right = 0.0, max_heading = 0.0;
  for (int i = 0; i < 20000; ++i) {
    angle_left += 4.37;
    angle_right += 3.91;
    const double next_left = std::floor(angle_left), next_right = std::floor(angle_right);
    truth = PropagatePose(truth, 4.37, 3.91, robot);
    counted = PropagatePose(counted, next_left - floor_left, next_right - floor_right, robot);
    floor_left = next_left;
    floor_right = next_right;
    max_heading = std::max(max_heading, std::abs(WrapAngle(truth(2) - counted(2))));
  }
  EXPECT_LT(max_heading, 1.01 * robot.metres_per_count() / robot.wheel_base_m);
}

}  // namespace
}  // namespace irslam::slam
