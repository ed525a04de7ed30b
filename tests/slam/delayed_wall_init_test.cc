// Specifies slam/delayed_wall_init.h: when a pending wall is ready (SPEC §5.4, extended in
// docs/estimator_extensions.md) — its direction must be fixed relative to the robot by the
// window's geometry; the robot's own heading uncertainty, which the wall shares, does not
// hold it back.
#include "slam/delayed_wall_init.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"

namespace irslam::slam {
namespace {

// A robot driving straight along +x past the wall y = −0.5 (free side above), with one beam
// looking right (ψ = −90°, mounted at the centre), 12 samples 5 cm apart. No odometry noise:
// the whole path, clones included, is fixed by the start pose, whose heading alone is
// uncertain (σ_θ = 10°).
struct Drive {
  EkfSlam filter;
  PendingWall pending;
};

Drive DrivePastWall(int samples, double heading_sigma_rad) {
  RobotModel robot;
  robot.sensors = {SensorModel{Pose2{0.0, 0.0, DegToRad(-90.0)}}};
  Eigen::Matrix3d P0 = Eigen::Matrix3d::Zero();
  P0(2, 2) = heading_sigma_rad * heading_sigma_rad;
  Drive d{EkfSlam(robot, OdometryNoise{0.0, 0.0}, JacobianMode::kFej, Pose2{0.0, 0.0, 0.0}, P0),
          {}};
  const double counts = 0.05 / robot.metres_per_count();
  for (int j = 0; j < samples; ++j) {
    if (j > 0) d.filter.Predict(counts, counts);
    d.pending.samples.push_back({d.filter.AddPoseClone(), 0, 0.5});
  }
  return d;
}

TEST(DelayedWallInitTest, RelativeDirectionSigmaIsTheFitsOwnAndIgnoresTheSharedHeading) {
  const Drive d = DrivePastWall(12, DegToRad(10.0));
  const std::optional<WallCandidate> c = FitPendingWall(d.filter, d.pending);
  ASSERT_TRUE(c.has_value());
  EXPECT_NEAR(c->wall(1), 0.0, 1e-9);  // direction +x: free side (y > −0.5) on its left
  // Independent answer, first-order TLS: beams along the normal move each point by
  // σ_n = 0.1 · 0.5 m, so Var φ = σ_n² / Σ (s_j − s̄)² = 0.05² / (0.05² · 143).
  const double fit_sigma = std::sqrt(1.0 / 143.0);
  EXPECT_NEAR(c->relative_direction_sigma_rad, fit_sigma, 1e-3 * fit_sigma);
  // The absolute σ adds the start heading's 10°, which turns wall and robot alike.
  const double absolute = std::hypot(DegToRad(10.0), fit_sigma);
  EXPECT_NEAR(c->direction_sigma_rad, absolute, 1e-3 * absolute);
  // 4.79° relative: ready under SPEC's 5°, although the absolute σ is 11°.
  EXPECT_TRUE(WallCandidateReady(*c, d.pending, WallInitOptions{}));
}

TEST(DelayedWallInitTest, AShortWindowIsNotReadyWhateverTheHeading) {
  // 6 samples over 25 cm: Σ (s_j − s̄)² = 0.05² · 17.5, σ_φ = 1/√17.5 = 13.7° relative.
  for (double heading_sigma_deg : {0.0, 10.0}) {
    const Drive d = DrivePastWall(6, DegToRad(heading_sigma_deg));
    const std::optional<WallCandidate> c = FitPendingWall(d.filter, d.pending);
    ASSERT_TRUE(c.has_value());
    EXPECT_NEAR(c->relative_direction_sigma_rad, std::sqrt(1.0 / 17.5), 1e-3);
    WallInitOptions options;
    options.min_samples = 6;
    EXPECT_FALSE(WallCandidateReady(*c, d.pending, options)) << heading_sigma_deg;
  }
}

}  // namespace
}  // namespace irslam::slam
