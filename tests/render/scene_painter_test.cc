// Tests render/scene_painter.h: the coverage layer's rectangles (what the renderer's dirty-tile
// bookkeeping sees of the swept floor).
//
// The expected tint of every point comes from the cell grid itself (origin, cell size, the
// camera's documented px_per_m), not from the painter's runs.
#include "render/scene_painter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <tuple>
#include <vector>

#include "render/draw_list.h"
#include "render/layout.h"
#include "render/palette.h"

namespace irslam::render {
namespace {

// A 4 m × 3 m floor at 2 cm with a seeded pattern of not-floor, unswept and swept cells in
// patches (runs of equal cells, as a real run leaves them). No panel: the map fills the picture.
Scene CoverageScene(std::uint32_t seed) {
  Scene s;
  s.legend = false;
  s.scale_bar = false;
  s.bounds_min = {0.0, 0.0};
  s.bounds_max = {4.0, 3.0};
  CoverageLayer c;
  c.origin = {0.0, 0.0};
  c.cell_m = 0.02;
  c.nx = 200;
  c.ny = 150;
  c.cells.assign(static_cast<std::size_t>(c.nx) * c.ny, CoverageLayer::kUnswept);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> x(0, c.nx - 1), y(0, c.ny - 1), size(1, 25), value(0, 2);
  for (int patch = 0; patch < 300; ++patch) {
    const int i0 = x(rng), j0 = y(rng), w = size(rng), h = size(rng);
    const auto v = static_cast<std::uint8_t>(value(rng));
    for (int j = j0; j < std::min(c.ny, j0 + h); ++j) {
      for (int i = i0; i < std::min(c.nx, i0 + w); ++i) c.cells[static_cast<std::size_t>(j) * c.nx + i] = v;
    }
  }
  s.coverage = c;
  return s;
}

struct PixelRect {
  float x0, y0, x1, y1;
  Rgba color;
  bool operator==(const PixelRect& o) const {
    return std::tie(x0, y0, x1, y1) == std::tie(o.x0, o.y0, o.x1, o.y1) &&
           std::memcmp(&color, &o.color, sizeof(Rgba)) == 0;
  }
};

// The foreground's rectangles (two triangles a-b-c, a-c-d each, as DrawList::Rect emits them).
std::vector<PixelRect> ForegroundRects(const Scene& scene) {
  DrawList background, foreground;
  PaintScene(scene, ComputeLayout(scene, 1280, 720), &background, &foreground);
  const std::vector<Vertex>& v = foreground.vertices();
  EXPECT_EQ(v.size() % 6, 0u);
  std::vector<PixelRect> out;
  for (std::size_t i = 0; i + 6 <= v.size(); i += 6) {
    out.push_back({std::min(v[i].x, v[i + 2].x), std::min(v[i].y, v[i + 2].y),
                   std::max(v[i].x, v[i + 2].x), std::max(v[i].y, v[i + 2].y), v[i].color});
  }
  return out;
}

// 1280×720, 4 m × 3 m: the camera fits the bounds into the picture less a 20 px margin:
// px_per_m = min(1240 / 4, 680 / 3), world centre (2, 1.5) at pixel (640, 360), y up.
constexpr double kScale = 680.0 / 3.0;
Vec2 Project(Vec2 p) { return {640.0 + kScale * (p.x - 2.0), 360.0 - kScale * (p.y - 1.5)}; }

TEST(ScenePainterCoverageTest, RectanglesLieInOneDirtyTileAndTintEveryFloorPointOnce) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Scene scene = CoverageScene(seed);
    const CoverageLayer& c = *scene.coverage;
    const std::vector<PixelRect> rects = ForegroundRects(scene);
    ASSERT_FALSE(rects.empty());
    for (const PixelRect& r : rects) {
      ASSERT_LT(r.x0, r.x1);
      ASSERT_LT(r.y0, r.y1);
      EXPECT_EQ(std::floor(r.x0 / kDirtyTilePx), std::ceil(r.x1 / kDirtyTilePx) - 1) << "seed " << seed;
      EXPECT_EQ(std::floor(r.y0 / kDirtyTilePx), std::ceil(r.y1 / kDirtyTilePx) - 1) << "seed " << seed;
    }
    // Points off every cell edge and tile edge (quarter cells): exactly one rectangle of the
    // cell's tint covers a floor point, none a not-floor point.
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 20000; ++k) {
      const int i = static_cast<int>(u(rng) * c.nx), j = static_cast<int>(u(rng) * c.ny);
      const Vec2 world = c.origin + Vec2{(i + 0.25 + 0.5 * u(rng)) * c.cell_m, (j + 0.25 + 0.5 * u(rng)) * c.cell_m};
      const Vec2 p = Project(world);
      if (std::abs(p.x / kDirtyTilePx - std::round(p.x / kDirtyTilePx)) < 1e-3 ||
          std::abs(p.y / kDirtyTilePx - std::round(p.y / kDirtyTilePx)) < 1e-3) {
        continue;
      }
      const std::uint8_t cell = c.cells[static_cast<std::size_t>(j) * c.nx + i];
      int covering = 0;
      bool right_tint = true;
      for (const PixelRect& r : rects) {
        if (p.x < r.x0 || p.x >= r.x1 || p.y < r.y0 || p.y >= r.y1) continue;
        ++covering;
        const Rgba want = cell == CoverageLayer::kSwept ? palette::kSweptFloor : palette::kMissedFloor;
        right_tint = right_tint && std::memcmp(&r.color, &want, sizeof(Rgba)) == 0;
      }
      ASSERT_EQ(covering, cell == CoverageLayer::kNotFloor ? 0 : 1)
          << "seed " << seed << ", cell (" << i << ", " << j << ")";
      ASSERT_TRUE(right_tint) << "seed " << seed << ", cell (" << i << ", " << j << ")";
    }
  }
}

