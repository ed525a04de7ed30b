// Feature initialisation functions g(·) with analytic Jacobians (SPEC §5.3): the world point
// a beam hit, a wall fitted to hit points by total least squares, and a corner from a known
// wall and one point by orthogonal projection.
//
// Hit point (thesis eq. 12–13):  p = o + z·u(β),  o = p_r + R(θ)s,  β = θ + ψ
//   ∂p/∂(x_r, y_r) = I,  ∂p/∂θ = ∂o/∂θ + z·u(β + π/2),  ∂p/∂z = u(β).
//
// Wall by total least squares through points p_1..p_m (m ≥ 2), centroid p̄,
// S_xx = Σ(x_i − x̄)², S_yy = Σ(y_i − ȳ)², S_xy = Σ(x_i − x̄)(y_i − ȳ):
//   φ_w = ½·atan2(2 S_xy, S_xx − S_yy)   (+π if needed so the free point lies on the left)
//   r_w = n(φ_w)·p̄
//   with A = S_xx − S_yy, B = 2 S_xy:  ∂φ/∂p_i = ½ (A ∂B/∂p_i − B ∂A/∂p_i) / (A² + B²),
//   ∂A/∂x_i = 2(x_i − x̄), ∂A/∂y_i = −2(y_i − ȳ), ∂B/∂x_i = 2(y_i − ȳ), ∂B/∂y_i = 2(x_i − x̄),
//   ∂r/∂p_i = n(φ)/m − (u(φ)·p̄) ∂φ/∂p_i.
//   For two points this is the line through both (SPEC's two-point rule).
//
// Corner from a known wall W = (r_w, φ_w) and a point p on the other, perpendicular wall:
//   c = p − (n(φ_w)·p − r_w)·n(φ_w)
//   ∂c/∂p = I − n nᵀ,  ∂c/∂r_w = n,  ∂c/∂φ_w = (u·p)·n + (n·p − r_w)·u
//   φ_c = φ_w + offset: concave: W = A → 0, W = B → +π/2; convex: W = A → −π, W = B → −π/2.
//   (Equals thesis eq. 35–36 wherever their tan / 1/tan are defined.)
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/vec2.h"
#include "slam/corner_model.h"
#include "slam/robot_model.h"

namespace irslam::slam {

struct HitPoint {
  Vec2 point;                          // p, world frame
  Eigen::Matrix<double, 2, 3> J_pose;  // ∂p/∂(x_r, y_r, θ_r)
  Eigen::Vector2d J_range;             // ∂p/∂z
};

HitPoint ComputeHitPoint(const Eigen::Vector3d& pose, const SensorModel& sensor,
                         double range_m);

struct WallFit {
  Eigen::Vector2d wall;      // (r_w, φ_w), canonical
  Eigen::MatrixXd J_points;  // 2 × 2m: ∂(r_w, φ_w)/∂(x_1, y_1, …, x_m, y_m)
};

// Throws std::invalid_argument for fewer than two points or points without a direction
// (all coincident).
WallFit FitWallTls(const std::vector<Vec2>& points, Vec2 free_point);

struct CornerInit {
  Eigen::Vector3d corner;              // (x_c, y_c, φ_c)
  Eigen::Matrix<double, 3, 2> J_point; // ∂corner/∂p
  Eigen::Matrix<double, 3, 2> J_wall;  // ∂corner/∂(r_w, φ_w)
};

// `wall_segment` says which segment of the new corner the known wall becomes.
CornerInit InitCornerFromWall(const Eigen::Vector2d& wall, Vec2 point, CornerType type,
                              CornerSegment wall_segment);

}  // namespace irslam::slam
