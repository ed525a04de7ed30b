// Specifies worlds/authoring/world_generator.h: generated apartments are valid, connected,
// lint-clean and reproducible.
#include "worlds/authoring/world_generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "worlds/true_map.h"
#include "worlds/authoring/world_lint.h"
#include "worlds/world_loader.h"

namespace irslam::worlds {
namespace {

std::string Messages(const std::vector<LintWarning>& ws) {
  std::string out;
  for (const LintWarning& w : ws) out += w.message + "\n";
  return out;
}

// Generated rooms are split from one rectangle: every wall is axis-aligned.
bool AxisAligned(const World& world) {
  for (const WallDef& w : world.walls) {
    const std::size_t n = w.points.size();
    for (std::size_t i = 0; i + 1 < n + (w.closed ? 1 : 0); ++i) {
      const Vec2 a = w.points[i], b = w.points[(i + 1) % n];
      if (a.x != b.x && a.y != b.y) return false;
    }
  }
  return true;
}

TEST(WorldGeneratorTest, HundredSeedsValidateAndAreLintClean) {
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const int rooms = 1 + static_cast<int>(seed % 8);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", rooms " + std::to_string(rooms));
    const World world = GenerateApartment(rooms, seed);
    World again;
    ASSERT_NO_THROW(again = ParseWorld(WorldToJson(world), world.name));
    TrueMap map;
    ASSERT_NO_THROW(map = ComputeTrueMap(again));
    EXPECT_TRUE(AxisAligned(again));
    // Connected rooms (one doorway tree), furniture with ≥ 0.5 m around it: no narrow gap,
    // no unreachable region, no short wall.
    const std::vector<LintWarning> warnings = LintWorld(again, map);
    EXPECT_TRUE(warnings.empty()) << Messages(warnings);
  }
}

TEST(WorldGeneratorTest, StartsBesideAWallWithTheWallOnTheRight) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const World world = GenerateApartment(4, seed);
    const TrueMap map = ComputeTrueMap(world);
    // Nearest true wall: 0.17 m body + 0.25 m follow distance from the wall face (±1 cm grid).
    double nearest = 1e9;
    Vec2 foot;
    const Vec2 s = world.start.translation();
    for (const TrueWall& w : map.walls) {
      const Vec2 d = w.b - w.a;
      const double t = std::clamp(Dot(s - w.a, d) / Dot(d, d), 0.0, 1.0);
      if (Distance(s, w.a + t * d) < nearest) {
        nearest = Distance(s, w.a + t * d);
        foot = w.a + t * d;
      }
    }
    EXPECT_NEAR(nearest, 0.42, 0.011) << "seed " << seed;
    // The wall lies on the robot's right: at heading θ, the direction θ − 90°.
    const Vec2 right = UnitVector(world.start.theta_rad - 1.5707963267948966);
    EXPECT_GT(Dot(foot - s, right), 0.41) << "seed " << seed;
  }
}

TEST(WorldGeneratorTest, SameSeedGivesIdenticalWorld) {
  EXPECT_EQ(WorldToJson(GenerateApartment(5, 42)), WorldToJson(GenerateApartment(5, 42)));
  EXPECT_NE(WorldToJson(GenerateApartment(5, 42)), WorldToJson(GenerateApartment(5, 43)));
}

TEST(WorldGeneratorTest, RoomsAreJoinedByATreeOfDoorways) {
  // N rooms by recursive splitting = N − 1 split walls; a spanning tree cuts N − 1 doorways,
  // each adding one wall piece: 1 outline + (N − 1) splits + (N − 1) doorways.
  for (int rooms : {1, 2, 4, 7, 12}) {
    const World world = GenerateApartment(rooms, 7);
    EXPECT_EQ(static_cast<int>(world.walls.size()), 1 + 2 * (rooms - 1)) << rooms;
    EXPECT_TRUE(world.walls[0].closed);
  }
}

TEST(WorldGeneratorTest, DoorwaysAreAtLeastSeventyCentimetres) {
  // Each split wall's pieces leave openings between consecutive collinear pieces.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const World world = GenerateApartment(6, seed);
    for (std::size_t i = 1; i < world.walls.size(); ++i) {
      for (std::size_t j = i + 1; j < world.walls.size(); ++j) {
        const Vec2 a0 = world.walls[i].points[0], a1 = world.walls[i].points[1];
        const Vec2 b0 = world.walls[j].points[0], b1 = world.walls[j].points[1];
        const bool vertical = a0.x == a1.x && b0.x == b1.x && a0.x == b0.x;
        const bool horizontal = a0.y == a1.y && b0.y == b1.y && a0.y == b0.y;
        if (!vertical && !horizontal) continue;
        auto lo = [&](Vec2 p, Vec2 q) { return vertical ? std::min(p.y, q.y) : std::min(p.x, q.x); };
        auto hi = [&](Vec2 p, Vec2 q) { return vertical ? std::max(p.y, q.y) : std::max(p.x, q.x); };
        const double gap = std::max(lo(b0, b1) - hi(a0, a1), lo(a0, a1) - hi(b0, b1));
        if (gap > 0.0) {
          EXPECT_GE(gap, 0.7) << "seed " << seed;
        }
      }
    }
  }
}

TEST(WorldGeneratorTest, RejectsRoomCountOutOfRange) {
  EXPECT_THROW(GenerateApartment(0, 1), WorldError);
  EXPECT_THROW(GenerateApartment(65, 1), WorldError);
}

TEST(WorldGeneratorTest, RejectsDoorsNarrowerThanSeventyCentimetres) {
  ApartmentOptions options;
  options.door_width_min_m = 0.5;
  EXPECT_THROW(GenerateApartment(3, 1, options), WorldError);
}

}  // namespace
}  // namespace irslam::worlds
