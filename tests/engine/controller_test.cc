// Controllers drive from the robot's own sensors: scripted segments tracked with odometry,
// bounce turning by seeded random angles, wall following's corner handling and recovery.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "core/angle.h"
#include "engine/make_controller.h"
#include "engine/scripted_controller.h"
#include "engine/simulation.h"
#include "engine/tick_odometry.h"
#include "engine/wall_follower.h"
#include "test_worlds.h"

namespace irslam::engine {
namespace {

using Kind = ScriptSegment::Kind;

void RunFor(Simulation& sim, Controller& c, double seconds) {
  SensorFrame frame;
  const int frames = static_cast<int>(seconds * sim.world().robot.encoder_rate_hz);
  for (int i = 0; i < frames; ++i) frame = sim.Step(c.Command(frame));
}

TEST(ControllerTest, WheelsFromTwistGivesDifferentialWheelSpeeds) {
  const worlds::RobotDef robot;
  const WheelCommand c = WheelsFromTwist(0.2, 0.5, robot);
  EXPECT_DOUBLE_EQ(c.left_m_s, 0.2 - 0.5 * 0.235 / 2.0);
  EXPECT_DOUBLE_EQ(c.right_m_s, 0.2 + 0.5 * 0.235 / 2.0);
  // Beyond top speed both wheels scale together: the turn radius is kept.
  const WheelCommand fast = WheelsFromTwist(0.5, 1.0, robot);
  EXPECT_NEAR(std::max(std::abs(fast.left_m_s), std::abs(fast.right_m_s)), robot.max_speed_m_s, 1e-12);
  EXPECT_NEAR((fast.right_m_s + fast.left_m_s) / (fast.right_m_s - fast.left_m_s) * robot.wheel_base_m / 2.0,
              0.5 / 1.0, 1e-12);
}

TEST(ControllerTest, FactoryRejectsUnknownKindAndBadNumbers) {
  const worlds::RobotDef robot;
  ControllerDef def;
  def.kind = "zigzag";
  EXPECT_THROW(MakeController(def, robot, 1), std::invalid_argument);
  def.kind = "bounce";
  def.speed_m_s = -0.1;
  EXPECT_THROW(MakeController(def, robot, 1), std::invalid_argument);
  def = ControllerDef{};
  def.follow_distance_m = 0.0;
  EXPECT_THROW(MakeController(def, robot, 1), std::invalid_argument);
  def = ControllerDef{};
  def.kind = "vacuum";
  def.vacuum.edge_distance_m = -0.1;
  EXPECT_THROW(MakeController(def, robot, 1), std::invalid_argument);
  for (const char* kind : kControllerKinds) {
    def = ControllerDef{};
    def.kind = kind;
    EXPECT_NE(MakeController(def, robot, 1), nullptr) << kind;
  }
}

TEST(ScriptedControllerTest, DrivesASquareByItsOwnOdometry) {
  // 1 m forward, 90° left, four times, on a dry floor: back at the start within 2 cm / 1°.
  Simulation sim(testing::BoxRoom(4.0, 4.0, 0.8), testing::StartingAt(Pose2{1.0, 1.0, 0.0}));
  ControllerDef def;
  def.kind = "script";
  for (int i = 0; i < 4; ++i) {
    def.script.push_back({Kind::kDrive, 1.0, 0.0, 0.0});
    def.script.push_back({Kind::kTurn, 0.0, kPi / 2.0, 0.0});
  }
  ScriptedController controller(def, sim.world().robot);
  SensorFrame frame;
  for (int i = 0; i < 6000 && !controller.done(); ++i) frame = sim.Step(controller.Command(frame));
  ASSERT_TRUE(controller.done());
  for (int i = 0; i < 100; ++i) frame = sim.Step(controller.Command(frame));
  EXPECT_NEAR(sim.truth().pose.x, 1.0, 0.02);
  EXPECT_NEAR(sim.truth().pose.y, 1.0, 0.02);
  EXPECT_NEAR(WrapAngle(sim.truth().pose.theta_rad), 0.0, DegToRad(1.0));
  EXPECT_NEAR(sim.distance_m(), 4.0, 0.03);
}

TEST(ScriptedControllerTest, WaitHoldsStillForItsDuration) {
  Simulation sim(testing::BoxRoom(4.0, 4.0, 0.8), SimulationDef{});
  ControllerDef def;
  def.kind = "script";
  def.script = {{Kind::kWait, 0.0, 0.0, 2.0}, {Kind::kDrive, 0.3, 0.0, 0.0}};
  ScriptedController controller(def, sim.world().robot);
  RunFor(sim, controller, 1.9);
  EXPECT_EQ(sim.distance_m(), 0.0);
  EXPECT_EQ(controller.current_segment(), 0u);
  RunFor(sim, controller, 4.0);
  EXPECT_TRUE(controller.done());
  EXPECT_NEAR(sim.distance_m(), 0.3, 0.01);
}

TEST(ScriptedControllerTest, DrivesBackwardsAndTurnsClockwise) {
  Simulation sim(testing::BoxRoom(4.0, 4.0, 0.8), testing::StartingAt(Pose2{2.0, 2.0, 0.0}));
  ControllerDef def;
  def.kind = "script";
  def.script = {{Kind::kDrive, -0.5, 0.0, 0.0}, {Kind::kTurn, 0.0, -kPi / 4.0, 0.0}};
  ScriptedController controller(def, sim.world().robot);
  RunFor(sim, controller, 8.0);
  ASSERT_TRUE(controller.done());
  EXPECT_NEAR(sim.truth().pose.x, 1.5, 0.01);
  EXPECT_NEAR(sim.truth().pose.y, 2.0, 0.01);
  EXPECT_NEAR(sim.truth().pose.theta_rad, -kPi / 4.0, DegToRad(1.0));
}

TEST(BounceControllerTest, BouncesOffWallsAndKeepsExploring) {
  Simulation sim(testing::BoxRoom(4.0, 3.0, 0.8), testing::WithSeed(3));
  ControllerDef def;
  def.kind = "bounce";
  auto controller = MakeController(def, sim.world().robot, 3);
  RunFor(sim, *controller, 120.0);
  EXPECT_GT(sim.bumps() + 0, 0);  // it only turns on bumper or a close reading
  EXPECT_GT(sim.distance_m(), 0.3 * 0.2 * 120.0);
  const Pose2& p = sim.truth().pose;
  EXPECT_GT(p.x, 0.15);
  EXPECT_LT(p.x, 3.85);
  EXPECT_GT(p.y, 0.15);
  EXPECT_LT(p.y, 2.85);
}

TEST(BounceControllerTest, SeedChoosesTheTurns) {
  auto run = [](std::uint64_t seed) {
    Simulation sim(testing::BoxRoom(4.0, 3.0, 0.8), testing::WithSeed(seed));
    ControllerDef def;
    def.kind = "bounce";
    auto controller = MakeController(def, sim.world().robot, seed);
    RunFor(sim, *controller, 60.0);
    return sim.truth().pose;
  };
  const Pose2 a = run(1), b = run(1), c = run(2);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.theta_rad, b.theta_rad);
  EXPECT_GT(Distance(a.translation(), c.translation()) + std::abs(WrapAngle(a.theta_rad - c.theta_rad)), 1e-3);
}

class WallFollowerSetDistanceTest : public ::testing::TestWithParam<double> {};

TEST_P(WallFollowerSetDistanceTest, HoldsTheSetDistanceAlongAStraightWall) {
  // Start parallel to the y = 0 wall 0.1 m off the set distance; after settling the mean
  // side distance over 10 s is the set point within 2 cm — at the follower's 0.25 m and at
  // the vacuum's 0.12 m edge-cleaning distance, which the same law holds.
  worlds::World w = testing::BoxRoom(12.0, 4.0, 0.8);
  const double set = GetParam();
  Simulation sim(w, testing::StartingAt(Pose2{0.8, w.robot.radius_m + set + 0.1, 0.0}));
  ControllerDef def;
  def.follow_distance_m = set;
  WallFollower follower(def, sim.world().robot, 1);
  RunFor(sim, follower, 8.0);
  double sum = 0.0;
  int n = 0;
  SensorFrame frame;
  for (int i = 0; i < 1000; ++i) {
    frame = sim.Step(follower.Command(frame));
    sum += sim.truth().pose.y - w.robot.radius_m;
    ++n;
  }
  ASSERT_LT(sim.truth().pose.x, 11.0);  // still on the straight wall
  EXPECT_NEAR(sum / n, set, 0.02);
  EXPECT_EQ(follower.mode(), WallFollower::Mode::kFollow);
}

INSTANTIATE_TEST_SUITE_P(FollowerAndEdgeCleaning, WallFollowerSetDistanceTest, ::testing::Values(0.25, 0.12));

TEST(WallFollowerTest, RecoversWhenBoxedIn) {
  // A 0.5 m × 0.45 m pocket: the robot (0.34 m) can only spin and bump. The controller
  // detects it is stuck from its own bumper/odometry and runs a recovery.
  worlds::World w = testing::BoxRoom(0.5, 0.45, 0.8);
  Simulation sim(w, SimulationDef{});
  ControllerDef def;
  WallFollower follower(def, sim.world().robot, 1);
  RunFor(sim, follower, 60.0);
  EXPECT_GT(follower.recoveries(), 0);
}

TEST(TickOdometryTest, IntegratesTheSpecMotionModel) {
  const worlds::RobotDef robot;
  TickOdometry odometry(robot);
  // Equal counts: straight; Θ = 2π·r·u/C.
  odometry.Add(1000, 1000);
  const double travel = 2.0 * kPi * robot.wheel_radius_m * 1000.0 / robot.encoder_counts_per_rev;
  EXPECT_NEAR(odometry.pose().x, travel, 1e-12);
  EXPECT_NEAR(odometry.pose().y, 0.0, 1e-12);
  // Opposite counts: turn in place by Δθ = (Θ_R − Θ_L)/b.
  odometry.Add(-100, 100);
  const double dtheta = 2.0 * 2.0 * kPi * robot.wheel_radius_m * 100.0 / robot.encoder_counts_per_rev / robot.wheel_base_m;
  EXPECT_NEAR(odometry.pose().theta_rad, dtheta, 1e-12);
  EXPECT_NEAR(odometry.pose().x, travel, 1e-12);
}

}  // namespace
}  // namespace irslam::engine
