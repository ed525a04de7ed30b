// Scores an estimated map against the true map (SPEC §6). Plain data in, plain numbers out;
// the app converts its world's true map into TrueMapRef.
#pragma once

#include <vector>

#include "core/vec2.h"
#include "slam/map_feature.h"

namespace irslam::slam {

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
