// Tests render/renderer.h and render/png.h: what lands where in a rendered picture.
//
// The scenes are built by hand; expected pixel positions come from the documented camera
// contract (bounds fitted into the map viewport with a 20 px margin, centred, y up), computed
// here independently of render/layout.cc.
#include "render/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "render/demo_scene.h"
#include "render/palette.h"
#include "render/png.h"
#include "render/render_error.h"

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_STATIC
#include <stb/stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace irslam::render {
namespace {

// A 6 m × 4 m room (free inside (0,0)–(6,4)) with 0.2 m walls, a 1 m square pillar, a
// slippery patch, a robot and two paths. No panel: the map fills the picture.
Scene KnownWorld() {
  Scene s;
  s.solids.push_back({{{-0.2, -0.2}, {6.2, -0.2}, {6.2, 4.2}, {-0.2, 4.2}},
                      {{{0, 0}, {6, 0}, {6, 4}, {0, 4}}}});
  s.solids.push_back({{{2, 1.5}, {3, 1.5}, {3, 2.5}, {2, 2.5}}, {}});
  s.patches.push_back({{{0.5, 2.5}, {1.5, 2.5}, {1.5, 3.5}, {0.5, 3.5}}, 0.1, ""});
  s.default_friction = 0.8;
  s.robot = Pose2{4.5, 1.0, kPi / 2};
  s.robot_radius_m = 0.17;
  s.true_path = {{0.5, 0.5}, {2.0, 0.5}};
  s.estimated_path = {{0.5, 1.0}, {2.0, 1.0}};
  s.legend = false;
  s.scale_bar = false;
  s.bounds_min = {-0.2, -0.2};
  s.bounds_max = {6.2, 4.2};
  return s;
}

// 1280×720, 6.4 m × 4.4 m: scale = min(1240 / 6.4, 680 / 4.4) = 154.545… px/m, world
// centre (3, 2) at pixel (640, 360).
constexpr double kScale = 680.0 / 4.4;
Vec2 Project(Vec2 p) { return {640.0 + kScale * (p.x - 3.0), 360.0 - kScale * (p.y - 2.0)}; }

Image DecodePng(const std::string& path) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 3);
  if (data == nullptr) throw std::runtime_error("cannot decode " + path);
  Image img{w, h, std::vector<std::uint8_t>(data, data + static_cast<std::size_t>(w) * h * 3)};
  stbi_image_free(data);
  return img;
}

bool Near(Rgb c, Rgba expected, int tolerance) {
  return std::abs(c.r - expected.r) <= tolerance && std::abs(c.g - expected.g) <= tolerance &&
         std::abs(c.b - expected.b) <= tolerance;
}

// Every pixel within `radius_px` of the projection of `world` satisfies `pred`.
::testing::AssertionResult AllNear(const Image& img, Vec2 world, int radius_px,
                                   const std::function<bool(Rgb)>& pred, const char* what) {
  const Vec2 q = Project(world);
  const int cx = static_cast<int>(std::floor(q.x)), cy = static_cast<int>(std::floor(q.y));
  for (int y = cy - radius_px; y <= cy + radius_px; ++y) {
    for (int x = cx - radius_px; x <= cx + radius_px; ++x) {
      const Rgb c = img.at(x, y);
      if (!pred(c)) {
        return ::testing::AssertionFailure()
               << what << " expected at world (" << world.x << ", " << world.y << ") = pixel ("
               << x << ", " << y << "), found rgb(" << int(c.r) << ", " << int(c.g) << ", "
               << int(c.b) << ")";
      }
    }
  }
  return ::testing::AssertionSuccess();
}

// Some pixel within `radius_px` of the projection of `world` satisfies `pred`.
::testing::AssertionResult AnyNear(const Image& img, Vec2 world, int radius_px,
                                   const std::function<bool(Rgb)>& pred, const char* what) {
  const Vec2 q = Project(world);
  const int cx = static_cast<int>(std::floor(q.x)), cy = static_cast<int>(std::floor(q.y));
  for (int y = cy - radius_px; y <= cy + radius_px; ++y) {
    for (int x = cx - radius_px; x <= cx + radius_px; ++x) {
      if (pred(img.at(x, y))) return ::testing::AssertionSuccess();
    }
  }
  return ::testing::AssertionFailure() << "no " << what << " pixel within " << radius_px
                                       << " px of world (" << world.x << ", " << world.y << ")";
}

class RendererTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    unsetenv("DISPLAY");  // headless by construction
    renderer_ = new Renderer();
  }
  static void TearDownTestSuite() {
    delete renderer_;
    renderer_ = nullptr;
  }
  static Renderer* renderer_;
};
Renderer* RendererTest::renderer_ = nullptr;

TEST_F(RendererTest, RendersAt1280x720ByDefaultWithoutADisplay) {
  const Image img = renderer_->Render(KnownWorld());
  EXPECT_EQ(img.width, 1280);
  EXPECT_EQ(img.height, 720);
  EXPECT_EQ(img.rgb.size(), 1280u * 720u * 3u);
  EXPECT_NE(std::string(renderer_->gl_renderer()).find("llvmpipe"), std::string::npos)
      << renderer_->gl_renderer();
}

TEST_F(RendererTest, PngOfAKnownWorldHasWallPixelsWhereWallsProjectAndFloorElsewhere) {
  const std::string path = ::testing::TempDir() + "render_known_world.png";
  WritePng(renderer_->Render(KnownWorld()), path);
  const Image img = DecodePng(path);
  ASSERT_EQ(img.width, 1280);
  ASSERT_EQ(img.height, 720);
  auto is_wall = [](Rgb c) { return Near(c, palette::kSolid, 2); };
  auto is_floor = [](Rgb c) { return Near(c, palette::kBackground, 2); };
  // Mid-thickness of the four walls (0.2 m ≈ 31 px thick) and the pillar's centre.
  for (Vec2 w : {Vec2{3.0, -0.1}, Vec2{3.0, 4.1}, Vec2{-0.1, 2.0}, Vec2{6.1, 2.0},
                 Vec2{0.3, -0.1}, Vec2{5.9, 4.1}, Vec2{2.5, 2.0}, Vec2{2.1, 1.6}}) {
    EXPECT_TRUE(AllNear(img, w, 3, is_wall, "wall"));
  }
  // Free floor: inside the room, away from pillar, patch, robot and paths.
  for (Vec2 f : {Vec2{1.0, 1.8}, Vec2{5.0, 3.0}, Vec2{3.5, 3.5}, Vec2{0.15, 0.15},
                 Vec2{5.85, 3.85}, Vec2{1.9, 2.0}, Vec2{3.1, 2.0}}) {
    EXPECT_TRUE(AllNear(img, f, 3, is_floor, "floor"));
  }
  // Just outside the outer wall face is background again (the hole and the outside differ
  // only in being inside or outside the stencil ring).
  EXPECT_TRUE(AllNear(img, {3.0, -0.28}, 2, is_floor, "outside"));
  // The slippery patch (μ 0.1 < 0.8) is tinted blue.
  EXPECT_TRUE(AllNear(img, {0.65, 3.35}, 3,
                      [](Rgb c) { return c.b > c.r + 50 && c.b > 200; }, "slippery tint"));
}

TEST_F(RendererTest, RobotDiscSitsAtItsProjectedPose) {
  const Image img = renderer_->Render(KnownWorld());
  const double r = 0.17;
  auto is_body = [](Rgb c) { return Near(c, palette::kRobotFill, 3); };
  auto is_outline = [](Rgb c) { return c.r < 120 && c.g < 120 && c.b < 120; };
  auto is_floor = [](Rgb c) { return Near(c, palette::kBackground, 2); };
  // Heading +y: the heading line runs up from the centre, so sample the body sideways.
  EXPECT_TRUE(AllNear(img, {4.5 - 0.5 * r, 1.0}, 2, is_body, "robot body"));
  EXPECT_TRUE(AllNear(img, {4.5 + 0.5 * r, 1.0}, 2, is_body, "robot body"));
  EXPECT_TRUE(AllNear(img, {4.5, 1.0 - 0.5 * r}, 2, is_body, "robot body"));
  // Outline on the rim, heading line above the centre.
  EXPECT_TRUE(AllNear(img, {4.5 - r, 1.0}, 0, is_outline, "robot outline"));
  EXPECT_TRUE(AllNear(img, {4.5, 1.0 + r}, 0, is_outline, "robot outline"));
  EXPECT_TRUE(AllNear(img, {4.5, 1.0 + 0.6 * r}, 0, is_outline, "heading line"));
  // Floor just beyond the rim.
  for (Vec2 d : {Vec2{1, 0}, Vec2{-1, 0}, Vec2{0, 1}, Vec2{0, -1}}) {
    EXPECT_TRUE(AllNear(img, Vec2{4.5, 1.0} + d * (1.4 * r), 2, is_floor, "floor around robot"));
  }
}

