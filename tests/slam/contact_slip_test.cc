// Specifies slam/contact_slip.h: one unknown scale error per wheel over a contact episode.
#include "slam/contact_slip.h"

#include <cmath>

#include <gtest/gtest.h>

#include "slam/ekf_slam.h"

namespace irslam::slam {
namespace {

TEST(ContactSlipTest, EpisodeVarianceIsSigmaSquaredTimesTheSquaredCountTotal) {
  // A pinned robot turning in place: left −2, right +5 counts per interval for 250 intervals.
  // A scale error s common to the episode gives the total error s·Σ|u|: variance
  // σ_s² (Σ|u|)² = 0.25 · 500² (left) and 0.25 · 1250² (right), at every point of the
  // episode, not σ_s² Σ u² as independent intervals would.
  ContactSlip slip(0.5);
  double left = 0.0, right = 0.0;
  for (int k = 1; k <= 250; ++k) {
    const Eigen::Matrix2d q = slip.Next(true, -2.0, 5.0);
    EXPECT_EQ(q(0, 1), 0.0);
    left += q(0, 0);
    right += q(1, 1);
    if (k == 100) {
      EXPECT_NEAR(left, 0.25 * 200.0 * 200.0, 1e-9);
      EXPECT_NEAR(right, 0.25 * 500.0 * 500.0, 1e-9);
    }
  }
  EXPECT_NEAR(left, 0.25 * 500.0 * 500.0, 1e-9);
  EXPECT_NEAR(right, 0.25 * 1250.0 * 1250.0, 1e-9);
}

TEST(ContactSlipTest, ReleaseEndsTheEpisodeAndFreeDrivingAddsNothing) {
  ContactSlip slip(0.5);
  for (int k = 0; k < 10; ++k) slip.Next(true, 4.0, 4.0);
  EXPECT_EQ(slip.Next(false, 4.0, 4.0), Eigen::Matrix2d::Zero());
  // A new episode starts from zero: its first interval adds σ_s² u².
  EXPECT_NEAR(slip.Next(true, 4.0, 4.0)(0, 0), 0.25 * 16.0, 1e-12);
  ContactSlip off(0.0);
  EXPECT_EQ(off.Next(true, 4.0, 4.0), Eigen::Matrix2d::Zero());
}

TEST(ContactSlipTest, TheFiltersHeadingVarianceGrowsByTheEpisodesTurn) {
  // No odometry noise but the episode's: turning in place by u counts per wheel (−u, +u),
  // Δθ = 2·u·m/b per interval, so a scale error s on both wheels (independent) gives
  // Var θ = (m/b)² (Var e_L + Var e_R) = (m/b)² · 2 σ_s² (N u)² after N intervals.
  RobotModel robot;
  EkfSlam filter(robot, OdometryNoise{0.0, 0.0}, JacobianMode::kFej, Pose2{});
  ContactSlip slip(0.5);
  const double u = 4.0;
  const int n = 200;
  for (int k = 0; k < n; ++k) filter.Predict(-u, u, slip.Next(true, -u, u));
  const double m_over_b = robot.metres_per_count() / robot.wheel_base_m;
  const double expected = m_over_b * m_over_b * 2.0 * 0.25 * (n * u) * (n * u);
  EXPECT_NEAR(filter.pose_covariance()(2, 2), expected, 1e-9 * expected);
}

}  // namespace
}  // namespace irslam::slam
