// Filter consistency over Monte Carlo runs in the Box2D loop (issue 3, SPEC §6): FEJ's pose
// ANEES lies inside the two-sided 95 % band of χ²_{3N}/N; the standard EKF's is reported.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "apps/monte_carlo.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

// `runs` Monte Carlo runs of `config` with oracle association in worlds/NAME.json, seeds from
// 1000 on.
MonteCarloResult OracleRuns(const std::string& name, RunConfig config, int runs) {
  const worlds::World world =
      worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + name + ".json");
  config.seed = 1000;
  config.association = AssociationKind::kOracle;
  return RunMonteCarlo(world, worlds::ComputeTrueMap(world), config, runs, 0);
}

MonteCarloResult RunFifty(const std::string& estimator) {
  RunConfig config;
  config.duration_s = 120.0;
  config.estimator = ParseEstimatorKind(estimator);
  return OracleRuns("rectangle", config, 50);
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

// The vacuum controller bumps and, jammed in a corner, turns its wheels while the body stays
// (`irslam run worlds/l_room.json --seed 1000`: pinned for 5 s at t = 90 s while turning in
// place, dead reckoning's heading error grew by 81°). With the bumper-aware slip
// model (slam/contact_slip.h) the oracle FEJ filter stays in the band over 20 runs of
// 300 s; without it the same runs are overconfident by two orders of magnitude (measured
// 292), which shows the check can see the failure it is about.
MonteCarloResult RunVacuum(double contact_slip_sigma_rel) {
  RunConfig config;
  config.duration_s = 300.0;
  config.controller.kind = "vacuum";
  config.estimator = EstimatorKind::kFej;
  config.contact_slip_sigma_rel = contact_slip_sigma_rel;
  return OracleRuns("l_room", config, 20);
}

TEST(ConsistencyTest, VacuumDrivingWithBumpsStaysInTheBandWhenContactSlipIsModelled) {
  const MonteCarloResult with_slip = RunVacuum(RunConfig{}.contact_slip_sigma_rel);
  EXPECT_TRUE(with_slip.pose.band.Contains(with_slip.pose.mean))
      << "FEJ ANEES " << with_slip.pose.mean << " outside [" << with_slip.pose.band.lower << ", "
      << with_slip.pose.band.upper << "]";
  const MonteCarloResult without = RunVacuum(0.0);
  EXPECT_GT(without.pose.mean, 10.0 * with_slip.pose.band.upper);
  std::printf("vacuum, L-room, 20 runs x 300 s: FEJ pose ANEES %.2f with contact slip, %.2f without\n",
              with_slip.pose.mean, without.pose.mean);
}

}  // namespace
}  // namespace irslam::app
