// Kinematics of the simulated differential drive against analytic answers on a
// high-friction floor (μ = 1): straight line, constant-wheel-speed arc, turn in place.
#include <gtest/gtest.h>

#include <cmath>

#include "core/angle.h"
#include "engine/simulation.h"
#include "test_worlds.h"

namespace irslam::engine {
namespace {

constexpr double kPositionTolerance_m = 0.01;
const double kHeadingTolerance_rad = DegToRad(0.5);

// Runs `seconds` of a constant command.
void Hold(Simulation& sim, WheelCommand command, double seconds) {
  const int frames = static_cast<int>(std::lround(seconds * sim.world().robot.encoder_rate_hz));
  for (int i = 0; i < frames; ++i) sim.Step(command);
}

// Pose after time T on the arc of constant v, ω from `start`.
Pose2 AnalyticArc(const Pose2& start, double v, double omega, double t) {
  if (std::abs(omega) < 1e-12) {
    return {start.x + v * t * std::cos(start.theta_rad), start.y + v * t * std::sin(start.theta_rad),
            start.theta_rad};
  }
  const double theta = start.theta_rad + omega * t;
  const double radius = v / omega;
  return {start.x + radius * (std::sin(theta) - std::sin(start.theta_rad)),
          start.y - radius * (std::cos(theta) - std::cos(start.theta_rad)), WrapAngle(theta)};
}

// Drives (v_L, v_R) for 1 s to reach steady state, then checks the next `seconds` against
// the analytic arc v = (v_R + v_L)/2, ω = (v_R − v_L)/b.
void ExpectArc(double left_m_s, double right_m_s, double seconds) {
  Simulation sim(testing::BoxRoom(10.0, 10.0, 1.0), SimulationDef{});
  const double b = sim.world().robot.wheel_base_m;
  Hold(sim, {left_m_s, right_m_s}, 1.0);
  const Pose2 start = sim.truth().pose;
  Hold(sim, {left_m_s, right_m_s}, seconds);
  const Pose2 expected =
      AnalyticArc(start, 0.5 * (left_m_s + right_m_s), (right_m_s - left_m_s) / b, seconds);
  const Pose2& actual = sim.truth().pose;
  EXPECT_NEAR(Distance(actual.translation(), expected.translation()), 0.0, kPositionTolerance_m)
      << "actual (" << actual.x << ", " << actual.y << ") expected (" << expected.x << ", "
      << expected.y << ")";
  EXPECT_NEAR(WrapAngle(actual.theta_rad - expected.theta_rad), 0.0, kHeadingTolerance_rad);
  EXPECT_FALSE(sim.truth().in_contact);
}

TEST(KinematicsTest, StraightLineMatchesCommandedSpeed) { ExpectArc(0.2, 0.2, 4.0); }

TEST(KinematicsTest, StraightLineStaysOnItsHeading) {
  Simulation sim(testing::BoxRoom(10.0, 10.0, 1.0), SimulationDef{});
  Hold(sim, {0.25, 0.25}, 6.0);
  EXPECT_NEAR(sim.truth().pose.y, 5.0, 1e-3);
  EXPECT_NEAR(sim.truth().pose.theta_rad, 0.0, DegToRad(0.05));
  EXPECT_NEAR(sim.truth().velocity_m_s.x, 0.25, 0.25 * 0.005);
}

TEST(KinematicsTest, ArcWithConstantWheelSpeedsMatchesAnalyticArc) {
  ExpectArc(0.10, 0.20, 6.0);  // R = b/2·(v_R+v_L)/(v_R−v_L) = 0.3525 m, Δθ = 2.55 rad
}

TEST(KinematicsTest, RightHandArcMatchesAnalyticArc) { ExpectArc(0.25, 0.15, 8.0); }

TEST(KinematicsTest, TurnInPlaceRotatesAboutTheCentre) {
  ExpectArc(-0.1, 0.1, 3.0);  // ω = 0.2 / 0.235 = 0.851 rad/s, no translation
}

TEST(KinematicsTest, LargerLeftWheelVeersRightWhileTheEncodersAgree) {
  // Both drivers hold the same rotation rate ω = v/r; the left wheel rolls 1 % faster, so
  // the robot turns at (v − 1.01·v)/b while the encoders count equal rotation.
  SimulationDef def;
  def.wheel_radius_error_left = 0.01;
  Simulation sim(testing::BoxRoom(10.0, 10.0, 1.0), def);
  Hold(sim, {0.2, 0.2}, 1.0);
  const double heading0 = sim.truth().pose.theta_rad;
  long ticks_left = 0, ticks_right = 0;
  for (int i = 0; i < 1000; ++i) {
    const SensorFrame f = sim.Step({0.2, 0.2});
    ticks_left += f.ticks_left;
    ticks_right += f.ticks_right;
  }
  const double expected = (0.2 - 0.2 * 1.01) / sim.world().robot.wheel_base_m * 10.0;
  EXPECT_NEAR(WrapAngle(sim.truth().pose.theta_rad - heading0), expected, 0.05 * std::abs(expected));
  EXPECT_NEAR(ticks_left, ticks_right, 2);
}

TEST(KinematicsTest, EncodersCountTheWheelRotationWithoutLosingCounts) {
  Simulation sim(testing::BoxRoom(10.0, 10.0, 1.0), SimulationDef{});
  const auto& robot = sim.world().robot;
  long total_left = 0, total_right = 0;
  for (int i = 0; i < 500; ++i) {
    const SensorFrame f = sim.Step({0.13, -0.07});
    total_left += f.ticks_left;
    total_right += f.ticks_right;
  }
  const double counts_per_rad = robot.encoder_counts_per_rev / (2.0 * kPi);
  EXPECT_EQ(total_left, static_cast<long>(std::floor(sim.truth().wheel_angle_left_rad * counts_per_rad)));
  EXPECT_EQ(total_right, static_cast<long>(std::floor(sim.truth().wheel_angle_right_rad * counts_per_rad)));
  EXPECT_GT(total_left, 0);
  EXPECT_LT(total_right, 0);
}

}  // namespace
}  // namespace irslam::engine
