// The simulation loop: fixed steps per frame, placing the robot, the bumper's front half,
// counting bumps, and rejecting rates that do not divide.
#include <gtest/gtest.h>

#include <stdexcept>

#include "core/angle.h"
#include "engine/simulation.h"
#include "test_worlds.h"

namespace irslam::engine {
namespace {

TEST(SimulationTest, EachFrameIsOneEncoderIntervalOfPhysicsSteps) {
  Simulation sim(testing::BoxRoom(4.0, 3.0), SimulationDef{});
  SensorFrame f;
  for (int i = 0; i < 10; ++i) f = sim.Step({0.1, 0.1});
  EXPECT_EQ(sim.physics_steps(), 20);  // 200 Hz / 100 Hz
  EXPECT_EQ(sim.frames(), 10);
  EXPECT_DOUBLE_EQ(sim.time_s(), 0.1);
  EXPECT_DOUBLE_EQ(f.time_s, 0.1);
  EXPECT_DOUBLE_EQ(sim.truth().time_s, 0.1);
}

TEST(SimulationTest, RejectsRatesThatDoNotDivide) {
  EXPECT_THROW(Simulation(testing::BoxRoom(4.0, 3.0), [] { SimulationDef d; d.physics_rate_hz = 150.0; return d; }()),
               std::invalid_argument);
  worlds::World w = testing::BoxRoom(4.0, 3.0);
  w.robot.sensor_rate_hz = 30.0;
  EXPECT_THROW(Simulation(w, SimulationDef{}), std::invalid_argument);
}

TEST(SimulationTest, StartPoseComesFromTheDefinitionOrTheWorld) {
  const worlds::World w = testing::BoxRoom(4.0, 3.0);
  Simulation from_world(w, SimulationDef{});
  EXPECT_NEAR(from_world.truth().pose.x, 2.0, 1e-6);
  EXPECT_NEAR(from_world.truth().pose.y, 1.5, 1e-6);
  Simulation placed(w, testing::StartingAt(Pose2{1.0, 0.7, 0.5}));
  EXPECT_NEAR(placed.truth().pose.x, 1.0, 1e-6);
  EXPECT_NEAR(placed.truth().pose.y, 0.7, 1e-6);
  EXPECT_NEAR(placed.truth().pose.theta_rad, 0.5, 1e-6);
}

TEST(SimulationTest, ResetPlacesTheRobotAtRest) {
  Simulation sim(testing::BoxRoom(4.0, 3.0), SimulationDef{});
  for (int i = 0; i < 100; ++i) sim.Step({0.2, 0.1});
  sim.Reset({1.0, 1.0, kPi / 2.0});
  EXPECT_NEAR(sim.truth().pose.x, 1.0, 1e-6);
  EXPECT_NEAR(sim.truth().pose.theta_rad, kPi / 2.0, 1e-6);
  const SensorFrame f = sim.Step({0.0, 0.0});
  EXPECT_EQ(f.ticks_left, 0);
  EXPECT_EQ(f.ticks_right, 0);
  EXPECT_NEAR(sim.truth().pose.x, 1.0, 1e-6);
  EXPECT_NEAR(sim.truth().pose.y, 1.0, 1e-6);
}

TEST(SimulationTest, RearContactIsNotABump) {
  // Backing into the x = 0 wall: touching, but the bumper covers the front half only.
  worlds::World w = testing::BoxRoom(4.0, 3.0);
  Simulation sim(w, testing::StartingAt(Pose2{w.robot.radius_m + 0.05, 1.5, 0.0}));
  bool touched = false, bumped = false;
  for (int i = 0; i < 200; ++i) {
    const SensorFrame f = sim.Step({-0.15, -0.15});
    touched = touched || sim.truth().in_contact;
    bumped = bumped || f.bumper;
  }
  EXPECT_TRUE(touched);
  EXPECT_FALSE(bumped);
  EXPECT_EQ(sim.bumps(), 0);
}

TEST(SimulationTest, BumpsCountRisingEdgesOfTheBumper) {
  worlds::World w = testing::BoxRoom(4.0, 3.0);
  Simulation sim(w, testing::StartingAt(Pose2{4.0 - w.robot.radius_m - 0.1, 1.5, 0.0}));
  for (int push = 0; push < 3; ++push) {
    for (int i = 0; i < 100; ++i) sim.Step({0.2, 0.2});    // into the wall
    for (int i = 0; i < 100; ++i) sim.Step({-0.2, -0.2});  // back off
  }
  EXPECT_EQ(sim.bumps(), 3);
  EXPECT_FALSE(sim.Step({0.0, 0.0}).bumper);
}

TEST(SimulationTest, DistanceIsTheTruePathLength) {
  Simulation sim(testing::BoxRoom(6.0, 6.0), SimulationDef{});
  for (int i = 0; i < 300; ++i) sim.Step({0.2, 0.2});
  const double straight = Distance(sim.truth().pose.translation(), {3.0, 3.0});
  EXPECT_NEAR(sim.distance_m(), straight, 1e-6);
}

}  // namespace
}  // namespace irslam::engine
