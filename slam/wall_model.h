// The wall observation model: the range an IR beam measures to an infinite wall line
// (r_w, φ_w) in the SPEC §5.2 conventions, with the sensor mount offset (thesis eq. 14).
//
//   line {p : n(φ_w)·p = r_w},  n(φ) = (−sin φ, cos φ),  free space on the left of φ_w
//   z = (r_w − n(φ_w)·o) / sin(β − φ_w)          o = p_r + R(θ)s, β = θ + ψ
//   with D = sin(β − φ_w):
//   ∂z/∂x_r = sin φ_w / D,   ∂z/∂y_r = −cos φ_w / D
//   ∂z/∂θ_r = (−n(φ_w)·∂o/∂θ − z cos(β − φ_w)) / D
//   ∂z/∂r_w = 1 / D,         ∂z/∂φ_w = (u(φ_w)·o + z cos(β − φ_w)) / D
//   valid: |D| ≥ cos(max incidence), z > 0, n(φ_w)·o − r_w > 0 (sensor on the free side).
#pragma once

#include <Eigen/Core>

#include "slam/range_prediction.h"

namespace irslam::slam {

// wall = (r_w, φ_w).
RangePrediction PredictWallRange(const Eigen::Vector3d& pose, const Eigen::Vector2d& wall,
                                 const SensorModel& sensor,
                                 double max_incidence_rad = kDefaultMaxIncidenceRad);
// The same with the ray-independent trigonometry given (MakePredictionTrig(θ, φ_w, limit)).
RangePrediction PredictWallRange(const Eigen::Vector3d& pose, const Eigen::Vector2d& wall,
                                 const SensorModel& sensor, const PredictionTrig& trig);

// Signed distance of a point from the wall line, positive on the free side: n·p − r_w.
double WallSignedDistance(const Eigen::Vector2d& wall, Vec2 p);

// A wall anchored at a point a (the filter's wall state, ekf_slam.h): (d, φ) of the line
// {p : n(φ)·(p − a) = d}. The same line about the origin has r = d + n(φ)·a, so
//   ∂(r, φ)/∂(d, φ) = [[1, −u(φ)·a], [0, 1]],   ∂(d, φ)/∂(r, φ) = [[1, u(φ)·a], [0, 1]].
// Under a global translation t and rotation δψ about the origin (FEJ nullspace, SPEC §5.4)
// with the anchor fixed: δd = n(φ)·t + (u(φ)·a) δψ, δφ = δψ.
Eigen::Vector2d WallAboutOrigin(const Eigen::Vector2d& anchored, Vec2 anchor);
Eigen::Matrix2d WallAboutOriginJacobian(double phi_rad, Vec2 anchor);
Eigen::Vector2d WallAboutAnchor(const Eigen::Vector2d& line, Vec2 anchor);
Eigen::Matrix2d WallAboutAnchorJacobian(double phi_rad, Vec2 anchor);

}  // namespace irslam::slam
