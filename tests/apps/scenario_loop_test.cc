// Physics-plus-SLAM loop tests of scenario based data association (issue 5): 10 simulated
// minutes of wall following with FEJ in the shipped rooms, the same run in oracle mode as the
// reference. Targets (not loosened): ≥ 90 % of seen walls found, spurious walls ≤ 10 % of
// found, ≥ 90 % of found corners with the right type, position ATE ≤ 5 cm and ≤ 2× oracle's;
// the table legs of the furniture room create no walls.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "slam/wall_model.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

struct ModeRun {
  RunResult result;
  RunMetrics metrics;
};

ModeRun RunMode(const worlds::World& world, const std::string& association) {
  RunConfig config;
  config.seed = 1;
  config.duration_s = 600.0;
  config.estimator = EstimatorKind::kFej;
  config.association = ParseAssociationKind(association);
  ModeRun run;
  run.result = Run(world, config);
  run.metrics = ComputeMetrics(world, worlds::ComputeTrueMap(world), config, run.result);
  return run;
}

worlds::World Load(const std::string& name) {
  return worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + name + ".json");
}

class ScenarioLoopTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenarioLoopTest, TenMinutesOfWallFollowingMapTheRoom) {
  const worlds::World world = Load(GetParam());
  const ModeRun oracle = RunMode(world, "oracle");
  const ModeRun scenario = RunMode(world, "scenario");
  ASSERT_TRUE(scenario.metrics.slam.has_value());
  ASSERT_TRUE(oracle.metrics.slam.has_value());
  const slam::MapMetrics& map = scenario.metrics.map;
  const double ate_m = scenario.metrics.slam->ate_rmse_m;
  const double oracle_ate_m = oracle.metrics.slam->ate_rmse_m;
  RecordProperty("scenario_ate_m", std::to_string(ate_m));
  RecordProperty("oracle_ate_m", std::to_string(oracle_ate_m));
  RecordProperty("hypotheses_max", std::to_string(scenario.result.hypotheses_max));
  std::printf("%s: scenario ATE %.4f m (oracle %.4f m), walls seen %d found %d spurious %d, "
              "corners found %d type correct %d, hypotheses max %d\n",
              GetParam().c_str(), ate_m, oracle_ate_m, map.walls_seen, map.walls_found,
              map.walls_spurious, map.corners_found, map.corners_type_correct,
              scenario.result.hypotheses_max);

  ASSERT_GT(map.walls_seen, 0);
  EXPECT_GE(map.walls_found, 0.9 * map.walls_seen);
  EXPECT_LE(map.walls_spurious, 0.1 * map.walls_found);
  EXPECT_GE(map.corners_type_correct, 0.9 * map.corners_found);
  EXPECT_LE(ate_m, 0.05);
  EXPECT_LE(ate_m, 2.0 * oracle_ate_m);
  EXPECT_GT(scenario.result.hypotheses_max, 1) << "no ambiguity was ever tested";
  EXPECT_LE(scenario.result.hypotheses_max, slam::scenario::ScenarioOptions{}.max_branches);
}

INSTANTIATE_TEST_SUITE_P(Rooms, ScenarioLoopTest,
                         ::testing::Values("rectangle", "l_room", "furniture_room"));

TEST(ScenarioLoopClutterTest, TableLegsCreateNoWalls) {
  const worlds::World world = Load("furniture_room");
  const ModeRun scenario = RunMode(world, "scenario");
  int legs = 0;
  for (const worlds::ObstacleDef& o : world.obstacles) {
    if (!o.is_circle()) continue;
    ++legs;
    const Vec2 c = *o.circle_center;
    for (const slam::MapFeature& f : scenario.result.map) {
      if (f.type != slam::MapFeature::Type::kWall) continue;
      // A wall through a leg: its line within 10 cm of the centre and the leg's foot point
      // inside the wall's observed extent.
      const Eigen::Vector2d wall = f.params.head<2>();
      const double along_m = Dot(UnitVector(wall(1)), c);
      const bool through_leg = std::abs(slam::WallSignedDistance(wall, c)) <
                                   o.circle_radius_m + 0.10 &&
                               along_m >= f.extent_min - 0.05 && along_m <= f.extent_max + 0.05;
      EXPECT_FALSE(through_leg) << "wall " << f.id << " (r " << wall(0) << ", φ " << wall(1)
                                << ") runs through the leg at (" << c.x << ", " << c.y << ")";
    }
  }
  EXPECT_GT(legs, 0);
  EXPECT_EQ(scenario.metrics.map.walls_spurious, 0);
}

}  // namespace
}  // namespace irslam::app
