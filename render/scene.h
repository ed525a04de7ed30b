// A plain snapshot of everything one picture shows, in world coordinates (MuJoCo-style
// abstract scene).
//
// The app fills a Scene from the simulation, the estimator and the world (features as plain
// numbers); the Renderer draws it. Nothing here refers to Box2D, the filter or OpenGL, so a
// frame can be redrawn from a logged Scene. Units: metres, radians, world frame x right,
// y up (SPEC §3). Every field is optional in the sense that an empty vector or an unset
// optional draws nothing, and the legend lists only what is drawn.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/pose2.h"
#include "core/vec2.h"

namespace irslam::render {

// A symmetric 2×2 covariance [[xx, xy], [xy, yy]] (units², e.g. m² or m·rad).
struct Cov2 {
  double xx{0.0};
  double xy{0.0};
  double yy{0.0};
};

// A filled polygon: an outer ring and holes, any orientation, no self-intersection needed
// (filled with the even-odd rule).
struct Polygon {
  std::vector<Vec2> outer;
  std::vector<std::vector<Vec2>> holes;
};

// A floor region with its own friction coefficient, tinted by how it differs from the
// default (sky blue below, yellow above).
struct FloorPatch {
  std::vector<Vec2> polygon;
  double friction{0.8};  // Coulomb μ
  std::string name;      // shown in the preview's label when not empty
};

// A true wall of the world's map: boundary edge a → b with free space on its LEFT; drawn
// as a thin line with ticks pointing into free space.
struct TrueWallMark {
  Vec2 a, b;
};

// A true corner (SPEC §6). Right-angle corners are drawn as an L along φ_c and φ_c + π/2
// (SPEC §5.2 corner orientation), others as a dot; colour by concave/convex.
struct TrueCornerMark {
  Vec2 p;
  double phi_c_rad{0.0};
  bool concave{false};
  bool right_angle{true};
};

// One IR beam: from the sensor's mount point to its hit point, or to max range when there
// is no return (drawn dim, without a hit dot).
struct Ray {
  Vec2 from, to;
  bool hit{true};
};

// An estimated wall (r_w, φ_w) of SPEC §5.2: the line {p : n(φ)·p = r}, n(φ) = (−sin φ, cos φ),
// free space to the left of direction φ. Drawn over its observed extent: points
// p(s) = r·n(φ) + s·u(φ) for s in [s_begin_m, s_end_m], u(φ) = (cos φ, sin φ).
struct EstimatedWall {
  double r_m{0.0};
  double phi_rad{0.0};
  double s_begin_m{0.0};
  double s_end_m{0.0};
  // Covariance of (r, φ): xx = σ_r² (m²), xy = σ_rφ (m·rad), yy = σ_φ² (rad²). When set, a
  // 95 % band is drawn: the line's normal offset at p(s) has variance
  // σ²(s) = σ_r² + 2 s σ_rφ + s² σ_φ², drawn as ±1.96 σ(s) (χ²₁(0.95) = 3.84).
  std::optional<Cov2> cov_r_phi;
};

// An estimated right-angle corner (x_c, y_c, φ_c) of SPEC §5.2, drawn as an L-glyph along
// φ_c and φ_c + π/2, coloured concave/convex.
struct EstimatedCorner {
  Vec2 p;
  double phi_c_rad{0.0};
  bool concave{true};
  std::optional<Cov2> cov_xy;  // m²; 95 % ellipse: χ²₂(0.95) = 5.99
};

// Floor coverage on a grid: which reachable floor the robot's body has swept so far. Cell
// (i, j) covers [origin + (i, j)·cell_m, origin + (i+1, j+1)·cell_m); drawn as a tint under
// the paths (swept floor green, reachable floor not swept yet vermillion).
struct CoverageLayer {
  enum Cell : std::uint8_t { kNotFloor = 0, kUnswept = 1, kSwept = 2 };
  Vec2 origin;
  double cell_m{0.02};
  int nx{0}, ny{0};
  std::vector<std::uint8_t> cells;  // row-major, j·nx + i
  double fraction{0.0};             // swept share of the reachable floor, for the panel
};

// Text for the side panel. Unset entries are not shown.
struct Overlay {
  std::string title;                          // e.g. the world's name
  std::optional<double> time_s;               // simulated time
  std::optional<double> speedup;              // video clock: sim seconds per video second
  std::optional<int> hypotheses;              // live hypothesis count (scenario association)
  std::optional<double> slam_position_error_m;
  std::optional<double> slam_heading_error_rad;
  std::optional<double> odometry_position_error_m;  // dead reckoning
  std::vector<std::string> lines;             // free text after the above (ASCII)
};

struct Scene {
  // World.
  std::vector<Polygon> solids;           // walls and obstacles, filled
  std::vector<FloorPatch> patches;
  double default_friction{0.8};          // μ of the floor outside patches
  std::vector<TrueWallMark> true_walls;  // optional oriented overlay (previews)
  std::vector<TrueCornerMark> true_corners;
  bool grid{false};                      // a line every metre

  // Robot (ground truth) and its sensors.
  std::optional<Pose2> robot;            // world_from_robot
  double robot_radius_m{0.17};
  std::vector<Ray> rays;
  std::optional<Pose2> start_pose;

  // Floor the robot has swept (run pictures).
  std::optional<CoverageLayer> coverage;

  // Trajectories (polylines of positions).
  std::vector<Vec2> true_path;
  std::vector<Vec2> dead_reckoning_path;
  std::vector<Vec2> estimated_path;

  // Estimate.
  std::optional<Pose2> estimated_pose;
  std::optional<Cov2> estimated_pose_cov_xy;        // m²; 95 % ellipse
  std::optional<double> estimated_heading_var_rad2; // σ_θ²; drawn as a ±1.96 σ wedge
  std::vector<EstimatedWall> estimated_walls;
  std::vector<EstimatedCorner> estimated_corners;

  // Overlay.
  Overlay overlay;
  bool legend{true};
  bool scale_bar{true};

  // Camera: the world rectangle to fit, letterboxed into the picture. When empty
  // (max ≤ min on an axis) it is computed from the geometry in the scene.
  Vec2 bounds_min{0.0, 0.0};
  Vec2 bounds_max{0.0, 0.0};
};

}  // namespace irslam::render
