// Tests render/layout.h and the covariance ellipse of render/scene_painter.h.
#include "render/layout.h"

#include <gtest/gtest.h>

#include <cmath>

#include "render/render_error.h"
#include "render/scene_painter.h"

namespace irslam::render {
namespace {

Scene BareScene(Vec2 lo, Vec2 hi) {
  Scene s;
  s.legend = false;
  s.scale_bar = false;
  s.bounds_min = lo;
  s.bounds_max = hi;
  return s;
}

TEST(LayoutTest, FitsBoundsWithMarginAndCentresThem) {
  // 8 m × 4 m into 1280×720 with a 20 px margin: scale = min(1240/8, 680/4) = 155 px/m.
  const Layout l = ComputeLayout(BareScene({0, 0}, {8, 4}), 1280, 720);
  EXPECT_FALSE(l.panel.has_value());
  EXPECT_DOUBLE_EQ(l.camera.px_per_m, 155.0);
  const Vec2 c = l.camera.PixelFromWorld({4, 2});
  EXPECT_DOUBLE_EQ(c.x, 640.0);
  EXPECT_DOUBLE_EQ(c.y, 360.0);
  // World y up ⇒ pixel y down: (0, 0) is left of and below the centre.
  const Vec2 o = l.camera.PixelFromWorld({0, 0});
  EXPECT_DOUBLE_EQ(o.x, 640.0 - 4 * 155.0);
  EXPECT_DOUBLE_EQ(o.y, 360.0 + 2 * 155.0);
}

TEST(LayoutTest, TallWorldIsLetterboxedSideways) {
  // 2 m × 6 m: height limits, scale = 680 / 6; the width used is 2 · scale < 1240.
  const Layout l = ComputeLayout(BareScene({-1, -3}, {1, 3}), 1280, 720);
  EXPECT_DOUBLE_EQ(l.camera.px_per_m, 680.0 / 6.0);
  EXPECT_NEAR(l.camera.PixelFromWorld({0, 3}).y, 20.0, 1e-9);
  EXPECT_NEAR(l.camera.PixelFromWorld({0, -3}).y, 700.0, 1e-9);
}

TEST(LayoutTest, PanelTakesTheRightQuarterWhenThereIsALegend) {
  Scene s = BareScene({0, 0}, {4, 4});
  s.legend = true;
  const Layout l = ComputeLayout(s, 1280, 720);
  ASSERT_TRUE(l.panel.has_value());
  EXPECT_DOUBLE_EQ(l.panel->x0, 1280.0 - std::round(0.24 * 1280));
  EXPECT_DOUBLE_EQ(l.map.x1, l.panel->x0);
  EXPECT_DOUBLE_EQ(l.camera.PixelFromWorld({2, 2}).x, 0.5 * l.map.x1);
}

TEST(LayoutTest, ScalesDesignPixelsWithResolution) {
  EXPECT_DOUBLE_EQ(ComputeLayout(BareScene({0, 0}, {1, 1}), 1920, 1080).unit, 1.5);
  EXPECT_DOUBLE_EQ(ComputeLayout(BareScene({0, 0}, {1, 1}), 640, 720).unit, 0.5);
}

TEST(LayoutTest, WorldFromPixelInvertsPixelFromWorld) {
  const Layout l = ComputeLayout(BareScene({-2, 1}, {3, 7}), 800, 600);
  const Vec2 p{1.25, 3.5};
  const Vec2 q = l.camera.WorldFromPixel(l.camera.PixelFromWorld(p));
  EXPECT_NEAR(q.x, p.x, 1e-12);
  EXPECT_NEAR(q.y, p.y, 1e-12);
}

TEST(LayoutTest, EmptyBoundsComeFromTheGeometry) {
  Scene s;
  s.true_path = {{1, 1}, {3, 2}};
  const auto [lo, hi] = EffectiveBounds(s);
  EXPECT_EQ(lo, (Vec2{1, 1}));
  EXPECT_EQ(hi, (Vec2{3, 2}));
}

TEST(LayoutTest, RejectsNonPositiveSize) {
  EXPECT_THROW(ComputeLayout(Scene{}, 0, 720), RenderError);
}

TEST(EllipseTest, AxisAlignedCovarianceGivesScaledSquareRoots) {
  // σ_x = 0.2 m, σ_y = 0.1 m at 100 px/m: semi-axes √5.991 · (20, 10) px along x.
  const PixelEllipse e = EllipseInPixels({0.04, 0.0, 0.01}, 100.0, kChi2TwoDof95);
  EXPECT_NEAR(e.semi_a_px, std::sqrt(5.991) * 20.0, 1e-9);
  EXPECT_NEAR(e.semi_b_px, std::sqrt(5.991) * 10.0, 1e-9);
  EXPECT_NEAR(e.angle_rad, 0.0, 1e-12);
}

TEST(EllipseTest, PositiveCorrelationTiltsUpwardInTheWorldSoDownwardInPixels) {
  // [[1, 0.9], [0.9, 1]]: eigenvalues 1.9 (along (1, 1)) and 0.1 (along (1, −1)).
  const PixelEllipse e = EllipseInPixels({1.0, 0.9, 1.0}, 1.0, 1.0);
  EXPECT_NEAR(e.semi_a_px, std::sqrt(1.9), 1e-12);
  EXPECT_NEAR(e.semi_b_px, std::sqrt(0.1), 1e-12);
  // World direction (1, 1) is pixel direction (1, −1): −45°.
  EXPECT_NEAR(e.angle_rad, -M_PI / 4, 1e-12);
}

}  // namespace
}  // namespace irslam::render
