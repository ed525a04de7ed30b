// Scores an estimator against ground truth (SPEC §6): trajectory errors, pose NEES, and the
// estimated map against the true map. Plain data in, plain numbers out; the app converts its
// world's true map into TrueMapRef.
//
//   ATE (unaligned) = √(mean_k |p̂_k − p_k|²)
//   NEES ε_k = e_kᵀ P_k⁻¹ e_k,  e = (x − x̂, y − ŷ, wrap(θ − θ̂))   (3 DOF; 2 DOF position; 1 DOF heading)
//   RPE per metre: for each start k, the first j with true travel ≥ 1 m; the relative motion
//   (T_k⁻¹ T_j) of truth and estimate compared, translation error / travel and heading error
//   / travel, RMS over all starts.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/pose2.h"
#include "core/vec2.h"
#include "slam/estimator.h"

namespace irslam::slam {

struct TrajectorySample {
  double time_s{0.0};
  Pose2 truth;
  Pose2 estimate;
  Eigen::Matrix3d covariance{Eigen::Matrix3d::Zero()};
};

struct PoseNees {
  double pose{0.0};      // 3 DOF
  double position{0.0};  // 2 DOF
  double heading{0.0};   // 1 DOF
  bool valid{false};     // false when the covariance is not positive definite
};

PoseNees ComputePoseNees(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& P);

struct TrajectoryMetrics {
  double ate_rmse_m{0.0};
  double final_position_error_m{0.0};
  double final_heading_error_rad{0.0};
  double rpe_translation_per_m{0.0};  // m of error per m travelled (RMS)
  double rpe_heading_rad_per_m{0.0};  // rad of error per m travelled (RMS)
  double distance_m{0.0};             // true travel
  // Time averages of ε(k) over steps with time ≥ nees_start_time_s and a valid covariance.
  double mean_nees_pose{0.0};
  double mean_nees_position{0.0};
  double mean_nees_heading{0.0};
  int nees_steps{0};
};

TrajectoryMetrics EvaluateTrajectory(std::span<const TrajectorySample> samples,
                                     double nees_start_time_s = 0.0);

// The true map as plain data: boundary edges with free space on their left, vertices.
struct TrueMapRef {
  struct Wall {
    Vec2 a, b;            // segment from a to b, free space on the left
    double phi_rad{0.0};  // direction a → b
    double r_m{0.0};      // n(φ)·a
    bool seen{false};
  };
  struct Corner {
    Vec2 p;
    bool concave{false};
    bool right_angle{false};
    double phi_c_rad{0.0};  // φ_c in the corner-feature convention (right-angle corners)
    bool seen{false};
  };
  std::vector<Wall> walls;
  std::vector<Corner> corners;
};

struct MapMatchOptions {
  double max_wall_angle_rad{0.26};   // ≈ 15°: beyond this an estimate is not that wall
  double max_wall_offset_m{0.20};
  double max_corner_distance_m{0.30};
};

struct MapMetrics {
  int walls_seen{0}, walls_found{0}, walls_missed{0}, walls_spurious{0};
  double wall_angle_rmse_rad{0.0}, wall_offset_rmse_m{0.0};
  double wall_angle_max_rad{0.0}, wall_offset_max_m{0.0};
  int corners_seen{0}, corners_found{0}, corners_missed{0}, corners_spurious{0};
  int corners_type_correct{0};
  double corner_position_rmse_m{0.0};
  // Per true wall: index of the matched estimate in the feature list (−1 none), and errors.
  std::vector<int> wall_match;
  std::vector<double> wall_angle_error_rad, wall_offset_error_m;
};

// Walls: every stand-alone wall feature and every corner segment is matched to the seen
// true wall it represents (angle and offset gates, extents overlapping the true segment);
// a stand-alone wall matching none is spurious. Corners: matched to the nearest true corner.
MapMetrics EvaluateMap(const std::vector<MapFeature>& features, const TrueMapRef& truth,
                       const MapMatchOptions& options = {});

}  // namespace irslam::slam
