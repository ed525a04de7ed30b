// Physics-plus-SLAM: the estimator in the loop of the Box2D simulation, scored against
// ground truth (issue 3). Seeded, 10 simulated minutes of wall following.
#include <gtest/gtest.h>

#include <cmath>

#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "core/angle.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

struct LoopCase {
  const char* world;
  std::uint64_t seed;
};

class FejOracleLoopTest : public ::testing::TestWithParam<LoopCase> {};

TEST_P(FejOracleLoopTest, TenMinutesOfWallFollowingMapsEveryWallAndBeatsDeadReckoning) {
  const worlds::World world =
      worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/" + GetParam().world);
  const worlds::TrueMap true_map = worlds::ComputeTrueMap(world);
  RunConfig config;
  config.seed = GetParam().seed;
  config.duration_s = 600.0;
  config.estimator = EstimatorKind::kFej;
  config.association = AssociationKind::kOracle;
  const RunResult result = app::Run(world, config);
  const RunMetrics m = ComputeMetrics(world, true_map, config, result);
  ASSERT_TRUE(m.slam.has_value());

  EXPECT_LE(m.slam->ate_rmse_m, 0.05);
  EXPECT_LE(10.0 * m.slam->ate_rmse_m, m.odometry.ate_rmse_m)
      << "SLAM ATE " << m.slam->ate_rmse_m << " m vs dead reckoning " << m.odometry.ate_rmse_m;
  EXPECT_LE(m.slam->final_heading_error_rad, DegToRad(2.0));

  EXPECT_GT(m.map.walls_seen, 0);
  EXPECT_EQ(m.map.walls_found, m.map.walls_seen);
  EXPECT_EQ(m.map.walls_spurious, 0);
  for (std::size_t i = 0; i < m.map.wall_match.size(); ++i) {
    if (m.map.wall_match[i] < 0) continue;
    EXPECT_LE(m.map.wall_angle_error_rad[i], DegToRad(2.0)) << "true wall " << i;
    EXPECT_LE(m.map.wall_offset_error_m[i], 0.03) << "true wall " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(ShippedRooms, FejOracleLoopTest,
                         ::testing::Values(LoopCase{"rectangle.json", 1}, LoopCase{"l_room.json", 1}),
                         [](const auto& info) {
                           std::string n = info.param.world;
                           return n.substr(0, n.find('.'));
                         });

}  // namespace
}  // namespace irslam::app
