// Specifies worlds/authoring/world_lint.h on small constructed worlds whose defects are known
// by hand.
#include "worlds/authoring/world_lint.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "worlds/true_map.h"

namespace irslam::worlds {
namespace {

// Two rooms 3 × 3 m side by side (outline 0…6 × 0…3, centre lines, 0.10 m walls), the
// partition at x = 3 with an opening from y = door_lo to door_hi; the start in the left room.
World TwoRooms(double door_lo, double door_hi) {
  World w;
  w.name = "two-rooms";
  WallDef outline;
  outline.points = {{0, 0}, {6, 0}, {6, 3}, {0, 3}};
  outline.closed = true;
  w.walls.push_back(outline);
  if (door_hi > door_lo) {
    w.walls.push_back(WallDef{{{3, 0}, {3, door_lo}}});
    w.walls.push_back(WallDef{{{3, door_hi}, {3, 3}}});
  } else {
    w.walls.push_back(WallDef{{{3, 0}, {3, 3}}});
  }
  w.start = {1.5, 1.5, 0.0};
  return w;
}

std::vector<LintWarning> Lint(const World& w) { return LintWorld(w, ComputeTrueMap(w)); }

int Count(const std::vector<LintWarning>& ws, LintKind kind) {
  return static_cast<int>(
      std::count_if(ws.begin(), ws.end(), [&](const LintWarning& x) { return x.kind == kind; }));
}

std::string All(const std::vector<LintWarning>& ws) {
  std::string out;
  for (const LintWarning& w : ws) out += w.message + "\n";
  return out;
}

TEST(WorldLintTest, CleanRoomsWithWideDoorHaveNoWarnings) {
  const auto ws = Lint(TwoRooms(1.1, 1.9));  // 0.8 m doorway
  EXPECT_TRUE(ws.empty()) << All(ws);
}

TEST(WorldLintTest, ReportsDoorwayNarrowerThanTheRobot) {
  // Opening 1.3…1.55: the wall boxes end flat at the centre-line ends, so the gap is 0.25 m,
  // less than the 0.34 m robot diameter, in the middle of the opening.
  const auto ws = Lint(TwoRooms(1.3, 1.55));
  ASSERT_EQ(Count(ws, LintKind::kNarrowGap), 1) << All(ws);
  const LintWarning& gap = ws.front();
  EXPECT_EQ(gap.kind, LintKind::kNarrowGap);
  EXPECT_NEAR(gap.value, 0.25, 1e-6);
  EXPECT_NEAR(gap.location.x, 3.0, 0.051);  // anywhere across the 0.10 m wall
  EXPECT_NEAR(gap.location.y, 1.425, 1e-6);
  EXPECT_NE(gap.message.find("0.250 m wide"), std::string::npos) << gap.message;
}

TEST(WorldLintTest, ReportsRoomBehindNarrowDoorAsUnreachable) {
  const auto ws = Lint(TwoRooms(1.3, 1.55));
  ASSERT_EQ(Count(ws, LintKind::kUnreachableRegion), 1) << All(ws);
  const auto it = std::find_if(ws.begin(), ws.end(), [](const LintWarning& w) {
    return w.kind == LintKind::kUnreachableRegion;
  });
  // The right room's free face is x 3.05…5.95, y 0.05…2.95; its centre may roam
  // x 3.22…5.78, y 0.22…2.78: area 2.56² ≈ 6.55 m² (the corners are square after erosion).
  EXPECT_GT(it->location.x, 3.05 + 0.17 - 1e-6);
  EXPECT_LT(it->location.x, 5.95 - 0.17 + 1e-6);
  EXPECT_NEAR(it->value, (2.9 - 0.34 + 0.004) * (2.9 - 0.34 + 0.004), 0.02);
}

TEST(WorldLintTest, ReportsRoomWithoutDoorAsUnreachable) {
  const auto ws = Lint(TwoRooms(0.0, 0.0));
  ASSERT_EQ(Count(ws, LintKind::kUnreachableRegion), 1) << All(ws);
  EXPECT_EQ(Count(ws, LintKind::kNarrowGap), 0) << All(ws);
  EXPECT_GT(ws.front().location.x, 3.05);
  EXPECT_NE(ws.front().message.find("enclosed"), std::string::npos) << ws.front().message;
}

TEST(WorldLintTest, ReportsWallStubShorterThanTheSensorsResolve) {
  // A stub from the bottom wall's centre line up to y = 0.08: it sticks 0.03 m out of the
  // wall's inner face (y = 0.05), so its two sides are 0.03 m true walls.
  World w = TwoRooms(1.1, 1.9);
  w.walls.push_back(WallDef{{{1.5, 0.0}, {1.5, 0.08}}});
  const auto ws = Lint(w);
  ASSERT_EQ(Count(ws, LintKind::kShortWall), 2) << All(ws);
  for (const LintWarning& x : ws) {
    if (x.kind != LintKind::kShortWall) continue;
    EXPECT_NEAR(x.value, 0.03, 1e-6);
    EXPECT_NEAR(std::abs(x.location.x - 1.5), 0.05, 1e-6);
    EXPECT_NEAR(x.location.y, 0.065, 1e-6);
  }
  EXPECT_EQ(Count(ws, LintKind::kNarrowGap), 0) << All(ws);
}

TEST(WorldLintTest, ReportsTableLegTooCloseToWall) {
  // Leg radius 0.03 at x = 0.25: free gap to the left wall's face (x = 0.05) is 0.17 m.
  World w = TwoRooms(1.1, 1.9);
  ObstacleDef leg;
  leg.circle_center = Vec2{0.25, 1.5};
  leg.circle_radius_m = 0.03;
  w.obstacles.push_back(leg);
  w.start = {1.5, 1.5, 0.0};
  const auto ws = Lint(w);
  ASSERT_EQ(Count(ws, LintKind::kNarrowGap), 1) << All(ws);
  // The solid draws the circle as a polygon; a 32-gon is within 0.03·(1 − cos(π/32)) =
  // 0.15 mm of the circle, so the gap is 0.17 m to that.
  EXPECT_NEAR(ws.front().value, 0.25 - 0.05 - 0.03, 0.03 * (1.0 - std::cos(3.14159265358979 / 32)) + 1e-9);
  EXPECT_NEAR(ws.front().location.y, 1.5, 0.01);
}

TEST(WorldLintTest, KindNamesAreReadable) {
  EXPECT_EQ(LintKindName(LintKind::kNarrowGap), "narrow gap");
  EXPECT_EQ(LintKindName(LintKind::kUnreachableRegion), "unreachable region");
  EXPECT_EQ(LintKindName(LintKind::kShortWall), "short wall");
}

}  // namespace
}  // namespace irslam::worlds
