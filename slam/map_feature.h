// One estimated map feature as an estimator reports it (for output, drawing and evaluation):
// a wall (r_w, φ_w) or a right-angle corner (x_c, y_c, φ_c) of SPEC §5.2, with its marginal
// covariance and the extent over which it was observed.
#pragma once

#include <Eigen/Core>

namespace irslam::slam {

struct MapFeature {
  enum class Type { kWall, kConcaveCorner, kConvexCorner } type{Type::kWall};
  int id{-1};                                                // stable id
  Eigen::Vector3d params{Eigen::Vector3d::Zero()};           // wall: (r_w, φ_w, 0); corner: (x_c, y_c, φ_c)
  Eigen::Matrix3d covariance{Eigen::Matrix3d::Zero()};       // wall: top-left 2×2 used
  // Observed extent. Wall: [s_min, s_max] along u(φ_w) from the foot point n(φ_w)·r_w.
  // Corner: how far each segment was seen from c (a_max along A in extent_min, b_max along
  // B in extent_max).
  double extent_min{0}, extent_max{0};
};

}  // namespace irslam::slam
