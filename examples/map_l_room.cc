// map_l_room: FEJ-EKF SLAM with scenario data association maps the L-shaped room from two
// IR range finders — walls, concave corners and the convex corner — with no ground truth.
//   build/examples/map_l_room out.png
#include <cstdio>
#include <string>

#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "apps/scene_builder.h"
#include "core/angle.h"
#include "render/png.h"
#include "render/renderer.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

int main(int argc, char** argv) {
  using namespace irslam;
  const std::string out = argc > 1 ? argv[1] : "map_l_room.png";

  // Setup: world, estimator and association.
  const worlds::World world = worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/l_room.json");
  app::RunConfig config;
  config.duration_s = 300.0;
  config.estimator = app::EstimatorKind::kFej;
  config.association = app::AssociationKind::kScenario;

  // Loop: physics, sensing and estimation (app::Run), then scoring against the true map.
  const app::RunResult result = app::Run(world, config);
  const app::RunMetrics m = app::ComputeMetrics(world, worlds::ComputeTrueMap(world), config, result);

  // Output: numbers and the picture.
  std::printf("SLAM ATE %.3f m (dead reckoning %.3f m), walls %d/%d found, corners %d found, %d with the right type\n",
              m.slam->ate_rmse_m, m.odometry.ate_rmse_m, m.map.walls_found, m.map.walls_seen,
              m.map.corners_found, m.map.corners_type_correct);
  render::Renderer renderer;
  render::WritePng(renderer.Render(app::SceneBuilder(world, /*with_estimate=*/true, /*scenario=*/true).BuildFinal(result)), out);
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
