#include "slam/motion_model.h"

#include <cmath>

#include "core/angle.h"

namespace irslam::slam {

OdometryIncrement IncrementFromCounts(double counts_left, double counts_right,
                                      const RobotModel& robot) {
  const double k = robot.metres_per_count();
  const double travel_left_m = k * counts_left;
  const double travel_right_m = k * counts_right;
  return {0.5 * (travel_left_m + travel_right_m),
          (travel_right_m - travel_left_m) / robot.wheel_base_m};
}

Eigen::Vector3d PropagatePose(const Eigen::Vector3d& pose, double counts_left,
                              double counts_right, const RobotModel& robot) {
  const OdometryIncrement d = IncrementFromCounts(counts_left, counts_right, robot);
  const double a = pose(2) + 0.5 * d.dtheta_rad;
  return {pose(0) + d.ds_m * std::cos(a), pose(1) + d.ds_m * std::sin(a),
          WrapAngle(pose(2) + d.dtheta_rad)};
}

Eigen::Matrix3d MotionJacobianPose(const Eigen::Vector3d& pose, double counts_left,
                                   double counts_right, const RobotModel& robot) {
  const OdometryIncrement d = IncrementFromCounts(counts_left, counts_right, robot);
  const double a = pose(2) + 0.5 * d.dtheta_rad;
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -d.ds_m * std::sin(a);
  F(1, 2) = d.ds_m * std::cos(a);
  return F;
}

Eigen::Matrix<double, 3, 2> MotionJacobianCounts(const Eigen::Vector3d& pose,
                                                 double counts_left, double counts_right,
                                                 const RobotModel& robot) {
  const OdometryIncrement d = IncrementFromCounts(counts_left, counts_right, robot);
  const double a = pose(2) + 0.5 * d.dtheta_rad;
  const double k = robot.metres_per_count();
  const double b = robot.wheel_base_m;
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix<double, 3, 2> G;
  G << 0.5 * k * c + d.ds_m * s * k / (2.0 * b), 0.5 * k * c - d.ds_m * s * k / (2.0 * b),
      0.5 * k * s - d.ds_m * c * k / (2.0 * b), 0.5 * k * s + d.ds_m * c * k / (2.0 * b),
      -k / b, k / b;
  return G;
}

Eigen::Matrix2d OdometryCovariance(double counts_left, double counts_right,
                                   const OdometryNoise& noise) {
  const double turn = TurningCounts(counts_left, counts_right);
  const double sigma_left = EncoderSigma(counts_left, turn, noise);
  const double sigma_right = EncoderSigma(counts_right, turn, noise);
  // Slip follows each wheel's direction of rotation: the errors correlate with the sign of
  // u_L u_R (none while a wheel stands).
  const double covariance =
      WheelRotationSign(counts_left, counts_right) * noise.correlation * sigma_left * sigma_right;
  Eigen::Matrix2d Q;
  Q << sigma_left * sigma_left, covariance, covariance, sigma_right * sigma_right;
  return Q;
}

Eigen::Matrix3d CountQuantisationCovariance(double heading_rad, const RobotModel& robot) {
  const double k = robot.metres_per_count();
  const double b = robot.wheel_base_m;
  Eigen::Matrix<double, 3, 2> J;
  J << 0.5 * k * std::cos(heading_rad), 0.5 * k * std::cos(heading_rad),
      0.5 * k * std::sin(heading_rad), 0.5 * k * std::sin(heading_rad), -k / b, k / b;
  Eigen::Matrix2d second_moment;
  second_moment << 1.0 / 3.0, 0.25, 0.25, 1.0 / 3.0;
  return J * second_moment * J.transpose();
}

}  // namespace irslam::slam
