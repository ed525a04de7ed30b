// Filter consistency over Monte Carlo runs in the Box2D loop (issue 3, SPEC §6): FEJ's pose
// ANEES lies inside the two-sided 95 % band of χ²_{3N}/N; the standard EKF's is reported.
#include <algorithm>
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

// The estimator models before the defaults of 2026-12-25: one ray per beam, the wheel radii
// not estimated (the calibrated odometry noise covers their bias), no quantisation term,
// independent contact slip of the two wheels.
RunConfig BaselineModels() {
  RunConfig config;
  config.model_spot = false;
  config.estimate_wheels = false;
  config.model_quantisation = false;
  config.contact_slip_correlation = 0.0;
  return config;
}

// Under the wall follower in the rectangle, with the baseline models: the white noise
// calibrated for them keeps FEJ in the band. With the default models (the spot, the wheel
// radii, the quantisation term) the same runs are conservative, FEJ 1.41 and the standard
// EKF 1.40 (measured 2026-12-25): with the radii estimated, what that noise was calibrated
// to cover between events is almost nothing (README "Open targets"); the default
// controller's runs are in the band (DefaultVacuumDrivingWithBumpsStaysInTheBand).
MonteCarloResult RunFifty(const std::string& estimator) {
  RunConfig config = BaselineModels();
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

// The start pose is known, so the covariance starts at zero, while the counts are floors of
// the wheel angles: from the first interval the pose lags the truth by up to a count per wheel
// (0.44 mm, 0.1° of heading), which white count noise of 0.0066 counts per interval cannot
// describe. The first second of the 50 rectangle runs above (the baseline models):
// pose ANEES 7.53 (`irslam mc worlds/rectangle.json --runs 50 --duration 1 --seed 1000
// --estimators fej`), 437 at its worst step. With the floors' bounded
// error reported with the pose (RunConfig::model_quantisation, slam::CountQuantisationCovariance)
// (`--model-quantisation`) it is 1.18, at most 3 — under the band's upper edge; below its lower one, since the lag's
// second moment holds its mean half count, which the estimator does not subtract.
TEST(ConsistencyTest, CountQuantisationTermRemovesTheFirstSecondsOverconfidence) {
  RunConfig config = BaselineModels();
  config.duration_s = 1.0;
  config.estimator = EstimatorKind::kFej;
  const MonteCarloResult without = OracleRuns("rectangle", config, 50);
  config.model_quantisation = true;
  const MonteCarloResult with = OracleRuns("rectangle", config, 50);
  EXPECT_GT(without.pose.mean, without.pose.band.upper);
  EXPECT_LT(with.pose.mean, with.pose.band.upper);
  std::printf("rectangle, first second of 50 runs: FEJ pose ANEES %.2f without the quantisation term, %.2f with\n",
              without.pose.mean, with.pose.mean);
}

// The estimator's contact slip model (slam/contact_slip.h) is about a robot pressed against
// an obstacle whose wheels keep turning: the counts of the episode describe motion the body
// did not make. The default vacuum backs off as soon as its bumper is held (3433994), so it
// hardly grinds any more (L-room, the runs below: FEJ pose ANEES 3.59 with the model, 3.77
// without). A bump-and-turn robot that reacts to bump onsets only (the vacuum with
// react_to_held_bumper false, as it was before) keeps turning its wheels while wedged
// (`irslam run worlds/l_room.json --seed 1000` on 7a4637c: 4.9 s pressed in a corner at
// t = 89.7 s, the body turned 170° and 5 cm, the counts 251° and 36 cm). 20 runs of 300 s in
// the L-room, oracle association, seeds from 1000. Not covered, measured: pinned head-on,
// both wheels slip fully and together (the model takes them independent, so such a push
// is 2.8 σ along the track): a scripted drive of four head-on pushes of 0.35–0.68 m of counts
// each gives 179 with the model, 5692 without (irslam mc worlds/l_room.json --controller
// script, 20 x 100 s).
MonteCarloResult RunVacuum(bool react_to_held_bumper, double contact_slip_sigma_rel) {
  RunConfig config;
  config.duration_s = 300.0;
  config.controller.kind = "vacuum";
  config.controller.vacuum.react_to_held_bumper = react_to_held_bumper;
  config.estimator = EstimatorKind::kFej;
  config.contact_slip_sigma_rel = contact_slip_sigma_rel;
  return OracleRuns("l_room", config, 20);
}

// With the model the filter is inside the χ² band; without it the same runs are
// overconfident far beyond it (measured: 3.49 with, 291.78 without, band [2.02, 4.16]),
// which shows the check sees the failure the model is there for.
TEST(ConsistencyTest, WedgedVacuumTurningItsWheelsStaysInTheBandWhenContactSlipIsModelled) {
  const MonteCarloResult with_slip = RunVacuum(false, RunConfig{}.contact_slip_sigma_rel);
  EXPECT_TRUE(with_slip.pose.band.Contains(with_slip.pose.mean))
      << "FEJ ANEES " << with_slip.pose.mean << " outside [" << with_slip.pose.band.lower << ", "
      << with_slip.pose.band.upper << "]";
  const MonteCarloResult without = RunVacuum(false, 0.0);
  EXPECT_GT(without.pose.mean, 10.0 * with_slip.pose.band.upper);
  std::printf("wedged vacuum, L-room, 20 runs x 300 s: FEJ pose ANEES %.2f with contact slip, %.2f without\n",
              with_slip.pose.mean, without.pose.mean);
}

// The default vacuum (bumps, backs off a held bumper, turns in place, spirals) with the
// default estimator configuration: inside the band (measured 2.18; 3.59 with the baseline
// models).
TEST(ConsistencyTest, DefaultVacuumDrivingWithBumpsStaysInTheBand) {
  const MonteCarloResult runs = RunVacuum(true, RunConfig{}.contact_slip_sigma_rel);
  EXPECT_TRUE(runs.pose.band.Contains(runs.pose.mean))
      << "FEJ ANEES " << runs.pose.mean << " outside [" << runs.pose.band.lower << ", "
      << runs.pose.band.upper << "]";
  std::printf("vacuum, L-room, 20 runs x 300 s: FEJ pose ANEES %.2f\n", runs.pose.mean);
}

// The default estimator models since 2026-12-25 (the IR spot, the wheel radii estimated, the
// counts' quantisation, contact slip of the two wheels correlated 0.96; set here explicitly)
// under the vacuum,
// 50 runs × 120 s with oracle association in the two apartments where FEJ with it diverges:
// FEJ's propagation Jacobian is built from prior positions, which the updates move, and with
// the wheel radii in the state a run's heading and radii run away together (measured pose
// ANEES 40.7 and 130.6, worst runs' ATE 1.3 m and 1.9 m, band [2.36, 3.72]). "oc" keeps the
// latest estimate's Jacobians and projects out the unobservable directions it carries
// (slam/ekf_slam.h): measured 5.17 and 3.86, worst runs 0.38 m and 0.20 m — above the band
// still, but bounded, and no run lost.
TEST(ConsistencyTest, ObservabilityConstrainedEkfHoldsWhereFejWithWheelStatesDiverges) {
  for (const char* world : {"apartments/r2v_05ba1a32_diag", "apartments/r2v_01d1a3c5_typical"}) {
    RunConfig config;
    config.duration_s = 120.0;
    config.controller.kind = "vacuum";
    config.model_spot = true;
    config.estimate_wheels = true;
    config.model_quantisation = true;
    config.contact_slip_correlation = 0.96;
    config.estimator = EstimatorKind::kFej;
    const MonteCarloResult fej = OracleRuns(world, config, 50);
    config.estimator = EstimatorKind::kOc;
    const MonteCarloResult oc = OracleRuns(world, config, 50);
    const auto worst_ate = [](const MonteCarloResult& r) {
      double worst = 0.0;
      for (const RunMetrics& m : r.metrics) worst = std::max(worst, m.slam->ate_rmse_m);
      return worst;
    };
    EXPECT_GT(fej.pose.mean, 10.0 * fej.pose.band.upper) << world;
    EXPECT_GT(worst_ate(fej), 1.0) << world;
    EXPECT_LT(oc.pose.mean, 1.5 * oc.pose.band.upper) << world;
    EXPECT_LT(worst_ate(oc), 0.5) << world;
    std::printf("%s, vacuum, 50 runs x 120 s: pose ANEES FEJ %.2f, oc %.2f; worst ATE %.2f m, %.2f m\n",
                world, fej.pose.mean, oc.pose.mean, worst_ate(fej), worst_ate(oc));
  }
}

}  // namespace
}  // namespace irslam::app
