// Robots in real and generated apartments (issue 6): imported floor plans are covered, and
// every generated world validates and can be driven in.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "worlds/polygon.h"
#include "worlds/true_map.h"
#include "worlds/authoring/world_generator.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

std::vector<std::string> Apartments() {
  std::vector<std::string> paths;
  for (const auto& e : std::filesystem::directory_iterator(std::string(IRSLAM_SOURCE_DIR) + "/worlds/apartments")) {
    if (e.path().extension() == ".json") paths.push_back(e.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

// Smallest distance from the robot's true centre to any solid, over a run.
double MinClearance(const worlds::World& world, const worlds::TrueMap& map, const RunResult& run) {
  double clearance = 1e9;
  for (const StepRecord& s : run.steps) {
    const Vec2 p = s.truth.translation();
    for (const worlds::TrueWall& w : map.walls) clearance = std::min(clearance, worlds::DistanceToSegment(p, w.a, w.b));
    for (const worlds::ObstacleDef& o : world.obstacles) {
      if (o.is_circle()) clearance = std::min(clearance, Distance(p, *o.circle_center) - o.circle_radius_m);
    }
  }
  return clearance;
}

class ApartmentCoverageTest : public ::testing::TestWithParam<std::string> {};

// Right-hand wall following covers the boundary it can reach along walls; free-standing
// pieces and closets behind narrow doors stay unseen. 0.6 of the boundary length is what a
// sensible exploration of a flat achieves (measured 0.71–1.00 on the shipped plans).
TEST_P(ApartmentCoverageTest, TenMinutesOfWallFollowingSeeMostOfTheBoundary) {
  const worlds::World world = worlds::LoadWorld(GetParam());
  const worlds::TrueMap map = worlds::ComputeTrueMap(world);
  RunConfig config;
  config.duration_s = 600.0;
  const RunResult run = app::Run(world, config);
  const RunMetrics m = ComputeMetrics(world, map, config, run);
  RecordProperty("boundary_seen_fraction", std::to_string(m.boundary_seen_fraction));
  EXPECT_GE(m.boundary_seen_fraction, 0.6);
  EXPECT_GT(m.distance_m, 0.5 * config.controller.speed_m_s * config.duration_s);
  EXPECT_GE(MinClearance(world, map, run), world.robot.radius_m - 0.01);
}

INSTANTIATE_TEST_SUITE_P(Shipped, ApartmentCoverageTest, ::testing::ValuesIn(Apartments()),
                         [](const auto& info) {
                           return std::filesystem::path(info.param).stem().string();
                         });

TEST(GeneratedWorldTest, HundredSeedsValidateAndTheRobotDrivesInEach) {
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const int rooms = 1 + static_cast<int>(seed % 5);
    const worlds::World generated = worlds::GenerateApartment(rooms, seed);
    // What a user gets from `irslam generate`: the JSON, loaded back strictly.
    const worlds::World world = worlds::ParseWorld(worlds::WorldToJson(generated), "generated.json");
    const worlds::TrueMap map = worlds::ComputeTrueMap(world);
    RunConfig config;
    config.seed = seed;
    config.duration_s = 120.0;
    const RunResult run = app::Run(world, config);
    EXPECT_GT(run.distance_m, 0.5 * config.controller.speed_m_s * config.duration_s) << "seed " << seed;
    EXPECT_GE(MinClearance(world, map, run), world.robot.radius_m - 0.01) << "seed " << seed;
  }
}

}  // namespace
}  // namespace irslam::app
