// Specifies slam/odometry_calibration.h: the noise model is recovered from a run whose
// encoder error is known (the synthetic robot draws it from σ_u = a_u |u| + b_u).
#include "slam/odometry_calibration.h"

#include <gtest/gtest.h>

#include "tests/slam/synthetic_sim.h"

namespace irslam::slam {
namespace {

void Record(const OdometryNoise& truth, int window, OdometryCalibration* out) {
  testing::SyntheticDef def;
  def.seed = 21;
  def.true_odometry = truth;
  testing::SyntheticSim sim(testing::LRoom(), def);
  std::vector<Pose2> poses = {sim.start()};
  std::vector<std::int32_t> left, right;
  for (int k = 0; k < 100 * 300; ++k) {
    const testing::SyntheticFrame f = sim.Step();
    poses.push_back(f.truth);
    left.push_back(f.ticks_left);
    right.push_back(f.ticks_right);
  }
  *out = CalibrateOdometryNoise(poses, left, right, sim.robot(), window);
}

TEST(OdometryCalibrationTest, RecoversTheSimulatedNoiseModel) {
  const OdometryNoise truth{0.03, 0.1};
  for (int window : {1, 10}) {
    OdometryCalibration c;
    Record(truth, window, &c);
    EXPECT_NEAR(c.noise.a_u, truth.a_u, 0.15 * truth.a_u) << "window " << window;
    EXPECT_NEAR(c.noise.b_u, truth.b_u, 0.15 * truth.b_u) << "window " << window;
  }
}

TEST(OdometryCalibrationTest, RejectsMismatchedLogs) {
  const std::vector<Pose2> poses(10);
  const std::vector<std::int32_t> ticks(10);
  EXPECT_THROW(CalibrateOdometryNoise(poses, ticks, ticks, RobotModel{}), std::invalid_argument);
  const std::vector<Pose2> enough(11);
  EXPECT_THROW(CalibrateOdometryNoise(enough, ticks, ticks, RobotModel{}, 5), std::invalid_argument);
}

}  // namespace
}  // namespace irslam::slam
