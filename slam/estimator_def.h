// Everything an estimator is built from: the robot as the estimator models it, the odometry
// noise, the start, the Jacobian rule and every option of feature initialisation and data
// association (typed; parsed from names at the application's border).
#pragma once

#include <Eigen/Core>

#include "core/pose2.h"
#include "slam/delayed_wall_init.h"
#include "slam/ekf_slam.h"
#include "slam/range_prediction.h"
#include "slam/rectilinear.h"
#include "slam/robot_model.h"
#include "slam/scenario/scenario_options.h"

namespace irslam::slam {

struct EstimatorDef {
  JacobianMode jacobians{JacobianMode::kFej};
  RobotModel robot;
  OdometryNoise odometry;
  Pose2 start;
  Eigen::Matrix3d start_covariance{Eigen::Matrix3d::Zero()};  // the start pose is known
  double oracle_gate_chi2{10.83};  // 10.83 = χ²₁(0.999): per-beam gate of oracle updates
  double max_incidence_rad{kDefaultMaxIncidenceRad};
  // The filter's representation (ekf_slam.h): compressed gives the dense filter's estimate
  // (to rounding: tests/slam/ekf_compressed_test.cc) at a cost that does not grow with the
  // map; `compressed.enabled = true` runs it. Off by default: in 600 s runs of the
  // apartments the vacuum maps only part of the flat, the 2 m active part is a large share of
  // that map, and the scenario loop ran 18–40 % slower compressed (README, "The compressed
  // filter"); it pays off once the passive part dominates.
  CompressedOptions compressed{.enabled = false};
  WallInitOptions wall_init;
  bool oracle_corners{true};       // initialise right-angle corners from a mapped wall
  RectilinearOptions rectilinear;  // the rectilinear prior (both associations)
  scenario::ScenarioOptions scenario;  // --association scenario (SPEC §5.5)
};

// The filter an estimator of `def` starts from. Throws std::invalid_argument for a robot
// without sensors.
EkfSlam MakeFilter(const EstimatorDef& def, double max_incidence_rad);

}  // namespace irslam::slam
