// Planar polygon predicates shared by world validation and the true map: area, simplicity.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "core/vec2.h"

namespace irslam::worlds {

// Shoelace area of the closed ring p_0 … p_{n−1}: A = ½ Σ (p_i × p_{i+1}), > 0 when
// counter-clockwise.
double SignedArea(const std::vector<Vec2>& ring);

// True when the closed segments [a0, a1] and [b0, b1] share at least one point.
bool SegmentsIntersect(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1);

// The first pair of edges (i, j), i < j, of a polyline that cross or touch although they are
// not neighbours — edge i runs from p_i to p_{i+1} (and edge n−1 from p_{n−1} back to p_0 when
// `closed`). Neighbouring edges count too when they overlap (fold back on each other).
// nullopt for a simple polyline.
std::optional<std::pair<int, int>> FindSelfIntersection(const std::vector<Vec2>& points,
                                                        bool closed);

// Euclidean distance from p to the closed segment [a, b], m.
double DistanceToSegment(Vec2 p, Vec2 a, Vec2 b);

}  // namespace irslam::worlds
