#include "slam/estimator_def.h"

#include <stdexcept>

namespace irslam::slam {

EkfSlam MakeFilter(const EstimatorDef& def, double max_incidence_rad) {
  if (def.robot.sensors.empty()) {
    throw std::invalid_argument("estimator: robot has no IR sensors");
  }
  return EkfSlam(def.robot, def.odometry, def.jacobians, def.start, def.start_covariance,
                 EkfSlamOptions{max_incidence_rad, def.compressed});
}

}  // namespace irslam::slam
