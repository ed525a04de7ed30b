// Splits a world's solid geometry into the convex polygons (≤ 8 vertices) Box2D collides.
//
// Walls become one box per polyline segment plus a joint piece at every inner vertex
// (the hull of both boxes' end edges and the miter point, so corners are closed: at a
// right angle the joint fills the outer t × t square). Obstacle polygons are ear-clipped
// into triangles, then neighbouring pieces are merged while the union stays convex and has
// at most 8 vertices (Hertel–Mehlhorn). No chain shapes: they collide on one side only.
#pragma once

#include <vector>

#include "core/vec2.h"
#include "worlds/world.h"

namespace irslam::engine {

using ConvexPolygon = std::vector<Vec2>;  // counter-clockwise, 3..8 vertices

inline constexpr int kMaxPieceVertices = 8;  // b2_maxPolygonVertices

// Convex hull, counter-clockwise, without collinear points (Andrew's monotone chain).
ConvexPolygon ConvexHull(std::vector<Vec2> points);

// Signed area (> 0 for counter-clockwise).
double SignedArea(const std::vector<Vec2>& polygon);

// Convex pieces of a simple polygon (either orientation). Their union is the polygon.
std::vector<ConvexPolygon> DecomposeSimplePolygon(const std::vector<Vec2>& polygon);

// Convex pieces of a thick wall polyline.
std::vector<ConvexPolygon> WallPieces(const worlds::WallDef& wall);

}  // namespace irslam::engine
