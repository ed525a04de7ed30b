// Specifies the true map (SPEC §6/§7): free-space boundary edges as walls with free space on
// their left, vertices as corners typed concave/convex with the SPEC §5.2 orientation φ_c,
// checked against hand-computed answers for the shipped L-room and furniture room.
#include "worlds/true_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/angle.h"
#include "worlds/world_error.h"
#include "worlds/world_loader.h"

namespace irslam::worlds {
namespace {

constexpr double kTol = 1e-9;

World Shipped(const std::string& name) {
  return LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + name + ".json");
}

// Independent point-in-polygon (crossing number), for checking φ_c quadrants.
bool Inside(const std::vector<Vec2>& polygon, Vec2 q) {
  bool inside = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2 a = polygon[i], b = polygon[j];
    if ((a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

struct ExpectedCorner {
  Vec2 p;
  bool concave;
  bool right_angle;
  double phi_c_rad;
};

// Checks one loop: walls run vertex k → k+1, corner k sits at vertex k between wall k−1 and k.
void ExpectLoop(const TrueMap& map, int loop, int first,
                const std::vector<ExpectedCorner>& expected) {
  const int n = static_cast<int>(expected.size());
  for (int k = 0; k < n; ++k) {
    SCOPED_TRACE("loop " + std::to_string(loop) + " vertex " + std::to_string(k));
    const TrueWall& wall = map.walls[first + k];
    const Vec2 a = expected[k].p, b = expected[(k + 1) % n].p;
    EXPECT_EQ(wall.loop, loop);
    EXPECT_NEAR(wall.a.x, a.x, kTol);
    EXPECT_NEAR(wall.a.y, a.y, kTol);
    EXPECT_NEAR(wall.b.x, b.x, kTol);
    EXPECT_NEAR(wall.b.y, b.y, kTol);
    const double phi = std::atan2(b.y - a.y, b.x - a.x);
    EXPECT_NEAR(WrapAngle(wall.phi_rad - phi), 0.0, kTol);
    EXPECT_NEAR(wall.r_m, -std::sin(phi) * a.x + std::cos(phi) * a.y, kTol);
    const TrueCorner& corner = map.corners[first + k];
    EXPECT_NEAR(corner.p.x, a.x, kTol);
    EXPECT_NEAR(corner.p.y, a.y, kTol);
    EXPECT_EQ(corner.wall_out, first + k);
    EXPECT_EQ(corner.wall_in, first + (k + n - 1) % n);
    EXPECT_EQ(corner.concave, expected[k].concave);
    EXPECT_EQ(corner.right_angle, expected[k].right_angle);
    EXPECT_NEAR(WrapAngle(corner.phi_c_rad - expected[k].phi_c_rad), 0.0, kTol);
  }
}

constexpr double kHalfPi = kPi / 2;

TEST(TrueMapTest, LRoomHasSixWallsFiveConcaveCornersAndOneConvex) {
  const TrueMap map = ComputeTrueMap(Shipped("l_room"));
  ASSERT_EQ(map.walls.size(), 6u);
  ASSERT_EQ(map.corners.size(), 6u);
  // Free space (0,0)-(5,0)-(5,3)-(3,3)-(3,5)-(0,5), walked counter-clockwise. Concave φ_c is
  // the outgoing wall's direction; the convex (3,3) has its solid quadrant x ≥ 3, y ≥ 3 ⇒ φ_c = 0.
  ExpectLoop(map, 0, 0,
             {{{0, 0}, true, true, 0.0},
              {{5, 0}, true, true, kHalfPi},
              {{5, 3}, true, true, kPi},
              {{3, 3}, false, true, 0.0},
              {{3, 5}, true, true, kPi},
              {{0, 5}, true, true, -kHalfPi}});
}

TEST(TrueMapTest, LRoomCornerQuadrantsAreFreeWhenConcaveAndSolidWhenConvex) {
  const std::vector<Vec2> free_space = {{0, 0}, {5, 0}, {5, 3}, {3, 3}, {3, 5}, {0, 5}};
  const TrueMap map = ComputeTrueMap(Shipped("l_room"));
  for (const TrueCorner& c : map.corners) {
    SCOPED_TRACE("corner " + std::to_string(c.index));
    // A point inside the quadrant {c + a·u(φ_c) + b·u(φ_c + π/2) : a, b ≥ 0}.
    const Vec2 q = c.p + 0.05 * (UnitVector(c.phi_c_rad) + UnitVector(c.phi_c_rad + kHalfPi));
    EXPECT_EQ(Inside(free_space, q), c.concave);
  }
}

TEST(TrueMapTest, WallsHaveFreeSpaceOnTheirLeft) {
  for (const char* name : {"rectangle", "l_room", "furniture_room", "two_rooms", "wet_patch"}) {
    SCOPED_TRACE(name);
    const World world = Shipped(name);
    const TrueMap map = ComputeTrueMap(world);
    const std::vector<SolidPolygon> solid = ComputeSolid(world);
    for (const TrueWall& w : map.walls) {
      const Vec2 mid = 0.5 * (w.a + w.b);
      const Vec2 n{-std::sin(w.phi_rad), std::cos(w.phi_rad)};
      auto in_solid = [&](Vec2 q) {
        for (const SolidPolygon& s : solid) {
          bool in_hole = false;
          for (const Ring& h : s.holes) in_hole = in_hole || Inside(h, q);
          if (Inside(s.outer, q) && !in_hole) return true;
        }
        return false;
      };
      EXPECT_FALSE(in_solid(mid + 1e-3 * n)) << "wall " << w.index;
      EXPECT_TRUE(in_solid(mid - 1e-3 * n)) << "wall " << w.index;
    }
  }
}

TEST(TrueMapTest, FurnitureRoomCabinetsAreMapCornersAndTableLegsAreNot) {
  const TrueMap map = ComputeTrueMap(Shipped("furniture_room"));
  // Outer loop: room (0,0)-(6,4.5) indented by the bottom cabinet (2..3.2, 0..0.5), the left
  // cabinet (0..0.6, 3..3.9) and cut by the corner cabinet's diagonal x + y = 9.7, which
  // makes two 45° (non-right-angle) concave corners. Island: the cabinet (3.5..4.3, 2..2.6),
  // walked clockwise. The four table legs (circles) add nothing.
  ASSERT_EQ(map.walls.size(), 17u);
  ASSERT_EQ(map.corners.size(), 17u);
  const double diagonal = 3 * kPi / 4;  // direction of (6, 3.7) → (5.2, 4.5)
  ExpectLoop(map, 0, 0,
             {{{0, 0}, true, true, 0.0},
              {{2, 0}, true, true, kHalfPi},
              {{2, 0.5}, false, true, -kHalfPi},
              {{3.2, 0.5}, false, true, kPi},
              {{3.2, 0}, true, true, 0.0},
              {{6, 0}, true, true, kHalfPi},
              {{6, 3.7}, true, false, diagonal},
              {{5.2, 4.5}, true, false, kPi},
              {{0, 4.5}, true, true, -kHalfPi},
              {{0, 3.9}, true, true, 0.0},
              {{0.6, 3.9}, false, true, kPi},
              {{0.6, 3.0}, false, true, kHalfPi},
              {{0, 3.0}, true, true, -kHalfPi}});
  ExpectLoop(map, 1, 13,
             {{{3.5, 2.0}, false, true, 0.0},
              {{3.5, 2.6}, false, true, -kHalfPi},
              {{4.3, 2.6}, false, true, kPi},
              {{4.3, 2.0}, false, true, kHalfPi}});
  EXPECT_NEAR(map.corners[6].turn_rad, kPi / 4, kTol);
}

TEST(TrueMapTest, SolidKeepsTableLegsAsPolygons) {
  const std::vector<SolidPolygon> solid = ComputeSolid(Shipped("furniture_room"));
  // Walls + three wall cabinets (one piece with one hole), the free cabinet, four legs.
  ASSERT_EQ(solid.size(), 6u);
  int with_hole = 0, legs = 0;
  for (const SolidPolygon& s : solid) {
    with_hole += s.holes.size() == 1 ? 1 : 0;
    double area = 0;
    for (std::size_t i = 0; i < s.outer.size(); ++i)
      area += Cross(s.outer[i], s.outer[(i + 1) % s.outer.size()]);
    area *= 0.5;
    EXPECT_GT(area, 0.0) << "outer rings run counter-clockwise";
    if (std::abs(area - kPi * 0.025 * 0.025) < 0.01 * kPi * 0.025 * 0.025) ++legs;
  }
  EXPECT_EQ(with_hole, 1);
  EXPECT_EQ(legs, 4);
}

TEST(TrueMapTest, SpecExampleGivesIslandsForTheObstacleAndTheStubWall) {
  const World world = ParseWorld(R"({
    "name": "l-room",
    "walls": [
      { "points": [[0, 0], [5, 0], [5, 3], [3, 3], [3, 5], [0, 5]], "closed": true, "thickness": 0.1 },
      { "points": [[1.5, 3.0], [1.5, 4.2]] } ],
    "obstacles": [
      { "polygon": [[3.6, 0.6], [4.2, 0.6], [4.2, 1.0], [3.6, 1.0]] },
      { "circle": { "center": [1.0, 1.2], "radius": 0.03 } } ],
    "start": { "x": 0.6, "y": 0.6, "heading_deg": 0 } })",
                                 "spec.json");
  const TrueMap map = ComputeTrueMap(world);
  ASSERT_EQ(map.walls.size(), 6u + 4u + 4u);
  // Room: centre line at the integers, free space 0.05 m inside it.
  EXPECT_NEAR(map.walls[0].a.x, 0.05, kTol);
  EXPECT_NEAR(map.walls[0].a.y, 0.05, kTol);
  EXPECT_FALSE(map.corners[3].concave);
  EXPECT_NEAR(map.corners[3].p.x, 2.95, kTol);  // the L shrunk by h = 0.05
  EXPECT_NEAR(map.corners[3].p.y, 2.95, kTol);
  // Loop 1 (lowest island first): the obstacle; loop 2: the stub's 0.1 m × 1.2 m box.
  ExpectLoop(map, 1, 6,
             {{{3.6, 0.6}, false, true, 0.0},
              {{3.6, 1.0}, false, true, -kHalfPi},
              {{4.2, 1.0}, false, true, kPi},
              {{4.2, 0.6}, false, true, kHalfPi}});
  ExpectLoop(map, 2, 10,
             {{{1.45, 3.0}, false, true, 0.0},
              {{1.45, 4.2}, false, true, -kHalfPi},
              {{1.55, 4.2}, false, true, kPi},
              {{1.55, 3.0}, false, true, kHalfPi}});
}

TEST(TrueMapTest, RotatedClosedWallHasCleanMitredCornersOnBothSides) {
  // A room and, inside it, a closed wall square of side 1 m, both rotated by 30° about the
  // origin: every joint is a mitre, so the inside (free, concave) and the outside of the
  // square (an island: convex) both have exactly four right-angle corners at ±h offsets.
  const double a = DegToRad(30);
  auto rot = [&](double x, double y) {
    return Vec2{std::cos(a) * x - std::sin(a) * y, std::sin(a) * x + std::cos(a) * y};
  };
  World world;
  world.name = "rotated";
  world.walls.push_back({{rot(-3, -3), rot(3, -3), rot(3, 3), rot(-3, 3)}, true, 0.2});
  world.walls.push_back({{rot(0, 0), rot(1, 0), rot(1, 1), rot(0, 1)}, true, 0.2});
  world.start = {rot(-2, -2).x, rot(-2, -2).y, 0.0};
  const TrueMap map = ComputeTrueMap(world);
  ASSERT_EQ(map.walls.size(), 8u);
  int concave = 0, convex = 0;
  for (const TrueCorner& c : map.corners) {
    EXPECT_TRUE(c.right_angle) << c.index;
    (c.concave ? concave : convex)++;
    const std::vector<Vec2> expected =
        map.walls[c.wall_out].loop == 0
            ? std::vector<Vec2>{rot(-2.9, -2.9), rot(2.9, -2.9), rot(2.9, 2.9), rot(-2.9, 2.9)}
            : std::vector<Vec2>{rot(-0.1, -0.1), rot(1.1, -0.1), rot(1.1, 1.1), rot(-0.1, 1.1)};
    double nearest = 1e9;
    for (Vec2 e : expected) nearest = std::min(nearest, Distance(e, c.p));
    EXPECT_LT(nearest, 2e-6) << "corner " << c.index;
  }
  EXPECT_EQ(concave, 4);
  EXPECT_EQ(convex, 4);
}

TEST(TrueMapTest, NearestTrueWallFindsTheWallUnderAHitPoint) {
  const TrueMap map = ComputeTrueMap(Shipped("rectangle"));
  EXPECT_EQ(NearestTrueWall(map, {2.0, 0.01}), 0);      // bottom wall, 1 cm away
  EXPECT_EQ(NearestTrueWall(map, {3.995, 0.01}), 1);    // right wall is 5 mm, bottom 1 cm
  EXPECT_EQ(NearestTrueWall(map, {1.0, 3.0}), 2);       // on the top wall
  EXPECT_EQ(NearestTrueWall(map, {2.0, 0.5}), -1);      // 0.5 m from every wall
  EXPECT_EQ(NearestTrueWall(map, {2.0, 0.5}, 0.6), 0);  // within a wide tolerance
}

TEST(TrueMapTest, TwoRoomsShareOneLoopThroughTheDoorway) {
  const TrueMap map = ComputeTrueMap(Shipped("two_rooms"));
  ASSERT_EQ(map.walls.size(), 12u);
  int loop0 = 0, convex = 0;
  for (const TrueWall& w : map.walls) loop0 += w.loop == 0 ? 1 : 0;
  for (const TrueCorner& c : map.corners) convex += c.concave ? 0 : 1;
  EXPECT_EQ(loop0, 12);
  EXPECT_EQ(convex, 4);  // the two door posts' ends
  // The doorway: between the posts' ends at y = 1.5 and y = 2.4.
  EXPECT_NEAR(map.corners[8].p.y - map.corners[3].p.y, 0.9, kTol);
}

TEST(TrueMapTest, MergesCollinearConsecutiveEdges) {
  // The bottom wall given in three collinear pieces and the left one in two: still four walls.
  World world;
  world.name = "pieces";
  world.walls.push_back({{{-0.05, -0.05},
                          {1.0, -0.05},
                          {2.5, -0.05},
                          {4.05, -0.05},
                          {4.05, 3.05},
                          {-0.05, 3.05},
                          {-0.05, 1.0}},
                         true,
                         0.1});
  world.start = {1.0, 1.0, 0.0};
  const TrueMap map = ComputeTrueMap(world);
  ASSERT_EQ(map.walls.size(), 4u);
  ExpectLoop(map, 0, 0,
             {{{0, 0}, true, true, 0.0},
              {{4, 0}, true, true, kHalfPi},
              {{4, 3}, true, true, kPi},
              {{0, 3}, true, true, -kHalfPi}});
}

TEST(TrueMapTest, RobotBodyMayTouchButNotOverlapAWall) {
  // Rectangle free space x ≥ 0: a start at x = R has clearance exactly R (accepted), at
  // x = R − 1 mm the body overlaps the wall by 1 mm (rejected).
  World world = Shipped("rectangle");
  world.start = {world.robot.radius_m, 1.5, 0.0};
  EXPECT_NO_THROW(ValidateWorldGeometry(world));
  world.start.x = world.robot.radius_m - 0.001;
  EXPECT_THROW(ValidateWorldGeometry(world), WorldError);
}

TEST(TrueMapTest, CircleClutterIsSolidForTheStartButNotPartOfTheMap) {
  World world = Shipped("rectangle");
  ObstacleDef leg;
  leg.circle_center = Vec2{2.0, 1.5};
  leg.circle_radius_m = 0.03;
  world.obstacles.push_back(leg);
  EXPECT_EQ(ComputeTrueMap(world).walls.size(), 4u);
  world.start = {2.0 + 0.03 + 0.1, 1.5, 0.0};  // 0.1 m from the leg, robot radius 0.17 m
  EXPECT_THROW(ValidateWorldGeometry(world), WorldError);
  world.start.x = 2.0 + 0.03 + 0.2;
  EXPECT_NO_THROW(ValidateWorldGeometry(world));
}

// Distance between closed segments [a0, a1] and [b0, b1] that do not cross, with the
// closest points; found by projecting each endpoint onto the other segment.
struct Closest {
  double distance_m;
  Vec2 on_a, on_b;
};
Closest SegmentDistance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  auto project = [](Vec2 p, Vec2 s0, Vec2 s1) {
    const Vec2 d = s1 - s0;
    const double t = std::clamp(Dot(p - s0, d) / Dot(d, d), 0.0, 1.0);
    return s0 + t * d;
  };
  Closest best{1e300, {}, {}};
  auto consider = [&](Vec2 p, Vec2 q) {
    if (Distance(p, q) < best.distance_m) best = {Distance(p, q), p, q};
  };
  consider(a0, project(a0, b0, b1));
  consider(a1, project(a1, b0, b1));
  consider(project(b0, a0, a1), b0);
  consider(project(b1, a0, a1), b1);
  return best;
}

TEST(TrueMapTest, ShippedWorldsLeaveHalfAMetreForAWallFollowingRobot) {
  // A 0.34 m robot following a wall needs room: walls that face each other across free space
  // (each one's free side towards the other) are ≥ 0.5 m apart, and so are clutter circles
  // from walls and from each other.
  constexpr double kMinGap_m = 0.5;
  for (const char* name : {"rectangle", "l_room", "furniture_room", "two_rooms", "wet_patch"}) {
    SCOPED_TRACE(name);
    const World world = Shipped(name);
    const TrueMap map = ComputeTrueMap(world);
    for (const TrueWall& wi : map.walls) {
      for (const TrueWall& wj : map.walls) {
        if (wj.index <= wi.index) continue;
        const bool adjacent = wi.b == wj.a || wj.b == wi.a;
        if (adjacent) continue;
        const Closest c = SegmentDistance(wi.a, wi.b, wj.a, wj.b);
        const Vec2 ni{-std::sin(wi.phi_rad), std::cos(wi.phi_rad)};
        const Vec2 nj{-std::sin(wj.phi_rad), std::cos(wj.phi_rad)};
        const bool facing = Dot(ni, c.on_b - c.on_a) > 1e-9 && Dot(nj, c.on_a - c.on_b) > 1e-9;
        if (facing) {
          EXPECT_GE(c.distance_m, kMinGap_m) << "walls " << wi.index << " and " << wj.index;
        }
      }
    }
    std::vector<const ObstacleDef*> circles;
    for (const ObstacleDef& o : world.obstacles) {
      if (o.is_circle()) circles.push_back(&o);
    }
    for (std::size_t i = 0; i < circles.size(); ++i) {
      const Vec2 ci = *circles[i]->circle_center;
      for (const TrueWall& w : map.walls) {
        EXPECT_GE(SegmentDistance(ci, ci, w.a, w.b).distance_m - circles[i]->circle_radius_m,
                  kMinGap_m);
      }
      for (std::size_t j = i + 1; j < circles.size(); ++j) {
        EXPECT_GE(Distance(ci, *circles[j]->circle_center) - circles[i]->circle_radius_m -
                      circles[j]->circle_radius_m,
                  kMinGap_m);
      }
    }
  }
}

TEST(TrueMapTest, CornerSegmentsRunAlongTheIncidentWalls) {
  // SPEC §5.2: segment A leaves c along u(φ_c), segment B along u(φ_c + π/2). Concave: A is
  // the outgoing wall, B the incoming one walked backwards; convex: A is the incoming wall
  // walked backwards, B the outgoing one.
  for (const char* name : {"rectangle", "l_room", "furniture_room", "two_rooms", "wet_patch"}) {
    SCOPED_TRACE(name);
    const TrueMap map = ComputeTrueMap(Shipped(name));
    for (const TrueCorner& c : map.corners) {
      if (!c.right_angle) continue;
      const TrueWall& in = map.walls[c.wall_in];
      const TrueWall& out = map.walls[c.wall_out];
      const Vec2 far_a = c.concave ? out.b : in.a;
      const Vec2 far_b = c.concave ? in.a : out.b;
      const Vec2 ua = UnitVector(c.phi_c_rad), ub = UnitVector(c.phi_c_rad + kHalfPi);
      EXPECT_NEAR(Cross(ua, far_a - c.p), 0.0, 1e-6) << "corner " << c.index;
      EXPECT_GT(Dot(ua, far_a - c.p), 0.0) << "corner " << c.index;
      EXPECT_NEAR(Cross(ub, far_b - c.p), 0.0, 1e-6) << "corner " << c.index;
      EXPECT_GT(Dot(ub, far_b - c.p), 0.0) << "corner " << c.index;
    }
  }
}

}  // namespace
}  // namespace irslam::worlds
