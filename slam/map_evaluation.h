// Scores an estimated map against the true map (SPEC §6) so that no phantom can hide: every
// mapped line — stand-alone walls and corner segments alike — counts by length over its
// observed extent, duplicates are counted, and a corner is found only where its position,
// type and orientation all match a true right-angle corner. Plain data in, plain numbers
// out; the app converts its world's true map into TrueMapRef.
//
// Lines by length: each mapped line is cut into pieces of ≤ piece_m; a piece is right when a
// true wall (any, seen or not) has the same direction within line_angle_rad (3°, the same
// free side) and its segment lies within line_offset_m (5 cm) of the piece's midpoint.
//   line_precision   = right length / mapped length        (1 for an empty map)
//   line_recall      = seen true length covered by right pieces / seen true length
//   phantom_length_m = mapped length − right length
// A true wall's seen length is where beams hit it (its seen intervals; the whole wall when
// none are given). A line is a duplicate when its right pieces cover ≥ duplicate_min_m of a
// true wall that another line's right pieces already cover; duplicate_length_m is the length
// covered more than once.
//
// Corners: each corner estimate is paired with the nearest true vertex within
// max_corner_distance_m (0.30 m). At a vertex that is not a right angle it is spurious (the
// right-angle model forced where it does not hold); estimates nearer no vertex are spurious;
// a second estimate of one vertex is a duplicate. A paired estimate is found when its type
// (concave / convex) and orientation φ_c (within corner_angle_rad, 10°: the quadrant its
// segments span) match, wrong otherwise.
#pragma once

#include <utility>
#include <vector>

#include "core/angle.h"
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
    // Where beams hit it: [t0, t1] in metres along a → b, sorted, disjoint. Empty with `seen`:
    // the whole wall counts as seen.
    std::vector<std::pair<double, double>> seen_intervals;
  };
  struct Corner {
    Vec2 p;
    bool concave{false};
    bool right_angle{false};
    double phi_c_rad{0.0};  // φ_c in the corner-feature convention (right-angle corners)
    bool seen{false};
    int wall_in{-1}, wall_out{-1};  // indices of the walls arriving at / leaving p (−1: unknown)
  };
  std::vector<Wall> walls;
  std::vector<Corner> corners;
};

struct MapMatchOptions {
  // Feature-to-wall matching (walls_found, errors).
  double max_wall_angle_rad{0.26};   // ≈ 15°: beyond this an estimate is not that wall
  double max_wall_offset_m{0.20};
  double max_corner_distance_m{0.30};
  // Lines by length.
  double line_offset_m{0.05};
  double line_angle_rad{DegToRad(3.0)};
  double piece_m{0.02};
  double duplicate_min_m{0.05};
  // Corners by orientation.
  double corner_angle_rad{DegToRad(10.0)};
};

struct MapMetrics {
  // Walls by feature: every stand-alone wall and corner segment matched to the seen true wall
  // it represents within the feature gates; a stand-alone wall matching none is spurious.
  int walls_seen{0}, walls_found{0}, walls_missed{0}, walls_spurious{0};
  double wall_angle_rmse_rad{0.0}, wall_offset_rmse_m{0.0};
  double wall_angle_max_rad{0.0}, wall_offset_max_m{0.0};

  // Lines by length (every mapped line, corner segments included).
  int lines_mapped{0};
  int lines_spurious{0};   // lines less than half of whose length is right
  int lines_duplicate{0};
  double mapped_length_m{0.0}, right_length_m{0.0}, phantom_length_m{0.0};
  double duplicate_length_m{0.0};
  double seen_wall_length_m{0.0}, covered_wall_length_m{0.0};
  double line_precision{1.0}, line_recall{0.0};

  // Corners. corners_seen counts the seen right-angle vertices (the corner feature's model);
  // corners_seen_other the seen vertices of other angles.
  int corners_seen{0}, corners_seen_other{0};
  int corners_matched{0};         // estimates paired with a seen right-angle vertex
  int corners_found{0};           // ... with type and orientation right
  int corners_wrong{0};           // ... with the type or the orientation wrong
  int corners_type_correct{0};    // ... with the type right
  int corners_missed{0};          // seen right-angle vertices without a found estimate
  int corners_spurious{0};        // estimates near no vertex, or at a non-right vertex
  int corners_at_non_right_vertex{0};
  int corners_duplicate{0};
  double corner_position_rmse_m{0.0};  // over found corners
  double corner_angle_rmse_rad{0.0};   // orientation error over matched corners
  double corner_angle_max_rad{0.0};

  // Per true wall: index of the matched estimate in the feature list (−1 none), and errors.
  std::vector<int> wall_match;
  std::vector<double> wall_angle_error_rad, wall_offset_error_m;
};

MapMetrics EvaluateMap(const std::vector<MapFeature>& features, const TrueMapRef& truth,
                       const MapMatchOptions& options = {});

}  // namespace irslam::slam
