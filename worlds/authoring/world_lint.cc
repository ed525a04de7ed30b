#include "worlds/authoring/world_lint.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <boost/geometry/algorithms/point_on_surface.hpp>

#include "worlds/boost_geometry.h"
#include "worlds/polygon.h"

namespace irslam::worlds {
namespace {

std::string Fmt(double v) {
  std::ostringstream out;
  out.precision(3);
  out << std::fixed << v;
  return out.str();
}
std::string Fmt(Vec2 p) { return "(" + Fmt(p.x) + ", " + Fmt(p.y) + ")"; }

// A free region: the hole of a solid piece minus the solid islands inside it.
struct FreeRegion {
  BgPolygon polygon;
  bool holds_start{false};
};

std::vector<FreeRegion> FreeRegions(const std::vector<SolidPolygon>& solid, Vec2 start) {
  std::vector<BgPolygon> holes;
  for (const SolidPolygon& piece : solid) {
    for (const Ring& hole : piece.holes) {
      BgPolygon p;
      p.outer() = ToRing(hole);
      bg::correct(p);
      holes.push_back(std::move(p));
    }
  }
  std::vector<FreeRegion> regions;
  for (const BgPolygon& hole : holes) {
    FreeRegion region;
    region.polygon = hole;
    // Islands: solid pieces inside this hole and not inside a smaller hole within it.
    for (const SolidPolygon& island : solid) {
      if (island.outer.empty() || !bg::within(ToBg(island.outer.front()), hole)) continue;
      bool nested = false;
      for (const BgPolygon& other : holes) {
        if (&other == &hole || !bg::within(ToBg(island.outer.front()), other)) continue;
        if (bg::within(other.outer().front(), hole)) nested = true;  // other lies inside hole
      }
      if (nested) continue;
      BgRing ring = ToRing(island.outer);
      region.polygon.inners().push_back(std::move(ring));
    }
    bg::correct(region.polygon);
    regions.push_back(std::move(region));
  }
  // The start's region: the smallest hole holding it.
  int best = -1;
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < regions.size(); ++i) {
    BgPolygon outer;
    outer.outer() = regions[i].polygon.outer();
    if (!bg::within(ToBg(start), outer)) continue;
    const double area = bg::area(outer);
    if (area < best_area) {
      best_area = area;
      best = static_cast<int>(i);
    }
  }
  if (best >= 0) regions[best].holds_start = true;
  return regions;
}

// Minkowski erosion of a free region by a disk: the places the robot's centre can be.
BgMulti Erode(const BgPolygon& region, double radius_m) {
  namespace bs = bg::strategy::buffer;
  const bs::distance_symmetric<double> distance(-radius_m);
  const bs::side_straight side;
  const bs::join_round join(36);  // arcs around the free region's reflex (solid) corners
  const bs::end_flat end;
  const bs::point_circle circle(36);
  BgMulti out;
  bg::buffer(region, out, distance, side, join, end, circle);
  return out;
}

// Closest points p (on a0a1) and q (on b0b1) of two non-crossing segments; returns |p − q|.
double ClosestPoints(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1, Vec2& p, Vec2& q) {
  auto project = [](Vec2 x, Vec2 s0, Vec2 s1) {
    const Vec2 d = s1 - s0;
    const double len2 = Dot(d, d);
    const double t = len2 > 0.0 ? std::clamp(Dot(x - s0, d) / len2, 0.0, 1.0) : 0.0;
    return s0 + t * d;
  };
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](Vec2 u, Vec2 v) {
    const double d = Distance(u, v);
    if (d < best) {
      best = d;
      p = u;
      q = v;
    }
  };
  consider(a0, project(a0, b0, b1));
  consider(a1, project(a1, b0, b1));
  consider(project(b0, a0, a1), b0);
  consider(project(b1, a0, a1), b1);
  return best;
}

struct Edge {
  Vec2 a, b;  // free space on the left of a→b
};

// The region's boundary edges, each with the free space on its left.
std::vector<Edge> FreeLeftEdges(const BgPolygon& region) {
  std::vector<Edge> edges;
  auto add_ring = [&](const BgRing& ring, bool outer) {
    std::vector<Vec2> pts;
    for (const BgPoint& p : ring) pts.push_back(FromBg(p));
    if (pts.size() > 1 && pts.front() == pts.back()) pts.pop_back();
    double area2 = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) area2 += Cross(pts[i], pts[(i + 1) % pts.size()]);
    // Outer ring counter-clockwise, island rings clockwise: free space on the left.
    if ((area2 > 0.0) != outer) std::reverse(pts.begin(), pts.end());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Vec2 a = pts[i], b = pts[(i + 1) % pts.size()];
      if (Distance(a, b) > 1e-12) edges.push_back({a, b});
    }
  };
  add_ring(region.outer(), true);
  for (const BgRing& inner : region.inners()) add_ring(inner, false);
  return edges;
}

}  // namespace

