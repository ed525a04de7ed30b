// Adds a right-angle corner to the filter from a known map line W and one beam whose hit
// point lies on the perpendicular wall (SPEC §5.3), with the full joint covariance: the one
// corner augmentation that oracle and scenario association share.
//
//   corner = g(x_r, W, z) (feature_init.h: c = p − (n·p − r_w)·n, φ_c from W and the type)
//   G_x = [∂g/∂p · ∂p/∂x_r,  ∂g/∂W · ∂W/∂(W's feature)],   G_z R G_zᵀ with R = σ(z)²
//
// Observed extents: the known segment keeps the part of W's observed extent on the corner's
// side of the corner point (a stand-alone wall), or — when W is a segment of another corner
// (chaining) — runs exactly between the two corner points and is closed at both; the new
// segment reaches the beam's hit. A stand-alone wall W then leaves the state: it is a
// deterministic function of the corner, so no information is lost.
#pragma once

#include "slam/corner_model.h"
#include "slam/ekf_slam.h"
#include "slam/map_lines.h"

namespace irslam::slam {

struct CornerAugmentation {
  int corner_id{-1};
  CornerSegment known_segment{CornerSegment::kA};  // the segment W became
  CornerSegment new_segment{CornerSegment::kB};    // the segment the beam hit
  int absorbed_wall_id{-1};  // the stand-alone wall that left the state (−1 when chaining)
  int source_corner_id{-1};  // chaining: the corner whose segment W was (its segment closed)
  double closed_length_m{0.0};  // chaining: the shared segment's length
};

// `known` is a line of `f` (MapLineOf); `known_segment` says which segment of the new corner
// W becomes. The beam is sensor `sensor` with reading `range_m` at the current pose.
CornerAugmentation AddCornerFromLine(EkfSlam& f, const MapLine& known, CornerType type,
                                     CornerSegment known_segment, int sensor, double range_m);

// For a corner seen from a wall W that ends where the robot heads: the segment W becomes.
// Concave: incoming wall = B, outgoing = A; convex: incoming = A, outgoing = B.
inline CornerSegment KnownSegmentOf(CornerType type, bool wall_is_incoming) {
  return (wall_is_incoming == (type == CornerType::kConcave)) ? CornerSegment::kB
                                                              : CornerSegment::kA;
}

inline CornerSegment OtherSegment(CornerSegment s) {
  return s == CornerSegment::kA ? CornerSegment::kB : CornerSegment::kA;
}

}  // namespace irslam::slam
