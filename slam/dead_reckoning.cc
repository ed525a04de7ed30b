#include "slam/dead_reckoning.h"

#include <utility>

#include "slam/motion_model.h"

namespace irslam::slam {

DeadReckoning::DeadReckoning(RobotModel robot, OdometryNoise odometry, Pose2 start,
                             const Eigen::Matrix3d& start_covariance)
    : robot_(std::move(robot)),
      odometry_(odometry),
      pose_(start.x, start.y, WrapAngle(start.theta_rad)),
      P_(start_covariance) {}

void DeadReckoning::Predict(double counts_left, double counts_right) {
  const Eigen::Matrix3d F = MotionJacobianPose(pose_, counts_left, counts_right, robot_);
  const Eigen::Matrix<double, 3, 2> G =
      MotionJacobianCounts(pose_, counts_left, counts_right, robot_);
  const Eigen::Matrix2d Q = OdometryCovariance(counts_left, counts_right, odometry_);
  P_ = F * P_ * F.transpose() + G * Q * G.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  pose_ = PropagatePose(pose_, counts_left, counts_right, robot_);
}

namespace {

class DeadReckoningEstimator final : public Estimator {
 public:
  explicit DeadReckoningEstimator(const EstimatorDef& def)
      : dr_(def.robot, def.odometry, def.start, def.start_covariance) {}

  std::string_view name() const override { return "none"; }
  void Predict(std::int32_t ticks_left, std::int32_t ticks_right) override {
    dr_.Predict(ticks_left, ticks_right);
  }
  void Update(const std::vector<RangeReading>&, const std::vector<OracleLabel>*) override {}
  Pose2 pose() const override { return dr_.pose(); }
  Eigen::Matrix3d pose_covariance() const override { return dr_.covariance(); }
  std::vector<MapFeature> map() const override { return {}; }

 private:
  DeadReckoning dr_;
};

}  // namespace

std::unique_ptr<Estimator> MakeDeadReckoning(const EstimatorDef& def) {
  return std::make_unique<DeadReckoningEstimator>(def);
}

}  // namespace irslam::slam
