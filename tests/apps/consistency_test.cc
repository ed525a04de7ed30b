// Filter consistency over Monte Carlo runs in the Box2D loop (issue 3, SPEC §6): FEJ's pose
// ANEES lies inside the two-sided 95 % band of χ²_{3N}/N; the standard EKF's is reported.
#include <gtest/gtest.h>

#include "apps/monte_carlo.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

MonteCarloResult RunFifty(const std::string& estimator) {
  const worlds::World world = worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/rectangle.json");
  RunConfig config;
  config.seed = 1000;
  config.duration_s = 120.0;
  config.estimator = ParseEstimatorKind(estimator);
  config.association = AssociationKind::kOracle;
  return RunMonteCarlo(world, worlds::ComputeTrueMap(world), config, 50, 0);
}

TEST(ConsistencyTest, FejPoseAneesOverFiftyRunsLiesInTheChiSquareBand) {
  const MonteCarloResult fej = RunFifty("fej");
  EXPECT_NEAR(fej.pose.band.lower, 2.36, 0.005);
  EXPECT_NEAR(fej.pose.band.upper, 3.72, 0.005);
  EXPECT_TRUE(fej.pose.band.Contains(fej.pose.mean))
      << "FEJ ANEES " << fej.pose.mean << " outside [" << fej.pose.band.lower << ", "
      << fej.pose.band.upper << "]";
  RecordProperty("fej_anees_pose", std::to_string(fej.pose.mean));
  RecordProperty("fej_anees_in_band_fraction", std::to_string(fej.pose.in_band_fraction));
  const MonteCarloResult ekf = RunFifty("ekf");
  RecordProperty("ekf_anees_pose", std::to_string(ekf.pose.mean));
  std::printf("pose ANEES over 50 runs x 120 s: FEJ %.2f (%.0f%% of steps in band), standard EKF %.2f (%.0f%%)\n",
              fej.pose.mean, 100 * fej.pose.in_band_fraction, ekf.pose.mean,
              100 * ekf.pose.in_band_fraction);
}

}  // namespace
}  // namespace irslam::app
