// Dead reckoning: the pose integrated from encoder counts alone with its propagated
// covariance P' = F_x P F_xᵀ + F_u Q F_uᵀ (SPEC §5.1); the baseline SLAM is compared with.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "core/pose2.h"
#include "slam/estimator.h"
#include "slam/estimator_def.h"
#include "slam/robot_model.h"

namespace irslam::slam {

class DeadReckoning {
 public:
  DeadReckoning(RobotModel robot, OdometryNoise odometry, Pose2 start,
                const Eigen::Matrix3d& start_covariance = Eigen::Matrix3d::Zero());

  void Predict(double counts_left, double counts_right);

  Pose2 pose() const { return {pose_(0), pose_(1), pose_(2)}; }
  const Eigen::Matrix3d& covariance() const { return P_; }

 private:
  RobotModel robot_;
  OdometryNoise odometry_;
  Eigen::Vector3d pose_;
  Eigen::Matrix3d P_;
};

// Dead reckoning from the same ticks as an Estimator, with its propagated covariance
// (name "none").
std::unique_ptr<Estimator> MakeDeadReckoning(const EstimatorDef& def);

}  // namespace irslam::slam