TEST_F(RendererTest, TrajectoriesHaveTheirOwnColours) {
  const Image img = renderer_->Render(KnownWorld());
  // The estimate is 2.5 px wide: some pixel row across it is fully covered.
  EXPECT_TRUE(AnyNear(img, {1.2, 1.0}, 1,
                      [](Rgb c) { return Near(c, palette::kEstimate, 8); }, "estimated path"));
  // The true path is 1.25 px wide and black: some pixel across it is at least half
  // covered, so dark and grey (not blue).
  EXPECT_TRUE(AnyNear(img, {1.2, 0.5}, 1,
                      [](Rgb c) { return c.r < 128 && c.r == c.g && c.g == c.b; }, "true path"));
  EXPECT_FALSE(AnyNear(img, {1.2, 0.5}, 1,
                       [](Rgb c) { return c.b > c.r + 20; }, "blue on the true path"));
}

TEST_F(RendererTest, SameSceneGivesByteIdenticalPixels) {
  const Scene scene = MakeDemoScene(0.6);
  const Image a = renderer_->Render(scene);
  renderer_->Render(KnownWorld());  // something else in between
  const Image b = renderer_->Render(scene);
  Renderer other;
  const Image c = other.Render(scene);
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_TRUE(a.rgb == b.rgb) << "same renderer, second render differs";
  EXPECT_TRUE(a.rgb == c.rgb) << "a second renderer draws differently";
  EXPECT_TRUE(EncodePng(a) == EncodePng(c));
}

TEST(RendererReuseTest, ReusingTheBackgroundGivesTheSamePixelsAsDrawingEverything) {
  RendererOptions fresh_options;
  fresh_options.reuse_background = false;
  Renderer reusing, fresh(fresh_options);
  // A run's frames (the world stays, the robot moves), a different world in between, then
  // the run again: every frame must equal a from-scratch render.
  std::vector<Scene> frames;
  for (double f : {0.2, 0.25, 0.3, 0.9}) frames.push_back(MakeDemoScene(f));
  frames.push_back(KnownWorld());
  frames.push_back(MakeDemoScene(0.5));
  Scene zoomed = MakeDemoScene(0.5);
  zoomed.bounds_min = {1.0, 1.0};
  frames.push_back(zoomed);
  frames.push_back(MakeDemoScene(0.55));
  for (std::size_t k = 0; k < frames.size(); ++k) {
    EXPECT_TRUE(reusing.Render(frames[k]).rgb == fresh.Render(frames[k]).rgb) << "frame " << k;
  }
}

// A run's frames as the incremental renderer meets them: paths that grow, beams that come
// and go with the scans (which changes the legend, so the background alternates), an
// estimated wall that appears, and a frame that repeats the last one.
std::vector<Scene> RunLikeFrames() {
  std::vector<Scene> frames;
  for (int k = 0; k < 24; ++k) {
    Scene s = MakeDemoScene(0.3 + 0.02 * k);
    if (k % 3 == 1) s.rays.clear();  // no scan in this frame: no beam entries in the legend
    if (k < 8 && !s.estimated_walls.empty()) s.estimated_walls.pop_back();
    frames.push_back(s);
    if (k == 12) frames.push_back(s);  // nothing moved
  }
  return frames;
}

TEST(RendererReuseTest, AlternatingBackgroundsAndPartialRedrawsGiveTheSamePixelsAsDrawingEverything) {
  RendererOptions fresh_options;
  fresh_options.reuse_background = false;  // every frame drawn whole, resolved by glBlitFramebuffer
  Renderer reusing, fresh(fresh_options);
  const std::vector<Scene> frames = RunLikeFrames();
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const Image& a = reusing.Draw(frames[k]);
    const Image& b = fresh.Draw(frames[k]);
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    EXPECT_TRUE(a.rgb == b.rgb) << "frame " << k;
  }
  // The reuse did happen: the two legends' backgrounds were drawn once each (plus the
  // estimated wall's legend entry: three backgrounds in all), and later frames were
  // resolved only where they changed.
  const RenderStats st = reusing.stats();
  EXPECT_EQ(st.frames, static_cast<std::int64_t>(frames.size()));
  EXPECT_LE(st.backgrounds_drawn, 4);
  EXPECT_LT(st.tiles_resolved, st.frames * st.tiles_per_frame / 2);
  EXPECT_EQ(fresh.stats().backgrounds_drawn, fresh.stats().frames);
}

