// Tests the video path of `irslam run` (apps/run_command.cc) on a real run: the frames the
// incremental renderer draws are the frames a whole redraw gives.
//
// render/renderer.h keeps backgrounds, redraws only the tiles whose content changed and
// resolves with its own shader; with reuse_background = false it draws every frame whole
// and resolves with glBlitFramebuffer, as the renderer always did. A real run has what the
// synthetic scenes of tests/render lack: paths of thousands of points whose simplification
// changes from frame to frame, a map that moves with every update, a legend that changes
// with the scans.
#include <gtest/gtest.h>

#include <string>

#include "apps/run_loop.h"
#include "apps/scene_builder.h"
#include "render/frame_clock.h"
#include "render/renderer.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

TEST(VideoFramesTest, IncrementalFramesOfARealRunEqualWholeRedraws) {
  const worlds::World world =
      worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/rectangle.json");
  RunConfig config;
  config.duration_s = 60.0;
  config.estimator = EstimatorKind::kFej;
  config.association = AssociationKind::kScenario;
  const SceneBuilder scenes(world, true, true);
  render::RendererOptions whole_options;
  whole_options.reuse_background = false;
  render::Renderer incremental, whole(whole_options);
  render::FrameClock clock(30.0, 20.0);
  int frames = 0, differing = 0;
  app::Run(world, config, [&](const StepView& view) {
    if (!clock.Due(view.sim.time_s())) return;
    const render::Scene scene = scenes.Build(view, 20.0);
    if (!(incremental.Draw(scene).rgb == whole.Draw(scene).rgb)) ++differing;
    ++frames;
    while (clock.Due(view.sim.time_s())) clock.Advance();
  });
  EXPECT_EQ(frames, 91);  // 60 s · 30 fps / 20 + 1
  EXPECT_EQ(differing, 0);
  // The incremental path did its job: a few backgrounds, most tiles left alone.
  const render::RenderStats st = incremental.stats();
  EXPECT_LE(st.backgrounds_drawn, 10);
  EXPECT_LT(st.tiles_resolved, st.frames * st.tiles_per_frame / 2);
}

}  // namespace
}  // namespace irslam::app
