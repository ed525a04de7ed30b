// Tests render/world_preview.h: the preview of a world file shows its geometry, true map
// and start pose where they are.
#include "render/world_preview.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "render/palette.h"
#include "render/renderer.h"
#include "worlds/world_loader.h"

namespace irslam::render {
namespace {

// A 4 m × 3 m room (centre lines, 0.1 m walls ⇒ free inside (0.05, 0.05)–(3.95, 2.95)) with
// a 0.6 m × 0.4 m box and a wet patch.
constexpr const char* kRoom = R"({
  "name": "preview-room",
  "walls": [ { "points": [[0, 0], [4, 0], [4, 3], [0, 3]], "closed": true } ],
  "obstacles": [ { "polygon": [[2.5, 1.0], [3.1, 1.0], [3.1, 1.4], [2.5, 1.4]] } ],
  "floor": { "friction": 0.8,
             "patches": [ { "name": "wet", "polygon": [[0.5, 2.0], [1.5, 2.0], [1.5, 2.6], [0.5, 2.6]], "friction": 0.1 } ] },
  "start": { "x": 1.0, "y": 1.0, "heading_deg": 90 }
})";

bool Near(Rgb c, Rgba e, int tol) {
  return std::abs(c.r - e.r) <= tol && std::abs(c.g - e.g) <= tol && std::abs(c.b - e.b) <= tol;
}

TEST(WorldPreviewTest, HoldsTheTrueMapWithCornerTypesAndTheStart) {
  const Scene s = MakeWorldPreview(worlds::ParseWorld(kRoom, "preview-room.json"));
  // Room ring (4 walls) + box (4 walls); room corners concave, box corners convex.
  EXPECT_EQ(s.true_walls.size(), 8u);
  ASSERT_EQ(s.true_corners.size(), 8u);
  int concave = 0;
  for (const TrueCornerMark& c : s.true_corners) {
    concave += c.concave;
    EXPECT_TRUE(c.right_angle);
  }
  EXPECT_EQ(concave, 4);
  ASSERT_TRUE(s.start_pose.has_value());
  EXPECT_NEAR(s.start_pose->theta_rad, kPi / 2, 1e-12);
  EXPECT_TRUE(s.grid);
  EXPECT_EQ(s.overlay.title, "preview-room");
  ASSERT_EQ(s.patches.size(), 1u);
  EXPECT_DOUBLE_EQ(s.patches[0].friction, 0.1);
}

TEST(WorldPreviewTest, RenderShowsWallsWhereTheyAreAndFreeSpaceLeftOfEveryTrueWall) {
  const Scene s = MakeWorldPreview(worlds::ParseWorld(kRoom, "preview-room.json"));
  Renderer renderer;
  const Image img = renderer.Render(s);
  const Camera cam = renderer.LayoutFor(s).camera;
  auto pixel = [&](Vec2 w) {
    const Vec2 q = cam.PixelFromWorld(w);
    return img.at(static_cast<int>(q.x), static_cast<int>(q.y));
  };
  // Inside the 0.1 m thick walls (≈ 0.1 · scale px) and inside the box: solid.
  for (Vec2 w : {Vec2{2.0, 0.0}, Vec2{4.0, 1.5}, Vec2{2.0, 3.0}, Vec2{0.0, 1.5}, Vec2{2.8, 1.2}}) {
    EXPECT_TRUE(Near(pixel(w), palette::kSolid, 2)) << w.x << ", " << w.y;
  }
  // 0.12 m to the left of each true wall's midpoint (where its ticks point) is floor, not solid.
  for (const TrueWallMark& wall : s.true_walls) {
    const Vec2 mid = (wall.a + wall.b) * 0.5;
    const Vec2 left = Perp((wall.b - wall.a) / Distance(wall.a, wall.b));
    const Rgb c = pixel(mid + left * 0.12);
    EXPECT_FALSE(Near(c, palette::kSolid, 30)) << "solid left of wall at " << mid.x << ", " << mid.y;
    const Rgb d = pixel(mid - left * 0.04);
    EXPECT_TRUE(Near(d, palette::kSolid, 2)) << "no solid right of wall at " << mid.x << ", " << mid.y;
  }
}

}  // namespace
}  // namespace irslam::render