std::string LintKindName(LintKind kind) {
  switch (kind) {
    case LintKind::kNarrowGap: return "narrow gap";
    case LintKind::kUnreachableRegion: return "unreachable region";
    case LintKind::kShortWall: return "short wall";
    case LintKind::kClutterGap: return "clutter gap";
    case LintKind::kClutterTrap: return "clutter trap";
  }
  return "?";
}

std::vector<LintWarning> LintWorld(const World& world, const TrueMap& map,
                                   const LintOptions& options) {
  std::vector<LintWarning> warnings;
  const double r = world.robot.radius_m;
  const double diameter = 2.0 * r;
  const std::vector<SolidPolygon> solid = ComputeSolid(world);
  BgMulti solid_bg;
  for (const SolidPolygon& piece : solid) {
    BgPolygon p;
    p.outer() = ToRing(piece.outer);
    for (const Ring& hole : piece.holes) p.inners().push_back(ToRing(hole));
    bg::correct(p);
    solid_bg.push_back(std::move(p));
  }
  const Vec2 start = world.start.translation();
  const std::vector<FreeRegion> regions = FreeRegions(solid, start);

  // --- Reachability: erode by the robot radius (2 mm short of it, so that a start exactly
  // r from a wall still lies inside), keep the piece holding the start.
  const double erosion = std::max(0.0, r - 0.002);
  for (const FreeRegion& region : regions) {
    const BgMulti eroded = Erode(region.polygon, erosion);
    int start_piece = -1;
    if (region.holds_start) {
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < eroded.size(); ++i) {
        const double d = bg::distance(ToBg(start), eroded[i]);
        if (d < nearest) {
          nearest = d;
          start_piece = static_cast<int>(i);
        }
      }
    }
    for (std::size_t i = 0; i < eroded.size(); ++i) {
      if (static_cast<int>(i) == start_piece) continue;
      const double area = bg::area(eroded[i]);
      if (area < options.min_region_area_m2) continue;
      BgPoint inside{0.0, 0.0};
      bg::point_on_surface(eroded[i], inside);
      LintWarning w;
      w.kind = LintKind::kUnreachableRegion;
      w.location = FromBg(inside);
      w.value = area;
      w.message = LintKindName(w.kind) + ": free space around " + Fmt(w.location) +
                  " (" + Fmt(area) + " m² for the robot's centre) cannot be reached from the start: " +
                  (region.holds_start ? "every way there is narrower than the robot (" + Fmt(diameter) + " m)"
                                      : std::string("it is enclosed by walls"));
      warnings.push_back(std::move(w));
    }
  }

  // --- Narrow gaps: two facing boundary edges of the start's free space, closer than the
  // robot's diameter, with free space between them.
  for (const FreeRegion& region : regions) {
    if (!region.holds_start) continue;
    const std::vector<Edge> edges = FreeLeftEdges(region.polygon);
    struct Gap {
      double width;
      Vec2 mid;
    };
    std::vector<Gap> gaps;
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const Vec2 di = (edges[i].b - edges[i].a) / Distance(edges[i].a, edges[i].b);
      for (std::size_t j = i + 1; j < edges.size(); ++j) {
        const Vec2 dj = (edges[j].b - edges[j].a) / Distance(edges[j].a, edges[j].b);
        if (Dot(di, dj) > -0.5) continue;  // not facing each other (within 60° of opposite)
        Vec2 p, q;
        const double d = ClosestPoints(edges[i].a, edges[i].b, edges[j].a, edges[j].b, p, q);
        if (d <= 1e-6 || d >= diameter) continue;
        if (Cross(di, q - p) <= 1e-9 * d || Cross(dj, p - q) <= 1e-9 * d) continue;
        bool free_between = true;
        for (double t : {0.25, 0.5, 0.75}) {
          if (bg::covered_by(ToBg(p + t * (q - p)), solid_bg)) free_between = false;
        }
        if (free_between) gaps.push_back({d, 0.5 * (p + q)});
      }
    }
    std::stable_sort(gaps.begin(), gaps.end(),
                     [](const Gap& u, const Gap& v) { return u.width < v.width; });
    std::vector<Gap> kept;
    for (const Gap& g : gaps) {
      const bool near_kept = std::any_of(kept.begin(), kept.end(), [&](const Gap& k) {
        return Distance(k.mid, g.mid) < diameter;
      });
      if (!near_kept) kept.push_back(g);
    }
    for (const Gap& g : kept) {
      LintWarning w;
      w.kind = LintKind::kNarrowGap;
      w.location = g.mid;
      w.value = g.width;
      w.message = LintKindName(w.kind) + ": " + Fmt(g.width) + " m wide at " + Fmt(g.mid) +
                  ", narrower than the robot (" + Fmt(diameter) + " m)";
      warnings.push_back(std::move(w));
    }
  }

  // --- Short walls of the true map.
  for (const TrueWall& wall : map.walls) {
    const double length = wall.length_m();
    if (length >= options.min_wall_length_m - 1e-6) continue;  // 1 µm: rounding of the union
    LintWarning w;
    w.kind = LintKind::kShortWall;
    w.location = 0.5 * (wall.a + wall.b);
    w.value = length;
    w.message = LintKindName(w.kind) + ": true wall " + std::to_string(wall.index) + " at " +
                Fmt(w.location) + " is " + Fmt(length) + " m long, shorter than the sensors resolve (" +
                Fmt(options.min_wall_length_m) + " m)";
    warnings.push_back(std::move(w));
  }

  // --- Clutter: circles (legs) against the walls of the start's free space and each other.
  // The gap is the free distance between the surfaces; 1 mm or less counts as touching.
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const ObstacleDef& leg = world.obstacles[i];
    if (!leg.is_circle()) continue;
    const Vec2 c = *leg.circle_center;
    double wall_gap = std::numeric_limits<double>::infinity();
    Vec2 wall_point;
    for (const TrueWall& wall : map.walls) {
      const double d = DistanceToSegment(c, wall.a, wall.b) - leg.circle_radius_m;
      if (d < wall_gap) {
        wall_gap = d;
        const Vec2 ab = wall.b - wall.a;
        const double t = std::clamp(Dot(c - wall.a, ab) / std::max(Dot(ab, ab), 1e-18), 0.0, 1.0);
        wall_point = wall.a + t * ab;
      }
    }
    if (wall_gap > 1e-3 && wall_gap < diameter) {
      LintWarning w;
      w.kind = LintKind::kClutterGap;
      w.location = c;
      w.value = wall_gap;
      w.message = LintKindName(w.kind) + ": the circle obstacle at " + Fmt(c) + " leaves " + Fmt(wall_gap) +
                  " m to the wall at " + Fmt(wall_point) + ": the robot (" + Fmt(diameter) +
                  " m) cannot pass between them";
      warnings.push_back(std::move(w));
    } else if (wall_gap >= diameter && wall_gap < diameter + options.trap_margin_m) {
      LintWarning w;
      w.kind = LintKind::kClutterTrap;
      w.location = c;
      w.value = wall_gap;
      w.message = LintKindName(w.kind) + ": the circle obstacle at " + Fmt(c) + " leaves " + Fmt(wall_gap) +
                  " m to the wall at " + Fmt(wall_point) + ": the robot (" + Fmt(diameter) +
                  " m) fits between them with " + Fmt(wall_gap - diameter) +
                  " m to spare, and wall following or edge cleaning along that wall meets the obstacle; keep at least " +
                  Fmt(diameter + options.trap_margin_m) + " m or less than " + Fmt(diameter) + " m";
      warnings.push_back(std::move(w));
    }
    for (std::size_t j = i + 1; j < world.obstacles.size(); ++j) {
      const ObstacleDef& other = world.obstacles[j];
      if (!other.is_circle()) continue;
      const double gap = Distance(c, *other.circle_center) - leg.circle_radius_m - other.circle_radius_m;
      if (!(gap > 1e-3 && gap < diameter)) continue;
      LintWarning w;
      w.kind = LintKind::kClutterGap;
      w.location = 0.5 * (c + *other.circle_center);
      w.value = gap;
      w.message = LintKindName(w.kind) + ": the circle obstacles at " + Fmt(c) + " and " +
                  Fmt(*other.circle_center) + " are " + Fmt(gap) + " m apart: the robot (" +
                  Fmt(diameter) + " m) cannot pass between them";
      warnings.push_back(std::move(w));
    }
  }

  std::stable_sort(warnings.begin(), warnings.end(), [](const LintWarning& a, const LintWarning& b) {
    if (a.kind != b.kind) return a.kind < b.kind;
    if (a.location.y != b.location.y) return a.location.y < b.location.y;
    return a.location.x < b.location.x;
  });
  return warnings;
}

}  // namespace irslam::worlds
