// Specifies engine/vacuum_controller.h in small rooms: it mixes its behaviours, keeps
// driving, stays in free space, escapes when boxed in, and drives with any sensor layout
// that has a side and a front-right beam.
#include "engine/vacuum_controller.h"

#include <gtest/gtest.h>

#include <cmath>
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
