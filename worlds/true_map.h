// The true map of a world: the free-space boundary as walls and corners (SPEC §6/§7).
//
// Solid = union of the thickened walls and the obstacles (Boost.Geometry). The boundary of
// the free-space region that holds the start pose is the true map: every boundary edge a
// true wall oriented with free space on its LEFT, every boundary vertex a true corner,
// concave where the boundary turns left, convex where it turns right.
#pragma once

#include <vector>

#include "core/vec2.h"
#include "worlds/world.h"

namespace irslam::worlds {

// A true wall: one boundary edge from `a` to `b`; free space lies to the left of a→b.
struct TrueWall {
  int index{0};         // position in TrueMap::walls
  int loop{0};          // which boundary ring (0 = outer ring, ≥1 = islands)
  Vec2 a, b;            // endpoints, m
  double phi_rad{0.0};  // direction of a→b, in (−π, π]
  double r_m{0.0};  // n(φ)·a with n(φ) = (−sin φ, cos φ): signed line offset (SPEC §5.2)
  double length_m() const;
};

// A true corner: a boundary vertex where wall `wall_in` ends and `wall_out` begins.
struct TrueCorner {
  int index{0};
  int loop{0};              // boundary ring, as TrueWall::loop
  Vec2 p;                   // vertex, m
  int wall_in{0};           // index of the edge arriving at p
  int wall_out{0};          // index of the edge leaving p
  bool concave{false};      // boundary turns left (inside corner of a room)
  bool right_angle{false};  // turn of ±90° within kRightAngleTolerance
  double turn_rad{0.0};     // signed turn from wall_in to wall_out, > 0 = left (concave)
  // Corner-feature orientation of SPEC §5.2: segment A along φ_c, segment B along φ_c + π/2,
  // quadrant {c + a·u(φ_c) + b·u(φ_c+π/2) : a, b ≥ 0} is free (concave) or solid (convex).
  // Defined for right-angle corners.
  double phi_c_rad{0.0};
};

struct TrueMap {
  std::vector<TrueWall> walls;
  std::vector<TrueCorner> corners;
};

inline constexpr double kRightAngleTolerance = 0.035;  // rad (2°)

// A ring of the solid region's outline (counter-clockwise for outer rings).
using Ring = std::vector<Vec2>;
// One connected solid piece: outer ring plus holes.
struct SolidPolygon {
  Ring outer;
  std::vector<Ring> holes;
};

// Solid geometry: the union of thick wall boxes and obstacles (circles approximated
// by polygons only here; Box2D gets true circles).
std::vector<SolidPolygon> ComputeSolid(const World& world);

// The free-space boundary around the start pose, split into walls and corners.
// Throws WorldError when the start lies in solid or the free space is not closed.
TrueMap ComputeTrueMap(const World& world);

// The geometric rules of SPEC §7 that need the solid: the start lies in free space, the
// robot body (a circle of robot.radius_m) overlaps no wall or obstacle, and the free space
// around the start is closed. Throws WorldError ("FILE: /start: expected …, got …").
void ValidateWorldGeometry(const World& world);

// Index of the true wall nearest to point p within tolerance_m, or −1.
int NearestTrueWall(const TrueMap& map, Vec2 p, double tolerance_m = 0.02);

}  // namespace irslam::worlds
