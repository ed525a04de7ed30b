// Specifies worlds/reachable_floor.h against floor areas computed by hand.
#include "worlds/reachable_floor.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/angle.h"
#include "core/random.h"
#include "worlds/polygon.h"
#include "worlds/authoring/world_generator.h"

namespace irslam::worlds {
namespace {

// A closed room with free space (0, 0)–(w, h): centre lines 0.05 m outside, 0.1 m thick.
World Room(double w, double h) {
  World world;
  world.name = "room";
  WallDef outline;
  outline.points = {{-0.05, -0.05}, {w + 0.05, -0.05}, {w + 0.05, h + 0.05}, {-0.05, h + 0.05}};
  outline.closed = true;
  world.walls.push_back(outline);
  world.start = {1.0, 1.0, 0.0};
  return world;
}

TEST(ReachableFloorTest, RectangleLosesOnlyTheCornersTheRoundBodyCannotReach) {
  const World world = Room(4.0, 3.0);
  const double r = world.robot.radius_m;
  const ReachableFloor floor = ComputeReachableFloor(world);
  EXPECT_NEAR(floor.free_area_m2, 12.0, 1e-9);
  // Centre: the rectangle shrunk by r on every side.
  EXPECT_NEAR(floor.centre_area_m2, (4.0 - 2 * r) * (3.0 - 2 * r), 1e-6);
}

TEST(ReachableFloorTest, RoomBehindADoorNarrowerThanTheBodyIsNotReachable) {
  World world = Room(6.0, 3.0);
  // Partition at x = 3 (solid 2.95…3.05) with a 0.30 m opening, y 1.35…1.65.
  world.walls.push_back(WallDef{{{3.0, -0.05}, {3.0, 1.35}}});
  world.walls.push_back(WallDef{{{3.0, 1.65}, {3.0, 3.05}}});
  const double r = world.robot.radius_m;
  const ReachableFloor floor = ComputeReachableFloor(world);
  // The start's room only: the centre keeps r from its walls and reaches 0.09 m into the
  // opening at most (√(r² − 0.15²) short of the jambs' corners): 2.61 m × 2.66 m + a sliver.
  EXPECT_NEAR(floor.centre_area_m2, (2.95 - 2 * r) * (3.0 - 2 * r), 0.02);
  ASSERT_EQ(floor.centre.size(), 1u);
  EXPECT_GT(floor.free_area_m2, 2.95 * 3.0 * 2.0 - 0.1);  // free space holds both rooms
}

TEST(ReachableFloorTest, ALegTakesItsOwnFootprintOnly) {
  World world = Room(4.0, 3.0);
  ObstacleDef leg;
  leg.circle_center = Vec2{2.0, 1.5};
  leg.circle_radius_m = 0.025;
  world.obstacles.push_back(leg);
  const double r = world.robot.radius_m;
  const ReachableFloor floor = ComputeReachableFloor(world);
  // The centre keeps r from the leg: a hole of radius r + 2.5 cm (the leg is a 32-gon, its
  // corners on the circle, so its buffered outline lies a little inside that circle).
  const double hole = kPi * (r + 0.025) * (r + 0.025);
  EXPECT_NEAR(floor.centre_area_m2, (4.0 - 2 * r) * (3.0 - 2 * r) - hole, 0.003);
  ASSERT_EQ(floor.centre.size(), 1u);
  EXPECT_EQ(floor.centre.front().holes.size(), 1u);
}

}  // namespace
}  // namespace irslam::worlds

namespace irslam::worlds {
namespace {

bool InRing(const Ring& ring, Vec2 p) {
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2 a = ring[i], b = ring[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

TEST(ReachableFloorTest, CentreRegionIsWhereTheBodyClearsEverySolidInGeneratedFlats) {
  // Independent answer: a point is a place for the centre when it is in no solid piece and
  // at least R from every solid outline. Generated flats are lint-clean (every room
  // reachable), so that set is the whole centre region. 1000 seeded points per flat; points
  // within 2 mm of clearance R are left out (the buffer's round joins are chords).
  RandomStream random(7, "reachable floor test");
  for (std::uint64_t seed : {1, 2, 3, 6, 7, 38, 45}) {
    const World world = GenerateApartment(1 + static_cast<int>((seed - 1) % 8), seed);
    const double r = world.robot.radius_m;
    const std::vector<SolidPolygon> solid = ComputeSolid(world);
    const ReachableFloor floor = ComputeReachableFloor(world);
    Vec2 lo{1e9, 1e9}, hi{-1e9, -1e9};
    for (const SolidPolygon& s : solid) {
      for (Vec2 v : s.outer) {
        lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
        hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
      }
    }
    int checked = 0, disagree = 0;
    for (int k = 0; k < 1000; ++k) {
      const Vec2 p{random.Uniform(lo.x, hi.x), random.Uniform(lo.y, hi.y)};
      bool in_solid = false;
      double clearance = 1e9;
      for (const SolidPolygon& s : solid) {
        bool inside = InRing(s.outer, p);
        for (const Ring& h : s.holes) inside = inside && !InRing(h, p);
        in_solid = in_solid || inside;
        auto ring_clearance = [&](const Ring& ring) {
          for (std::size_t i = 0; i < ring.size(); ++i) {
            clearance = std::min(clearance, DistanceToSegment(p, ring[i], ring[(i + 1) % ring.size()]));
          }
        };
        ring_clearance(s.outer);
        for (const Ring& h : s.holes) ring_clearance(h);
      }
      // Outside the outer walls is not solid either: keep to the flat's inside.
      const bool inside_flat = std::any_of(solid.begin(), solid.end(), [&](const SolidPolygon& s) {
        return std::any_of(s.holes.begin(), s.holes.end(), [&](const Ring& h) { return InRing(h, p); });
      });
      if (!inside_flat || std::abs(clearance - r) < 0.002) continue;
      const bool expected = !in_solid && clearance >= r;
      bool in_centre = false;
      for (const FloorPolygon& c : floor.centre) {
        bool inside = InRing(c.outer, p);
        for (const Ring& h : c.holes) inside = inside && !InRing(h, p);
        in_centre = in_centre || inside;
      }
      ++checked;
      disagree += expected != in_centre;
    }
    EXPECT_GT(checked, 500) << "seed " << seed;
    EXPECT_EQ(disagree, 0) << "seed " << seed;
  }
}

}  // namespace
}  // namespace irslam::worlds
