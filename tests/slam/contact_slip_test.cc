// Specifies slam/contact_slip.h: one unknown scale error per wheel over a contact episode, the
// two wheels' errors correlated (common mode) or not.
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

// The impact term (OdometryNoise::contact_impact_*): at a contact's onset the filter's
// heading variance grows by σ_θ² and its travel variance by σ_s², once per episode, whatever
// the counts of the interval (here none: the body stopped and the wheels with it).
TEST(ContactSlipTest, ImpactAddsItsHeadingAndTravelVarianceOnceAtEachOnset) {
  RobotModel robot;
  OdometryNoise noise{0.0, 0.0};
  noise.contact_impact_heading_sigma_rad = 0.01;
  noise.contact_impact_along_sigma_m = 0.003;
  const Eigen::Matrix2d q = ContactImpactCountCovariance(noise, robot);
  // By hand: Var(e_R − e_L) (m/b)² = σ_θ², Var(e_R + e_L) (m/2)² = σ_s².
  const double m = robot.metres_per_count(), b = robot.wheel_base_m;
  EXPECT_NEAR((q(0, 0) + q(1, 1) - 2.0 * q(0, 1)) * (m / b) * (m / b), 1e-4, 1e-15);
  EXPECT_NEAR((q(0, 0) + q(1, 1) + 2.0 * q(0, 1)) * (m / 2.0) * (m / 2.0), 9e-6, 1e-17);

  EkfSlam filter(robot, noise, JacobianMode::kFej, Pose2{});  // heading 0: travel is along x
  ContactSlip slip(0.0, 0.0, q);
  EXPECT_EQ(slip.Next(false, 0.0, 0.0), Eigen::Matrix2d::Zero());
  for (int k = 0; k < 5; ++k) filter.Predict(0.0, 0.0, slip.Next(true, 0.0, 0.0));  // one episode
  EXPECT_NEAR(filter.pose_covariance()(2, 2), 1e-4, 1e-12);
  EXPECT_NEAR(filter.pose_covariance()(0, 0), 9e-6, 1e-13);
  EXPECT_NEAR(filter.pose_covariance()(1, 1), 0.0, 1e-15);
  filter.Predict(0.0, 0.0, slip.Next(false, 0.0, 0.0));  // released
  filter.Predict(0.0, 0.0, slip.Next(true, 0.0, 0.0));   // the next contact
  EXPECT_NEAR(filter.pose_covariance()(2, 2), 2e-4, 1e-12);
  EXPECT_NEAR(filter.pose_covariance()(0, 0), 1.8e-5, 1e-13);
}

TEST(ContactSlipTest, CommonModeGivesTheCorrelatedEpisodesCovariance) {
  // Pushing at a constant ratio, 3 and 4 counts per interval for 10 intervals, σ_s = 0.5,
  // ρ = 0.8: S = U = (30, 40), so by hand
  //   Cov(e) = 0.25 · [[900, 0.8·1200], [0.8·1200, 1600]] = [[225, 240], [240, 400]].
  ContactSlip push(0.5, 0.8);
  Eigen::Matrix2d sum = Eigen::Matrix2d::Zero();
  for (int k = 0; k < 10; ++k) sum += push.Next(true, 3.0, 4.0);
  EXPECT_NEAR(sum(0, 0), 225.0, 1e-9);
  EXPECT_NEAR(sum(1, 1), 400.0, 1e-9);
  EXPECT_NEAR(sum(0, 1), 240.0, 1e-9);
  EXPECT_NEAR(sum(1, 0), 240.0, 1e-9);
  // Pivoting wedged, −2 and +5 for 100 intervals: S = (−200, 500), U = (200, 500), the cross
  // term signed by the wheels' rotations: 0.25 · 0.8 · (−200 · 500) = −20 000.
  ContactSlip pivot(0.5, 0.8);
  sum.setZero();
  for (int k = 0; k < 100; ++k) sum += pivot.Next(true, -2.0, 5.0);
  EXPECT_NEAR(sum(0, 0), 0.25 * 200.0 * 200.0, 1e-7);
  EXPECT_NEAR(sum(1, 1), 0.25 * 500.0 * 500.0, 1e-7);
  EXPECT_NEAR(sum(0, 1), -20000.0, 1e-7);
}

TEST(ContactSlipTest, CommonModeIncrementsArePositiveSemiDefiniteWhenTheRatioChanges) {
  // A contact that starts as a push and ends as a pivot: every interval's extra covariance
  // must be a covariance (the difference of two correlated totals need not be one).
  ContactSlip slip(0.5, 0.9);
  const double counts[][2] = {{4, 4}, {4, 3}, {2, 0}, {0, 3}, {-3, 3}, {-4, 4}, {1, -5}};
  for (const auto& u : counts) {
    const Eigen::Matrix2d q = slip.Next(true, u[0], u[1]);
    EXPECT_GE(q(0, 0), 0.0);
    EXPECT_GE(q(1, 1), 0.0);
    EXPECT_GE(q(0, 0) * q(1, 1) - q(0, 1) * q(1, 0), -1e-9 * q.trace() * q.trace());
    EXPECT_DOUBLE_EQ(q(0, 1), q(1, 0));
  }
}

TEST(ContactSlipTest, FullyCommonSlipOfAHeadOnPushIsAlongTheTrackOnly) {
  // Pinned head-on at heading 0, both wheels +u for N intervals, no odometry noise but the
  // episode's. Along the track x' = x + (k/2)(u_L + u_R), so
  //   Var x = (k/2)² Var(e_L + e_R) = (k/2)² · 2 σ_s² (Nu)² (1 + ρ),
  // with ρ = 1 k² σ_s² (Nu)², twice the independent wheels'; the heading, turned by
  // (k/b)(e_R − e_L), has variance (k/b)² · 2 σ_s² (Nu)² (1 − ρ): none with ρ = 1.
  RobotModel robot;
  const double k = robot.metres_per_count(), b = robot.wheel_base_m;
  const double u = 4.0;
  const int n = 150;
  const double nu = n * u;
  for (double rho : {0.0, 1.0}) {
    EkfSlam filter(robot, OdometryNoise{0.0, 0.0}, JacobianMode::kFej, Pose2{});
    ContactSlip slip(0.5, rho);
    for (int i = 0; i < n; ++i) filter.Predict(u, u, slip.Next(true, u, u));
    const Eigen::Matrix3d P = filter.pose_covariance();
    const double along = 0.25 * k * k * 0.25 * 2.0 * nu * nu * (1.0 + rho);
    const double heading = (k / b) * (k / b) * 0.25 * nu * nu * 2.0 * (1.0 - rho);
    EXPECT_NEAR(P(0, 0), along, 1e-9 * along) << "rho " << rho;
    EXPECT_NEAR(P(2, 2), heading, 1e-9 * (k / b) * (k / b) * nu * nu) << "rho " << rho;
  }
}

}  // namespace
}  // namespace irslam::slam
