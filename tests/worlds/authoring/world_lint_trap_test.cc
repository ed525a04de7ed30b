// Specifies the clutter warnings of worlds/world_lint.h: legs the robot cannot pass, and legs
// that pen it against a wall (issue 11), on rooms whose gaps are known by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "worlds/true_map.h"
#include "worlds/authoring/world_lint.h"
#include "worlds/world_loader.h"

namespace irslam::worlds {
namespace {

// A 5 m × 4 m room; legs (r = 2.5 cm) whose centres stand `from_wall_m` from the top wall
// (y = 4), at x = 2.0 and 3.2.
World RoomWithLegs(double from_wall_m, double leg_spacing_m = 1.2) {
  World w;
  w.name = "legs";
  WallDef outline;
  outline.points = {{-0.05, -0.05}, {5.05, -0.05}, {5.05, 4.05}, {-0.05, 4.05}};
  outline.closed = true;
  w.walls.push_back(outline);
  for (double x : {2.0, 2.0 + leg_spacing_m}) {
    ObstacleDef leg;
    leg.circle_center = Vec2{x, 4.0 - from_wall_m};
    leg.circle_radius_m = 0.025;
    w.obstacles.push_back(leg);
  }
  w.start = {1.0, 0.5, 0.0};
  return w;
}

std::vector<LintWarning> Of(const World& w, LintKind kind) {
  std::vector<LintWarning> out;
  for (const LintWarning& x : LintWorld(w, ComputeTrueMap(w))) {
    if (x.kind == kind) out.push_back(x);
  }
  return out;
}

TEST(WorldLintTrapTest, LegsTooCloseToAWallToPassAreAClutterGap) {
  // Gap = 0.20 − 0.025 = 0.175 m < 0.34 m.
  const auto gaps = Of(RoomWithLegs(0.20), LintKind::kClutterGap);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_NEAR(gaps[0].value, 0.175, 1e-9);
  EXPECT_NE(gaps[0].message.find("0.175 m to the wall"), std::string::npos) << gaps[0].message;
  EXPECT_TRUE(Of(RoomWithLegs(0.20), LintKind::kClutterTrap).empty());
}

TEST(WorldLintTrapTest, LegsTheBodyPassesOnlyTightlyAreATrap) {
  // Gaps 0.375, 0.475 and 0.575 m: ≥ 0.34 m diameter, < 0.34 + 0.3 m. 0.6 m from the wall
  // is the table, which the follower circled for most of a run.
  for (double d : {0.40, 0.50, 0.60}) {
    const auto traps = Of(RoomWithLegs(d), LintKind::kClutterTrap);
    ASSERT_EQ(traps.size(), 2u) << d;
    EXPECT_NEAR(traps[0].value, d - 0.025, 1e-9);
    EXPECT_NE(traps[0].message.find("to spare"), std::string::npos) << traps[0].message;
  }
}

TEST(WorldLintTrapTest, LegsWithRoomToSpareAreClean) {
  // Gaps 0.675 and 0.975 m: more than 0.34 + 0.3 m (1.0 m is the table moved away,
  // which gave 0 bumps and every wall seen).
  for (double d : {0.7, 1.0}) {
    EXPECT_TRUE(Of(RoomWithLegs(d), LintKind::kClutterTrap).empty()) << d;
    EXPECT_TRUE(Of(RoomWithLegs(d), LintKind::kClutterGap).empty()) << d;
  }
  // The margin is an option: 0.15 m lets the 0.6 m legs pass (gap 0.575 m ≥ 0.49 m).
  LintOptions tight;
  tight.trap_margin_m = 0.15;
  const World w = RoomWithLegs(0.6);
  const auto ws = LintWorld(w, ComputeTrueMap(w), tight);
  EXPECT_EQ(std::count_if(ws.begin(), ws.end(), [](const LintWarning& x) { return x.kind == LintKind::kClutterTrap; }), 0);
}

TEST(WorldLintTrapTest, LegsCloserThanTheBodyToEachOtherAreAClutterGap) {
  // Centres 0.30 m apart: 0.25 m between the surfaces.
  const auto gaps = Of(RoomWithLegs(1.5, 0.30), LintKind::kClutterGap);
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(gaps[0].value, 0.25, 1e-9);
  EXPECT_NEAR(gaps[0].location.x, 2.15, 1e-9);
}

TEST(WorldLintTrapTest, ShippedWorldsHaveNoClutterWarnings) {
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(IRSLAM_SOURCE_DIR) + "/worlds")) {
    if (e.path().extension() != ".json") continue;
    const World w = LoadWorld(e.path().string());
    EXPECT_TRUE(Of(w, LintKind::kClutterGap).empty()) << e.path();
    EXPECT_TRUE(Of(w, LintKind::kClutterTrap).empty()) << e.path();
  }
}

}  // namespace
}  // namespace irslam::worlds
