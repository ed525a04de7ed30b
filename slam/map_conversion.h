// The map a filter holds, as the plain features the estimator interface reports (walls and
// corners with parameters, marginal covariance and observed extent; pose clones left out).
#pragma once

#include <vector>

#include "slam/ekf_slam.h"
#include "slam/map_feature.h"

namespace irslam::slam {

std::vector<MapFeature> MapOfFilter(const EkfSlam& filter);

}  // namespace irslam::slam
