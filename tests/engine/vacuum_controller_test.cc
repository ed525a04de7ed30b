// Specifies engine/vacuum_controller.h in small rooms: it mixes its behaviours, keeps
// driving, stays in free space, escapes when boxed in, and drives with any sensor layout
// that has a side and a front-right beam.
#include "engine/vacuum_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>
#include <stdexcept>

#include "core/angle.h"
#include "engine/make_controller.h"
#include "engine/simulation.h"
#include "test_worlds.h"

namespace irslam::engine {
namespace {

ControllerDef Vacuum() {
  ControllerDef def;
  def.kind = "vacuum";
  return def;
}

struct Drive {
  double distance_m{0.0};
  int bumps{0};
  double min_clearance_m{1e9};  // body centre to the room's walls
};

Drive RunFor(Simulation& sim, Controller& c, double seconds, double width_m, double height_m) {
  Drive d;
  SensorFrame frame;
  const int frames = static_cast<int>(seconds * sim.world().robot.encoder_rate_hz);
  for (int i = 0; i < frames; ++i) {
    frame = sim.Step(c.Command(frame));
    const Vec2 p = sim.truth().pose.translation();
    d.min_clearance_m = std::min({d.min_clearance_m, p.x, p.y, width_m - p.x, height_m - p.y});
  }
  d.distance_m = sim.distance_m();
  d.bumps = sim.bumps();
  return d;
}

TEST(VacuumControllerTest, MixesEdgePassesBounceRunsAndSpiralsAndKeepsDriving) {
  for (std::uint64_t seed : {1, 2, 3}) {
    Simulation sim(testing::BoxRoom(4.0, 3.0, 0.8), testing::WithSeed(seed));
    VacuumController vacuum(Vacuum(), sim.world().robot, seed);
    const Drive d = RunFor(sim, vacuum, 600.0, 4.0, 3.0);
    const VacuumController::Counters& c = vacuum.counters();
    EXPECT_GE(c.edge_passes, 5) << "seed " << seed;
    EXPECT_GE(c.bounces, 20) << "seed " << seed;
    EXPECT_GE(c.spirals, 1) << "seed " << seed;  // the start spiral at least
    EXPECT_GT(d.distance_m, 0.5 * 0.2 * 600.0) << "seed " << seed;
    // Box2D's 1 cm skin and 5 mm penetration allowance: never deeper into a wall.
    EXPECT_GT(d.min_clearance_m, sim.world().robot.radius_m - 0.01) << "seed " << seed;
  }
}

TEST(VacuumControllerTest, EscapesWhenBoxedIn) {
  // A 0.5 m × 0.45 m pocket: the robot (0.34 m) can only spin and bump.
  Simulation sim(testing::BoxRoom(0.5, 0.45, 0.8), SimulationDef{});
  VacuumController vacuum(Vacuum(), sim.world().robot, 1);
  RunFor(sim, vacuum, 60.0, 0.5, 0.45);
  EXPECT_GT(vacuum.counters().escapes, 0);
}

TEST(VacuumControllerTest, SameSeedSameDriveOtherSeedOtherDrive) {
  auto final_pose = [](std::uint64_t seed) {
    Simulation sim(testing::BoxRoom(4.0, 3.0, 0.8), testing::WithSeed(seed));
    auto c = MakeController(Vacuum(), sim.world().robot, seed);
    RunFor(sim, *c, 120.0, 4.0, 3.0);
    return sim.truth().pose;
  };
  const Pose2 a = final_pose(4), b = final_pose(4), c = final_pose(5);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.theta_rad, b.theta_rad);
  EXPECT_GT(Distance(a.translation(), c.translation()), 1e-3);
}

// Two 3 m × 3 m rooms side by side, joined by a 0.8 m doorway at the top of the wall between
// them (x = 3); the start in the west room.
worlds::World TwoRoomsWithADoor() {
  worlds::World w = testing::BoxRoom(6.0, 3.0, 0.8);
  worlds::WallDef inner;
  inner.points = {{3.0, -0.05}, {3.0, 2.2}};
  inner.thickness_m = 0.1;
  w.walls.push_back(inner);
  w.start = {1.5, 1.5, 0.0};
  return w;
}

TEST(VacuumControllerTest, DrivesOverSweptFloorToTheFrontierAndCleansTheNextRoom) {
  // When a fill stops finding new floor, the vacuum drives over floor it drove before to
  // the nearest floor its memory shows unswept. Ground truth judges it: in 15 minutes the
  // body sweeps most of both rooms (cells of 5 cm whose centre came within the body radius
  // of the true centre).
  for (std::uint64_t seed : {1, 2, 3}) {
    const worlds::World world = TwoRoomsWithADoor();
    Simulation sim(world, testing::WithSeed(seed));
    VacuumController vacuum(Vacuum(), sim.world().robot, seed);
    constexpr double kCell = 0.05;
    std::vector<char> swept(120 * 60, 0);
    SensorFrame frame;
    const double r = sim.world().robot.radius_m;
    const int frames = static_cast<int>(900.0 * sim.world().robot.encoder_rate_hz);
    for (int i = 0; i < frames; ++i) {
      frame = sim.Step(vacuum.Command(frame));
      if (i % 5) continue;
      const Vec2 p = sim.truth().pose.translation();
      for (int ix = std::max(0, static_cast<int>((p.x - r) / kCell)); ix < 120 && ix * kCell <= p.x + r; ++ix) {
        for (int iy = std::max(0, static_cast<int>((p.y - r) / kCell)); iy < 60 && iy * kCell <= p.y + r; ++iy) {
          if (Distance({(ix + 0.5) * kCell, (iy + 0.5) * kCell}, p) <= r) swept[iy * 120 + ix] = 1;
        }
      }
    }
    int west = 0, east = 0;
    for (int iy = 0; iy < 60; ++iy) {
      for (int ix = 0; ix < 120; ++ix) {
        if (!swept[iy * 120 + ix]) continue;
        ((ix + 0.5) * kCell < 3.0 ? west : east) += 1;
      }
    }
    // Each room's floor: 2.95 m × 3 m of free space, the wall's half thickness off.
    const double room_m2 = 2.95 * 3.0;
    EXPECT_GE(vacuum.counters().seeks_reached, 3) << "seed " << seed;
    EXPECT_GE(west * kCell * kCell, 0.7 * room_m2) << "seed " << seed;
    EXPECT_GE(east * kCell * kCell, 0.7 * room_m2) << "seed " << seed;
  }
}

TEST(VacuumControllerTest, RefusesALayoutWithoutRightSideBeams) {
  worlds::RobotDef robot;
  robot.sensors = worlds::DefaultSensors(robot.radius_m);
  for (worlds::IrSensorDef& s : robot.sensors) s.robot_from_sensor.theta_rad *= -1.0;  // mirrored: left side
  EXPECT_THROW(VacuumController(Vacuum(), robot, 1), std::invalid_argument);
}

TEST(VacuumControllerTest, AForwardBeamOfAThirdSensorSparesBumps) {
  // The default pair plus one beam straight ahead (ψ = 0, on the rim): the vacuum turns
  // before it touches a wall in front, so it bumps much less, over the same seeds.
  int bumps_two = 0, bumps_three = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    for (bool third : {false, true}) {
      worlds::World w = testing::BoxRoom(4.0, 3.0, 0.8);
      if (third) {
        worlds::IrSensorDef front;
        front.robot_from_sensor = {w.robot.radius_m, 0.0, 0.0};
        w.robot.sensors.push_back(front);
      }
      Simulation sim(w, testing::WithSeed(seed));
      VacuumController vacuum(Vacuum(), sim.world().robot, seed);
      const Drive d = RunFor(sim, vacuum, 600.0, 4.0, 3.0);
      (third ? bumps_three : bumps_two) += d.bumps;
      EXPECT_GT(d.distance_m, 0.5 * 0.2 * 600.0);
    }
  }
  EXPECT_LT(bumps_three, 0.6 * bumps_two) << bumps_two << " bumps with two beams";
}

}  // namespace
}  // namespace irslam::engine
