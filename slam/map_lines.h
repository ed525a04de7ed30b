// The lines of a filter's map: every stand-alone wall and every segment of a corner as one
// canonical line (r, φ) (free side on the left, SPEC §5.2) with its observed end points and
// its Jacobian with respect to the feature's state — the common view that association,
// corner initialisation, loop closure on lines and map output take of walls and corners.
//
// A wall's state is anchored (ekf_slam.h): its line is WallAboutOrigin of it, J the Jacobian
// of that. For a corner segment on the line of direction δ = φ_c + const through c, r = n(δ)·c:
//   ∂r/∂(x_c, y_c) = n(δ),  ∂r/∂φ_c = −u(δ)·c,  ∂δ/∂φ_c = 1.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/vec2.h"
#include "slam/corner_model.h"
#include "slam/ekf_slam.h"

namespace irslam::slam {

struct MapLine {
  const StateBlock* block{nullptr};
  CornerSegment segment{CornerSegment::kA};  // kA for a wall
  Eigen::Vector2d wall{Eigen::Vector2d::Zero()};  // the canonical line (r, φ)
  Eigen::Matrix<double, 2, 3> J{Eigen::Matrix<double, 2, 3>::Zero()};  // ∂wall/∂(block params)
  Vec2 a, b;                  // observed end points (a corner's segment: a = the corner point)
  double direction_rad{0.0};  // a corner segment's direction from its corner point
};

// The segments a feature block has: one for a wall, A and B for a corner.
std::vector<CornerSegment> SegmentsOf(const StateBlock& b);

// The line of segment `segment` of feature `b` (kA for a wall).
MapLine MapLineOf(const EkfSlam& f, const StateBlock& b, CornerSegment segment);

// Only the line (r, φ) of segment `segment` of feature `b`.
Eigen::Vector2d LineParams(const EkfSlam& f, const StateBlock& b, CornerSegment segment);

// Every line of the map in block order (a corner's A before its B).
std::vector<MapLine> MapLines(const EkfSlam& f);

}  // namespace irslam::slam
