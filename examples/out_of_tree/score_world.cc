// score_world: a program of one's own against the installed irslam package — runs a world
// with FEJ-EKF SLAM and scenario association in the loop, scores it against the true map and
// draws the final frame.
//   score_world WORLD.json OUT.png [SECONDS]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "apps/scene_builder.h"
#include "render/png.h"
#include "render/renderer.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

int main(int argc, char** argv) {
  using namespace irslam;
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s WORLD.json OUT.png [SECONDS]\n", argv[0]);
    return 2;
  }
  try {
    // Setup: the world (validated on loading) and the run.
    const worlds::World world = worlds::LoadWorld(argv[1]);
    app::RunConfig config;
    config.duration_s = argc > 3 ? std::atof(argv[3]) : 120.0;
    config.estimator = app::EstimatorKind::kFej;
    config.association = app::AssociationKind::kScenario;

    // Loop: physics → sensors → estimator, then scoring against ground truth.
    const app::RunResult result = app::Run(world, config);
    const app::RunMetrics m = app::ComputeMetrics(world, worlds::ComputeTrueMap(world), config, result);

    // Output.
    std::printf("%s: SLAM ATE %.4f m, dead reckoning %.4f m, walls %d/%d found\n", world.name.c_str(),
                m.slam->ate_rmse_m, m.odometry.ate_rmse_m, m.map.walls_found, m.map.walls_seen);
    render::Renderer renderer;
    render::WritePng(renderer.Render(app::SceneBuilder(world, /*with_estimate=*/true, /*scenario=*/true).BuildFinal(result)),
                     argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "score_world: %s\n", e.what());
    return 2;
  }
  return 0;
}
