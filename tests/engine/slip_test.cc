// Wheel slip is physical (SPEC §4): the encoders count the wheel's own rotation, so they
// drift from the true motion exactly where the friction circle saturates.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/angle.h"
#include "engine/simulation.h"
#include "test_worlds.h"

namespace irslam::engine {
namespace {

constexpr double kGravity_m_s2 = 9.81;

struct Travel {
  double encoder_m{0.0};  // mean wheel travel from the encoder counts
  double true_m{0.0};     // true path length
};

// Commands a forward speed ramp of `accel_m_s2` up to `speed_m_s`, then holds it, for
// `seconds`, and compares encoder and true travel.
Travel Accelerate(double mu, double accel_m_s2, double speed_m_s, double seconds) {
  Simulation sim(testing::BoxRoom(10.0, 10.0, mu), SimulationDef{});
  const auto& robot = sim.world().robot;
  const double metres_per_count = 2.0 * kPi * robot.wheel_radius_m / robot.encoder_counts_per_rev;
  const double dt = 1.0 / robot.encoder_rate_hz;
  const int frames = static_cast<int>(std::lround(seconds / dt));
  long counts = 0;
  for (int i = 1; i <= frames; ++i) {
    const double v = std::min(speed_m_s, accel_m_s2 * dt * i);
    const SensorFrame f = sim.Step({v, v});
    counts += f.ticks_left + f.ticks_right;
  }
  return {0.5 * metres_per_count * static_cast<double>(counts), sim.distance_m()};
}

// Traction limit of the two driven wheels: a_max = μ·g·(1 − caster share).
double TractionLimit(double mu) { return mu * kGravity_m_s2 * (1.0 - worlds::RobotDef{}.caster_weight_fraction); }

TEST(SlipTest, AccelerationAboveTractionLimitSpinsTheWheelsOnAWetFloor) {
  const double mu = 0.1;
  ASSERT_GT(2.0, TractionLimit(mu));  // 2 m/s² > 0.785 m/s²
  const Travel t = Accelerate(mu, 2.0, 0.3, 1.0);
  EXPECT_GT(t.encoder_m, t.true_m + 0.01) << "encoder " << t.encoder_m << " true " << t.true_m;
}

TEST(SlipTest, SameAccelerationOnADryFloorDoesNotSlip) {
  const double mu = 0.8;
  ASSERT_LT(2.0, TractionLimit(mu));  // 2 m/s² < 6.28 m/s²
  const Travel t = Accelerate(mu, 2.0, 0.3, 1.0);
  // One encoder count is 0.44 mm of travel.
  EXPECT_NEAR(t.encoder_m, t.true_m, 0.001) << "encoder " << t.encoder_m << " true " << t.true_m;
}

TEST(SlipTest, AccelerationBelowTractionLimitGripsOnAWetFloor) {
  const double mu = 0.1;
  ASSERT_LT(0.5, TractionLimit(mu));
  const Travel t = Accelerate(mu, 0.5, 0.3, 1.5);
  EXPECT_NEAR(t.encoder_m, t.true_m, 0.001) << "encoder " << t.encoder_m << " true " << t.true_m;
}

TEST(SlipTest, WetPatchUnderTheWheelsSetsTheFriction) {
  worlds::World w = testing::BoxRoom(4.0, 3.0, 0.8);
  w.floor.patches.push_back({"wet", {{1.0, 1.0}, {2.0, 1.0}, {2.0, 2.0}, {1.0, 2.0}}, 0.1});
  Simulation sim(w, SimulationDef{});
  EXPECT_DOUBLE_EQ(sim.FrictionAt({1.5, 1.5}), 0.1);
  EXPECT_DOUBLE_EQ(sim.FrictionAt({0.5, 1.5}), 0.8);
  EXPECT_DOUBLE_EQ(sim.FrictionAt({2.5, 2.5}), 0.8);
}

TEST(SlipTest, PushingAWallSpinsTheWheelsWhileThePoseStays) {
  worlds::World w = testing::BoxRoom(4.0, 3.0, 0.8);
  const double r = w.robot.radius_m;
  SimulationDef def;
  def.start = Pose2{4.0 - r - 0.002, 1.5, 0.0};  // facing the x = 4 wall, 2 mm off it
  Simulation sim(w, def);
  const Pose2 start = sim.truth().pose;
  const auto& robot = sim.world().robot;
  const double metres_per_count = 2.0 * kPi * robot.wheel_radius_m / robot.encoder_counts_per_rev;
  long counts = 0;
  bool bumped = false;
  for (int i = 0; i < 300; ++i) {
    const SensorFrame f = sim.Step({0.2, 0.2});
    counts += f.ticks_left + f.ticks_right;
    bumped = bumped || f.bumper;
    ASSERT_LT(Distance(sim.truth().pose.translation(), start.translation()), 0.01) << "frame " << i;
  }
  EXPECT_GT(0.5 * metres_per_count * static_cast<double>(counts), 0.4);  // 3 s at ≈ 0.2 m/s
  EXPECT_TRUE(bumped);
  EXPECT_TRUE(sim.truth().in_contact);
  EXPECT_TRUE(sim.truth().wheel_slipping);
  EXPECT_EQ(sim.bumps(), 1);
  EXPECT_NEAR(WrapAngle(sim.truth().pose.theta_rad - start.theta_rad), 0.0, DegToRad(0.5));
}

TEST(SlipTest, ParkedRobotDoesNotDrift) {
  Simulation sim(testing::BoxRoom(4.0, 3.0, 0.8), SimulationDef{});
  const Pose2 start = sim.truth().pose;
  for (int i = 0; i < 6000; ++i) {  // 60 s
    const SensorFrame f = sim.Step({0.0, 0.0});
    ASSERT_EQ(f.ticks_left, 0);
    ASSERT_EQ(f.ticks_right, 0);
  }
  EXPECT_LT(Distance(sim.truth().pose.translation(), start.translation()), 1e-6);
  EXPECT_NEAR(sim.truth().pose.theta_rad, start.theta_rad, 1e-6);
  EXPECT_EQ(sim.distance_m(), 0.0);
}

TEST(SlipTest, StoppingRobotComesToRestWithoutCreep) {
  Simulation sim(testing::BoxRoom(10.0, 10.0, 0.8), SimulationDef{});
  for (int i = 0; i < 200; ++i) sim.Step({0.2, 0.15});
  for (int i = 0; i < 200; ++i) sim.Step({0.0, 0.0});
  const Pose2 rest = sim.truth().pose;
  for (int i = 0; i < 1000; ++i) sim.Step({0.0, 0.0});
  EXPECT_LT(Distance(sim.truth().pose.translation(), rest.translation()), 1e-4);
  EXPECT_LT(std::abs(WrapAngle(sim.truth().pose.theta_rad - rest.theta_rad)), 1e-4);
}

}  // namespace
}  // namespace irslam::engine
