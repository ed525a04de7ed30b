#include "worlds/true_map.h"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_point.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "core/angle.h"
#include "worlds/world_error.h"

namespace irslam::worlds {
namespace {

namespace bg = boost::geometry;
using BPoint = bg::model::d2::point_xy<double>;
// Counter-clockwise outer rings, clockwise holes, closed (first point repeated last).
using BPolygon = bg::model::polygon<BPoint, /*ClockWise=*/false, /*Closed=*/true>;
using BMulti = bg::model::multi_polygon<BPolygon>;
using BRing = BPolygon::ring_type;

// Output coordinates are rounded to a 1 nm grid to remove floating-point noise of the
// union; vertices closer than kMergeDistance and vertices deviating less than it from the
// line through their neighbours are merged, so no sliver edges reach the map.
constexpr double kSnapPerMetre = 1e9;  // 1 nm grid; k / 1e9 is the double nearest k nm
constexpr double kMergeDistance_m = 1e-6;
// 32 sides: the polygon's edge midpoints sit at cos(π/32) = 99.5 % of the radius.
constexpr int kCircleSides = 32;
// Joints turning more than this get a bevel instead of a mitre (a mitre's tip would reach
// 1/cos(θ/2) half-thicknesses out: 2 at 120°).
constexpr double kMaxMitreTurn_rad = 2.0 * kPi / 3.0;

std::string FileOf(const World& world) {
  return world.source_path.empty() ? world.name : world.source_path;
}

BPoint ToB(Vec2 p) { return {p.x, p.y}; }
double Snap(double v) { return std::round(v * kSnapPerMetre) / kSnapPerMetre + 0.0; }
Vec2 FromB(const BPoint& p) { return {Snap(p.x()), Snap(p.y())}; }

BPolygon MakePolygon(const std::vector<Vec2>& points) {
  BPolygon polygon;
  for (Vec2 p : points) polygon.outer().push_back(ToB(p));
  bg::correct(polygon);  // closes the ring and orients it counter-clockwise
  return polygon;
}

// The thick boxes of one wall polyline plus a mitred joint piece at each interior vertex
// (every vertex when closed), so that right-angle joints are clean square corners.
std::vector<BPolygon> WallPieces(const WallDef& wall) {
  std::vector<BPolygon> pieces;
  const double h = 0.5 * wall.thickness_m;
  const std::size_t n = wall.points.size();
  const std::size_t segments = wall.closed ? n : n - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Vec2 a = wall.points[i], b = wall.points[(i + 1) % n];
    const Vec2 d = (b - a) / Norm(b - a), nrm = Perp(d);
    pieces.push_back(MakePolygon({a - h * nrm, b - h * nrm, b + h * nrm, a + h * nrm}));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!wall.closed && (i == 0 || i == n - 1)) continue;
    const Vec2 prev = wall.points[(i + n - 1) % n], v = wall.points[i],
               next = wall.points[(i + 1) % n];
    const Vec2 d1 = (v - prev) / Norm(v - prev), d2 = (next - v) / Norm(next - v);
    const Vec2 n1 = Perp(d1), n2 = Perp(d2);
    const double turn = std::atan2(Cross(d1, d2), Dot(d1, d2));
    if (std::abs(turn) < 1e-9) continue;  // straight through: the boxes already meet flush
    bg::model::multi_point<BPoint> hull_points;
    for (Vec2 p : {v + h * n1, v - h * n1, v + h * n2, v - h * n2}) hull_points.push_back(ToB(p));
    if (std::abs(turn) <= kMaxMitreTurn_rad) {
      // Mitre tip m on both outer offset lines: (m − v)·n_k = ∓h ⇒ m = v ∓ h (n1 + n2)/(1 + n1·n2);
      // the outer side is the right (−n) side of a left turn and the left side of a right turn.
      const double side = turn > 0 ? -1.0 : 1.0;
      hull_points.push_back(ToB(v + (side * h / (1.0 + Dot(n1, n2))) * (n1 + n2)));
    }
    BPolygon hull;
    bg::convex_hull(hull_points, hull);
    bg::correct(hull);
    pieces.push_back(hull);
  }
  return pieces;
}

