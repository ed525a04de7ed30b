// drive_square: what wheel slip and a 0.1 % wheel-radius error do to dead reckoning.
//
// A scripted robot drives a 2 m square four times in the wet-patch room; the picture shows
// the true path beside the path integrated from its encoder counts.
//   build/examples/drive_square out.png
#include <cstdio>
#include <string>

#include "apps/run_loop.h"
#include "apps/scene_builder.h"
#include "core/angle.h"
#include "render/png.h"
#include "render/renderer.h"
#include "worlds/world_loader.h"

int main(int argc, char** argv) {
  using namespace irslam;
  const std::string out = argc > 1 ? argv[1] : "drive_square.png";

  // Setup: the world and a script of four 2 m sides with 90° turns, four times.
  const worlds::World world = worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/wet_patch.json");
  app::RunConfig config;
  config.duration_s = 240.0;
  config.controller.kind = "script";
  for (int lap = 0; lap < 4; ++lap) {
    for (int side = 0; side < 4; ++side) {
      config.controller.script.push_back({engine::ScriptSegment::Kind::kDrive, 2.0, 0.0, 0.0});
      config.controller.script.push_back({engine::ScriptSegment::Kind::kTurn, 0.0, DegToRad(90.0), 0.0});
    }
  }

  // Loop: physics → encoders → dead reckoning, all inside app::Run.
  const app::RunResult result = app::Run(world, config);

  // Output: the final frame and the drift.
  const app::StepRecord& last = result.steps.back();
  std::printf("drove %.1f m; dead reckoning ends %.3f m from the true position\n", result.distance_m,
              Distance(last.truth.translation(), last.dead_reckoning.translation()));
  render::Renderer renderer;
  render::WritePng(renderer.Render(app::SceneBuilder(world, /*with_estimate=*/false, /*scenario=*/false).BuildFinal(result)), out);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