TEST(RendererReuseTest, SweepingTheCoverageFloorGivesTheSamePixelsAsDrawingEverything) {
  RendererOptions fresh_options;
  fresh_options.reuse_background = false;
  Renderer reusing, fresh(fresh_options);
  // The demo room's floor at 2 cm, swept under the robot's disc frame by frame.
  CoverageLayer c;
  c.origin = {0.0, 0.0};
  c.nx = 250;
  c.ny = 250;
  c.cells.assign(static_cast<std::size_t>(c.nx) * c.ny, CoverageLayer::kUnswept);
  for (int j = 0; j < c.ny; ++j) {
    for (int i = 0; i < c.nx; ++i) {
      if (i * c.cell_m > 3.0 && j * c.cell_m > 3.0) c.cells[static_cast<std::size_t>(j) * c.nx + i] = CoverageLayer::kNotFloor;
    }
  }
  for (int k = 0; k < 16; ++k) {
    Scene s = MakeDemoScene(0.3 + 0.015 * k);
    const Vec2 p = s.robot->translation();
    for (int j = 0; j < c.ny; ++j) {
      for (int i = 0; i < c.nx; ++i) {
        std::uint8_t& cell = c.cells[static_cast<std::size_t>(j) * c.nx + i];
        const Vec2 q = c.origin + Vec2{(i + 0.5) * c.cell_m, (j + 0.5) * c.cell_m};
        if (cell == CoverageLayer::kUnswept && Distance(p, q) < s.robot_radius_m) cell = CoverageLayer::kSwept;
      }
    }
    s.coverage = c;
    const Image& a = reusing.Draw(s);
    const Image& b = fresh.Draw(s);
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    EXPECT_TRUE(a.rgb == b.rgb) << "frame " << k;
  }
  const RenderStats st = reusing.stats();
  EXPECT_LT(st.tiles_resolved, st.frames * st.tiles_per_frame / 2);
}

TEST(RendererReuseTest, ARepeatedFrameChangesNoTile) {
  Renderer r;
  const Scene s = MakeDemoScene(0.4);
  const Image first = r.Render(s);
  const RenderStats before = r.stats();
  const Image second = r.Render(s);
  const RenderStats after = r.stats();
  EXPECT_TRUE(first.rgb == second.rgb);
  EXPECT_EQ(after.tiles_resolved, before.tiles_resolved);
  EXPECT_EQ(after.backgrounds_drawn, before.backgrounds_drawn);
}

TEST_F(RendererTest, DifferentFramesDiffer) {
  // Guards the determinism test against a renderer that ignores its input.
  EXPECT_FALSE(renderer_->Render(MakeDemoScene(0.3)).rgb == renderer_->Render(MakeDemoScene(0.6)).rgb);
}

TEST(RendererOptionsTest, RendersAtAnyResolution) {
  RendererOptions o;
  o.width_px = 321;
  o.height_px = 203;
  Renderer r(o);
  Scene s = KnownWorld();
  const Image img = r.Render(s);
  EXPECT_EQ(img.width, 321);
  EXPECT_EQ(img.height, 203);
  // The room's centre pixel is floor, the pillar's is wall, at this size too.
  const Layout l = r.LayoutFor(s);
  const Vec2 floor = l.camera.PixelFromWorld({1.0, 1.8});
  const Vec2 pillar = l.camera.PixelFromWorld({2.5, 2.0});
  EXPECT_TRUE(Near(img.at(static_cast<int>(floor.x), static_cast<int>(floor.y)), palette::kBackground, 2));
  EXPECT_TRUE(Near(img.at(static_cast<int>(pillar.x), static_cast<int>(pillar.y)), palette::kSolid, 2));
}

TEST(RendererOptionsTest, RejectsBadSizeAndSampleCount) {
  RendererOptions o;
  o.width_px = 0;
  EXPECT_THROW(Renderer{o}, RenderError);
  o = RendererOptions{};
  o.msaa_samples = 64;
  EXPECT_THROW(Renderer{o}, RenderError);
  o = RendererOptions{};
  o.background_cache = 0;
  EXPECT_THROW(Renderer{o}, RenderError);
}

TEST(PngTest, ThrowsNamingThePathWhenItCannotWrite) {
  Image img{2, 2, std::vector<std::uint8_t>(12, 0)};
  try {
    WritePng(img, "/nonexistent-dir/x.png");
    FAIL() << "no exception";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.png"), std::string::npos);
  }
  Image bad{2, 2, std::vector<std::uint8_t>(5, 0)};
  EXPECT_THROW(WritePng(bad, ::testing::TempDir() + "bad.png"), RenderError);
}

}  // namespace
}  // namespace irslam::render