BPolygon CirclePolygon(Vec2 center, double radius_m) {
  std::vector<Vec2> points;
  for (int k = 0; k < kCircleSides; ++k) {
    points.push_back(center + radius_m * UnitVector(2.0 * kPi * k / kCircleSides));
  }
  return MakePolygon(points);
}

// Balanced pairwise union (O(n log n) merges instead of growing one polygon n times).
BMulti Union(const std::vector<BPolygon>& pieces, const std::string& file) {
  std::vector<BMulti> level;
  for (const BPolygon& piece : pieces) level.push_back(BMulti{piece});
  try {
    while (level.size() > 1) {
      std::vector<BMulti> next;
      for (std::size_t i = 0; i + 1 < level.size(); i += 2) {
        BMulti out;
        bg::union_(level[i], level[i + 1], out);
        next.push_back(std::move(out));
      }
      if (level.size() % 2 == 1) next.push_back(std::move(level.back()));
      level = std::move(next);
    }
  } catch (const bg::exception& e) {
    throw WorldError(file, "/walls",
                     std::string("expected wall and obstacle geometry Boost.Geometry can unite, "
                                 "got a degenerate configuration (") +
                         e.what() + ")");
  }
  return level.empty() ? BMulti{} : level.front();
}

// Solid the true map is made of: walls and polygon obstacles. Circles are clutter that the
// map does not model; they are solid for the robot (see ComputeSolid, ValidateWorldGeometry)
// but their outline is neither wall nor corner.
BMulti MapSolid(const World& world) {
  std::vector<BPolygon> pieces;
  for (const WallDef& wall : world.walls) {
    for (BPolygon& p : WallPieces(wall)) pieces.push_back(std::move(p));
  }
  for (const ObstacleDef& obstacle : world.obstacles) {
    if (!obstacle.is_circle()) pieces.push_back(MakePolygon(obstacle.polygon));
  }
  return Union(pieces, FileOf(world));
}

std::string FormatPoint(Vec2 p) {
  std::ostringstream out;
  out << "(" << p.x << ", " << p.y << ")";
  return out.str();
}