TEST(ScenePainterCoverageTest, ASweptCellChangesOnlyTheRectanglesOfTheTilesUnderIt) {
  for (std::uint32_t seed : {4u, 5u, 6u}) {
    Scene scene = CoverageScene(seed);
    const std::vector<PixelRect> before = ForegroundRects(scene);
    CoverageLayer& c = *scene.coverage;
    // Sweep one unswept cell in the middle of the floor.
    int i = c.nx / 2, j = c.ny / 2;
    while (c.cells[static_cast<std::size_t>(j) * c.nx + i] != CoverageLayer::kUnswept) ++i;
    c.cells[static_cast<std::size_t>(j) * c.nx + i] = CoverageLayer::kSwept;
    const std::vector<PixelRect> after = ForegroundRects(scene);
    ASSERT_NE(before, after);
    // The tiles the cell's pixel square meets.
    const Vec2 lo = Project(c.origin + Vec2{i * c.cell_m, (j + 1) * c.cell_m});
    const Vec2 hi = Project(c.origin + Vec2{(i + 1) * c.cell_m, j * c.cell_m});
    auto in_cell_tiles = [&](const PixelRect& r) {
      const double tx = std::floor(r.x0 / kDirtyTilePx), ty = std::floor(r.y0 / kDirtyTilePx);
      return tx >= std::floor(lo.x / kDirtyTilePx) && tx <= std::floor(hi.x / kDirtyTilePx) &&
             ty >= std::floor(lo.y / kDirtyTilePx) && ty <= std::floor(hi.y / kDirtyTilePx);
    };
    std::vector<PixelRect> outside_before, outside_after;
    for (const PixelRect& r : before) {
      if (!in_cell_tiles(r)) outside_before.push_back(r);
    }
    for (const PixelRect& r : after) {
      if (!in_cell_tiles(r)) outside_after.push_back(r);
    }
    EXPECT_EQ(outside_before.size(), outside_after.size()) << "seed " << seed;
    EXPECT_TRUE(outside_before == outside_after) << "seed " << seed;
    EXPECT_LT(outside_before.size(), before.size()) << "seed " << seed;  // the cell's tiles had some
  }
}

}  // namespace
}  // namespace irslam::render
