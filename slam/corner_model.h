// The corner observation model: the range an IR beam measures to segment A or B of a
// right-angle corner (x_c, y_c, φ_c), concave or convex (SPEC §5.2, thesis eq. 15–16).
//
//   Q = {c + a·u(φ_c) + b·u(φ_c + π/2) : a, b ≥ 0}; segment A along φ_c, B along φ_c + π/2.
//   Concave: Q is free space (inside corner of a room). Convex: Q is solid.
//   z_A = n(φ_c)·(c − o) / sin(β − φ_c)            (D_A = sin(β − φ_c))
//   z_B = u(φ_c)·(c − o) / cos(β − φ_c)            (D_B = cos(β − φ_c))
//   Jacobians (o = p_r + R(θ)s, β = θ + ψ):
//   A: ∂z/∂p_r = −n/D_A, ∂z/∂θ = (−n·∂o/∂θ − z cos(β−φ_c))/D_A,
//      ∂z/∂c = n/D_A,    ∂z/∂φ_c = (−u·(c − o) + z cos(β−φ_c))/D_A
//   B: ∂z/∂p_r = −u/D_B, ∂z/∂θ = (−u·∂o/∂θ + z sin(β−φ_c))/D_B,
//      ∂z/∂c = u/D_B,    ∂z/∂φ_c = (n·(c − o) − z sin(β−φ_c))/D_B
//   Free-side normals: concave A n(φ_c), B u(φ_c); convex A −n(φ_c), B −u(φ_c).
//   Canonical wall directions (free on the left) of the segments, for a robot that follows
//   the boundary with free space on its left: concave: B (φ_c − π/2) comes in, A (φ_c) goes
//   out; convex: A (φ_c + π) comes in, B (φ_c + π/2) goes out.
//   For a concave corner A is the thesis's left segment, B its right; convex swaps them.
#pragma once

#include <Eigen/Core>

#include "slam/range_prediction.h"

namespace irslam::slam {

enum class CornerType { kConcave, kConvex };
enum class CornerSegment { kA, kB };

// corner = (x_c, y_c, φ_c). along_m = a (segment A) or b (segment B) of the hit point.
RangePrediction PredictCornerRange(const Eigen::Vector3d& pose, const Eigen::Vector3d& corner,
                                   CornerType type, CornerSegment segment,
                                   const SensorModel& sensor,
                                   double max_incidence_rad = kDefaultMaxIncidenceRad);
// The same with the ray-independent trigonometry given (MakePredictionTrig(θ, φ_c, limit)).
RangePrediction PredictCornerRange(const Eigen::Vector3d& pose, const Eigen::Vector3d& corner,
                                   CornerType type, CornerSegment segment,
                                   const SensorModel& sensor, const PredictionTrig& trig);

// The canonical wall (r_w, φ_w) (free side on the left) that a corner segment lies on.
Eigen::Vector2d CornerSegmentWall(const Eigen::Vector3d& corner, CornerType type,
                                  CornerSegment segment);

}  // namespace irslam::slam