// A ring as points without the closing duplicate, snapped, with near-duplicate and
// collinear vertices merged; reversed when `reverse`.
std::vector<Vec2> CleanRing(const BRing& ring, bool reverse) {
  std::vector<Vec2> points;
  for (const BPoint& p : ring) points.push_back(FromB(p));
  if (points.size() > 1 && Distance(points.front(), points.back()) <= kMergeDistance_m)
    points.pop_back();
  if (reverse) std::reverse(points.begin(), points.end());
  bool changed = true;
  while (changed && points.size() > 3) {
    changed = false;
    for (std::size_t i = 0; i < points.size() && points.size() > 3; ++i) {
      const std::size_t n = points.size();
      const Vec2 prev = points[(i + n - 1) % n], v = points[i], next = points[(i + 1) % n];
      const double chord = Distance(prev, next);
      const bool duplicate = Distance(prev, v) <= kMergeDistance_m;
      // Distance of v from the line prev→next, and v between them (not a spike).
      const bool collinear = chord > kMergeDistance_m &&
                             std::abs(Cross(next - prev, v - prev)) / chord <= kMergeDistance_m &&
                             Dot(v - prev, next - v) > 0.0;
      if (duplicate || collinear) {
        points.erase(points.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  // Start at the lowest vertex (then leftmost), so that the order does not depend on how
  // the union happened to emit the ring.
  auto key = [](Vec2 p) {
    return std::make_pair(std::llround(p.y / kMergeDistance_m),
                          std::llround(p.x / kMergeDistance_m));
  };
  const auto first = std::min_element(points.begin(), points.end(),
                                      [&](Vec2 a, Vec2 b) { return key(a) < key(b); });
  std::rotate(points.begin(), first, points.end());
  return points;
}

// Crossing-number point-in-ring test, independent of the ring's orientation. Callers only
// ask about points that are not on the ring (the start is off the solid; rings of a union
// are disjoint).
bool InsideRing(const BRing& ring, const BPoint& q) {
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const BPoint& a = ring[i];
    const BPoint& b = ring[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) {
      inside = !inside;
    }
  }
  return inside;
}

// The free-space face around the start: its boundary loops, each oriented with free
// space on the left (outer loop counter-clockwise, island loops clockwise).
std::vector<std::vector<Vec2>> FreeFaceLoops(const World& world, const BMulti& solid) {
  const BPoint start = ToB(world.start.translation());
  const std::string file = FileOf(world);
  if (bg::covered_by(start, solid)) {
    throw WorldError(file, "/start",
                     "expected a start pose in free space, got " +
                         FormatPoint(world.start.translation()) +
                         " inside solid geometry (a wall or obstacle)");
  }
  // The innermost hole of the solid that holds the start bounds its face.
  int owner = -1, hole_index = -1;
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < solid.size(); ++i) {
    for (std::size_t k = 0; k < solid[i].inners().size(); ++k) {
      const BRing& hole = solid[i].inners()[k];
      if (!InsideRing(hole, start)) continue;
      const double area = std::abs(bg::area(hole));
      if (area < best_area) {
        best_area = area;
        owner = static_cast<int>(i);
        hole_index = static_cast<int>(k);
      }
    }
  }
  if (owner < 0) {
    throw WorldError(file, "/walls",
                     "expected walls enclosing the free space around the start " +
                         FormatPoint(world.start.translation()) +
                         ", got an open free space (the robot could leave the world)");
  }
  const BRing& face_outer = solid[owner].inners()[hole_index];

  std::vector<std::vector<Vec2>> loops;
  // A hole ring runs clockwise; reversed it has the free space on its left.
  loops.push_back(CleanRing(solid[owner].inners()[hole_index], /*reverse=*/true));

  // Islands: solid pieces inside the face's outer ring that no other such piece encloses.
  std::vector<std::size_t> inside;
  for (std::size_t i = 0; i < solid.size(); ++i) {
    if (static_cast<int>(i) != owner && InsideRing(face_outer, solid[i].outer().front()))
      inside.push_back(i);
  }
  std::vector<std::vector<Vec2>> islands;
  for (std::size_t i : inside) {
    bool nested = false;
    for (std::size_t j : inside) {
      if (i == j) continue;
      for (const BRing& hole_ring : solid[j].inners()) {
        if (InsideRing(hole_ring, solid[i].outer().front())) nested = true;
      }
    }
    // An outer ring runs counter-clockwise around solid; reversed, free space is on its left.
    if (!nested) islands.push_back(CleanRing(solid[i].outer(), /*reverse=*/true));
  }
  std::sort(
      islands.begin(), islands.end(), [](const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
        return std::make_pair(a.front().y, a.front().x) < std::make_pair(b.front().y, b.front().x);
      });
  for (auto& island : islands) loops.push_back(std::move(island));
  return loops;
}

SolidPolygon ToSolidPolygon(const BPolygon& polygon) {
  SolidPolygon out;
  auto ring = [](const BRing& r) {
    Ring points;
    for (const BPoint& p : r) points.push_back(FromB(p));
    if (points.size() > 1 && points.front() == points.back()) points.pop_back();
    return points;
  };
  out.outer = ring(polygon.outer());
  for (const BRing& hole : polygon.inners()) out.holes.push_back(ring(hole));
  return out;
}

}  // namespace

double TrueWall::length_m() const { return Distance(a, b); }

std::vector<SolidPolygon> ComputeSolid(const World& world) {
  std::vector<BPolygon> pieces;
  for (const WallDef& wall : world.walls) {
    for (BPolygon& p : WallPieces(wall)) pieces.push_back(std::move(p));
  }
  for (const ObstacleDef& obstacle : world.obstacles) {
    pieces.push_back(obstacle.is_circle()
                         ? CirclePolygon(*obstacle.circle_center, obstacle.circle_radius_m)
                         : MakePolygon(obstacle.polygon));
  }
  std::vector<SolidPolygon> solid;
  for (const BPolygon& polygon : Union(pieces, FileOf(world)))
    solid.push_back(ToSolidPolygon(polygon));
  return solid;
}

TrueMap ComputeTrueMap(const World& world) {
  const std::vector<std::vector<Vec2>> loops = FreeFaceLoops(world, MapSolid(world));
  TrueMap map;
  for (std::size_t loop = 0; loop < loops.size(); ++loop) {
    const std::vector<Vec2>& ring = loops[loop];
    const int first = static_cast<int>(map.walls.size());
    const int n = static_cast<int>(ring.size());
    for (int i = 0; i < n; ++i) {
      TrueWall wall;
      wall.index = first + i;
      wall.loop = static_cast<int>(loop);
      wall.a = ring[i];
      wall.b = ring[(i + 1) % n];
      wall.phi_rad = std::atan2(wall.b.y - wall.a.y, wall.b.x - wall.a.x);
      // r = n(φ)·a, n(φ) = (−sin φ, cos φ)
      wall.r_m = Dot(Vec2{-std::sin(wall.phi_rad), std::cos(wall.phi_rad)}, wall.a);
      map.walls.push_back(wall);
    }
    for (int i = 0; i < n; ++i) {
      const TrueWall& in = map.walls[first + (i + n - 1) % n];
      const TrueWall& out = map.walls[first + i];
      TrueCorner corner;
      corner.index = static_cast<int>(map.corners.size());
      corner.loop = static_cast<int>(loop);
      corner.p = ring[i];
      corner.wall_in = in.index;
      corner.wall_out = out.index;
      const Vec2 d_in = UnitVector(in.phi_rad), d_out = UnitVector(out.phi_rad);
      corner.turn_rad = std::atan2(Cross(d_in, d_out), Dot(d_in, d_out));
      corner.concave = corner.turn_rad > 0.0;
      corner.right_angle = std::abs(std::abs(corner.turn_rad) - 0.5 * kPi) <= kRightAngleTolerance;
      // Concave: the free quadrant is spanned by d_out and −d_in = rot(+90°)·d_out ⇒ φ_c = φ_out
      // (segment A = wall_out, B = wall_in). Convex: the solid quadrant is spanned by −d_in and
      // d_out = rot(+90°)·(−d_in) ⇒ φ_c = φ_in + π (segment A = wall_in, B = wall_out).
      corner.phi_c_rad = corner.concave ? out.phi_rad : WrapAngle(in.phi_rad + kPi);
      map.corners.push_back(corner);
    }
  }
  return map;
}

void ValidateWorldGeometry(const World& world) {
  const BMulti map_solid = MapSolid(world);
  FreeFaceLoops(world, map_solid);  // throws for a start in solid or an open free space
  const Vec2 start = world.start.translation();
  const std::string file = FileOf(world);
  double clearance_m = bg::distance(ToB(start), map_solid);
  for (const ObstacleDef& obstacle : world.obstacles) {
    if (!obstacle.is_circle()) continue;
    const double d = Distance(start, *obstacle.circle_center) - obstacle.circle_radius_m;
    if (d <= 0.0) {
      throw WorldError(file, "/start",
                       "expected a start pose in free space, got " + FormatPoint(start) +
                           " inside a circle obstacle");
    }
    clearance_m = std::min(clearance_m, d);
  }
  if (clearance_m < world.robot.radius_m) {
    std::ostringstream out;
    out << "expected the robot body (radius " << world.robot.radius_m
        << " m) clear of solid geometry, got a clearance of " << clearance_m << " m at "
        << FormatPoint(start) << " (the body overlaps a wall or obstacle)";
    throw WorldError(file, "/start", out.str());
  }
}

int NearestTrueWall(const TrueMap& map, Vec2 p, double tolerance_m) {
  int best = -1;
  double best_distance = tolerance_m;
  // A wall whose bounding box, grown by the tolerance, does not hold p is farther than the
  // tolerance (with a micrometre to spare for the rounding of the distance below), so it can
  // be skipped without its distance: the same answer, without a hypot per wall and beam.
  const double reach_m = tolerance_m + 1e-6;
  for (const TrueWall& wall : map.walls) {
    if (p.x < std::min(wall.a.x, wall.b.x) - reach_m || p.x > std::max(wall.a.x, wall.b.x) + reach_m ||
        p.y < std::min(wall.a.y, wall.b.y) - reach_m || p.y > std::max(wall.a.y, wall.b.y) + reach_m) {
      continue;
    }
    const Vec2 d = wall.b - wall.a;
    const double len2 = Dot(d, d);
    const double t = len2 > 0.0 ? std::clamp(Dot(p - wall.a, d) / len2, 0.0, 1.0) : 0.0;
    const double distance = Distance(p, wall.a + t * d);
    if (distance <= best_distance) {
      if (best < 0 || distance < best_distance) best = wall.index;
      best_distance = distance;
    }
  }
  return best;
}

}  // namespace irslam::worlds
