// Right-hand wall following for 10 simulated minutes in every shipped world (worlds/**.json,
// the imported apartments included): the robot never leaves the free space or enters solid
// geometry, never stays stuck, and in the rectangle room its beams touch every wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "engine/make_controller.h"
#include "engine/simulation.h"
#include "worlds/world_loader.h"
#include "test_worlds.h"

namespace irslam::engine {
namespace {

constexpr double kRunSeconds = 600.0;
constexpr double kStuckWindow_s = 30.0;      // the robot must get somewhere in every window
constexpr double kStuckDisplacement_m = 0.3;
// Box2D keeps a 1 cm polygon skin and allows 5 mm penetration: the body centre stays at
// least R − 1 cm from every solid boundary.
constexpr double kPenetrationAllowance_m = 0.01;

double SegmentDistance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double t = std::clamp(Dot(p - a, d) / Dot(d, d), 0.0, 1.0);
  return Distance(p, a + t * d);
}

bool InsideRing(const std::vector<Vec2>& ring, Vec2 p) {
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2 a = ring[i], b = ring[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

std::vector<std::string> ShippedWorlds() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(IRSLAM_SOURCE_DIR) + "/worlds")) {
    if (entry.path().extension() == ".json") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

struct RunReport {
  int frames_outside_free_space{0};
  int frames_in_solid{0};
  double min_clearance_m{1e9};
  double worst_window_displacement_m{1e9};
  std::set<int> walls_hit;
  int bumps{0};
  double distance_m{0.0};
};

RunReport RunWallFollow(const worlds::World& world, std::uint64_t seed) {
  Simulation sim(world, testing::WithSeed(seed));
  const worlds::TrueMap& map = sim.true_map();
  const double radius = sim.world().robot.radius_m;
  std::vector<std::vector<Vec2>> rings;
  for (const worlds::TrueWall& w : map.walls) {
    if (w.loop >= static_cast<int>(rings.size())) rings.resize(w.loop + 1);
    rings[w.loop].push_back(w.a);
  }
  auto controller = MakeController(ControllerDef{}, sim.world().robot, seed);
  RunReport report;
  SensorFrame frame;
  const int frames = static_cast<int>(kRunSeconds * sim.world().robot.encoder_rate_hz);
  const int window_frames = static_cast<int>(kStuckWindow_s * sim.world().robot.encoder_rate_hz);
  std::vector<Vec2> window;  // true positions of the current window
  for (int i = 0; i < frames; ++i) {
    frame = sim.Step(controller->Command(frame));
    const TruthFrame& truth = sim.truth();
    for (const BeamTruth& b : truth.beams) {
      if (b.true_wall >= 0) report.walls_hit.insert(b.true_wall);
    }
    const Vec2 p = truth.pose.translation();
    bool free = !rings.empty() && InsideRing(rings[0], p);
    for (std::size_t k = 1; k < rings.size(); ++k) free = free && !InsideRing(rings[k], p);
    report.frames_outside_free_space += !free;
    double clearance = 1e9;
    for (const worlds::TrueWall& w : map.walls) clearance = std::min(clearance, SegmentDistance(p, w.a, w.b));
    for (const auto& o : sim.world().obstacles) {
      if (o.is_circle()) clearance = std::min(clearance, Distance(p, *o.circle_center) - o.circle_radius_m);
    }
    report.min_clearance_m = std::min(report.min_clearance_m, clearance);
    report.frames_in_solid += clearance < radius - kPenetrationAllowance_m;
    window.push_back(p);
    if (static_cast<int>(window.size()) == window_frames) {
      double spread = 0.0;
      for (Vec2 q : window) spread = std::max(spread, Distance(q, window.front()));
      report.worst_window_displacement_m = std::min(report.worst_window_displacement_m, spread);
      window.clear();
    }
  }
  report.bumps = sim.bumps();
  report.distance_m = sim.distance_m();
  return report;
}

class WallFollowTest : public ::testing::TestWithParam<std::string> {};

TEST_P(WallFollowTest, TenMinutesStayInFreeSpaceAndNeverStuck) {
  const worlds::World world = worlds::LoadWorld(GetParam());
  const RunReport r = RunWallFollow(world, 1);
  const double radius = world.robot.radius_m;
  RecordProperty("distance_m", std::to_string(r.distance_m));
  RecordProperty("bumps", r.bumps);
  EXPECT_EQ(r.frames_outside_free_space, 0);
  EXPECT_EQ(r.frames_in_solid, 0) << "min clearance " << r.min_clearance_m << " m, radius " << radius;
  EXPECT_GT(r.worst_window_displacement_m, kStuckDisplacement_m);
  EXPECT_GT(r.distance_m, 0.5 * 0.2 * kRunSeconds);  // at least half the cruise distance
  std::cout << world.name << ": distance " << r.distance_m << " m, bumps " << r.bumps
            << ", min clearance " << r.min_clearance_m << " m, worst 30 s displacement "
            << r.worst_window_displacement_m << " m, walls hit " << r.walls_hit.size() << "\n";
}

INSTANTIATE_TEST_SUITE_P(ShippedWorlds, WallFollowTest, ::testing::ValuesIn(ShippedWorlds()),
                         [](const auto& info) {
                           std::string name = std::filesystem::path(info.param).stem().string();
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

TEST(WallFollowTest, TouchesEveryWallOfTheRectangle) {
  const worlds::World world = worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/rectangle.json");
  Simulation sim(world, SimulationDef{});
  const std::size_t walls = sim.true_map().walls.size();
  ASSERT_EQ(walls, 4u);
  const RunReport r = RunWallFollow(world, 1);
  EXPECT_EQ(r.walls_hit.size(), walls);
}

TEST(WallFollowTest, WheelsSlipOnlyOnTheWetPatchOrAgainstSolid) {
  // SPEC §4: the encoders drift from the true motion exactly where a real robot's would —
  // on the low-friction strip, or when the body is pushed by a contact — and nowhere else.
  const worlds::World world = worlds::LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/wet_patch.json");
  Simulation sim(world, SimulationDef{});
  auto controller = MakeController(ControllerDef{}, sim.world().robot, 1);
  const double half_base = 0.5 * sim.world().robot.wheel_base_m;
  int slipping_on_wet = 0, slipping_elsewhere = 0;
  SensorFrame frame;
  for (int i = 0; i < static_cast<int>(kRunSeconds * sim.world().robot.encoder_rate_hz); ++i) {
    frame = sim.Step(controller->Command(frame));
    const TruthFrame& truth = sim.truth();
    if (!truth.wheel_slipping) continue;
    const bool wet = sim.FrictionAt(truth.pose * Vec2{0.0, half_base}) < world.floor.friction ||
                     sim.FrictionAt(truth.pose * Vec2{0.0, -half_base}) < world.floor.friction;
    slipping_on_wet += wet;
    slipping_elsewhere += !wet && !truth.in_contact;
  }
  EXPECT_GT(slipping_on_wet, 0);
  EXPECT_EQ(slipping_elsewhere, 0);
}

}  // namespace
}  // namespace irslam::engine
