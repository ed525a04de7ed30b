// Specifies engine/trap_detector.h on odometry fed with hand-made encoder counts: each trap
// is reported when its definition is met, and ordinary driving reports none.
#include "engine/trap_detector.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/angle.h"

namespace irslam::engine {
namespace {

// Counts for one 10 ms interval of a twist (v, ω), rounded as an encoder would.
struct Ticker {
  worlds::RobotDef robot;
  double carry_left{0.0}, carry_right{0.0};
  void Step(TickOdometry& odometry, double v, double omega) {
    const double per_m = robot.encoder_counts_per_rev / (2.0 * kPi * robot.wheel_radius_m);
    carry_left += (v - 0.5 * omega * robot.wheel_base_m) * 0.01 * per_m;
    carry_right += (v + 0.5 * omega * robot.wheel_base_m) * 0.01 * per_m;
    const auto l = static_cast<std::int32_t>(std::trunc(carry_left));
    const auto r = static_cast<std::int32_t>(std::trunc(carry_right));
    carry_left -= l;
    carry_right -= r;
    odometry.Add(l, r);
  }
};

TEST(TrapDetectorTest, DrivingStraightAndTurningAtWallsIsNoTrap) {
  worlds::RobotDef robot;
  TickOdometry odometry(robot);
  Ticker ticker{robot};
  TrapDetector traps;
  // A 4 m × 3 m rectangle driven round three times at 0.2 m/s with 90° turns in place,
  // bumping at each corner: circuits of 14 m are longer than the 6 m of a short circuit,
  // and 4 bumps per 70 s lap are far apart.
  double t = 0.0;
  int bumps = 0;
  for (int lap = 0; lap < 3; ++lap) {
    for (double side : {4.0, 3.0, 4.0, 3.0}) {
      for (int k = 0; k < static_cast<int>(side / 0.2 * 100); ++k) {
        ticker.Step(odometry, 0.2, 0.0);
        traps.Observe(t += 0.01, odometry, false);
        ASSERT_EQ(traps.trap(), TrapDetector::Trap::kNone) << "t " << t;
      }
      traps.Observe(t += 0.01, odometry, true);
      ++bumps;
      for (int k = 0; k < static_cast<int>(0.5 * kPi / 1.0 * 100); ++k) {
        ticker.Step(odometry, 0.0, 1.0);
        traps.Observe(t += 0.01, odometry, false);
        ASSERT_EQ(traps.trap(), TrapDetector::Trap::kNone) << "t " << t;
      }
    }
  }
  EXPECT_EQ(bumps, 12);
}

TEST(TrapDetectorTest, CirclingALegIsAShortCircuit) {
  worlds::RobotDef robot;
  TickOdometry odometry(robot);
  Ticker ticker{robot};
  TrapDetector traps;
  // Radius 0.45 m at 0.12 m/s: one lap is 2.83 m (23.6 s).
  const double v = 0.12, radius = 0.45;
  double t = 0.0;
  for (int k = 0; k < 3000 && traps.trap() == TrapDetector::Trap::kNone; ++k) {
    ticker.Step(odometry, v, -v / radius);
    traps.Observe(t += 0.01, odometry, false);
  }
  ASSERT_EQ(traps.trap(), TrapDetector::Trap::kShortCircuit);
  // Closed once back within the tolerance of the start, heading the same way: at most
  // 0.2 m of the lap early.
  const double lap = 2.0 * kPi * radius;
  EXPECT_LE(traps.circuit_length_m(), lap);
  EXPECT_GE(traps.circuit_length_m(), lap - traps.def().circuit_tolerance_m);
  EXPECT_NEAR(t, traps.circuit_length_m() / v, 0.05);
}

TEST(TrapDetectorTest, BumpsInOnePlaceAreACluster) {
  worlds::RobotDef robot;
  TickOdometry odometry(robot);
  Ticker ticker{robot};
  TrapDetectorDef def;
  def.circuit_max_m = 0.5;  // going back and forth over 15 cm is also a short circuit: not here
  TrapDetector traps(def);
  // Back and forth over 0.15 m, bumping every 4 s: the 5th bump within 40 s is a cluster.
  double t = 0.0;
  int bumps = 0;
  while (traps.trap() == TrapDetector::Trap::kNone && t < 60.0) {
    for (int k = 0; k < 150; ++k) {
      ticker.Step(odometry, 0.1, 0.0);
      traps.Observe(t += 0.01, odometry, false);
    }
    traps.Observe(t += 0.01, odometry, true);
    ++bumps;
    if (traps.trap() != TrapDetector::Trap::kNone) break;
    for (int k = 0; k < 250; ++k) {
      ticker.Step(odometry, -0.06, 0.0);
      traps.Observe(t += 0.01, odometry, false);
    }
  }
  EXPECT_EQ(traps.trap(), TrapDetector::Trap::kBumpCluster);
  EXPECT_EQ(bumps, traps.def().cluster_bumps);
}

TEST(TrapDetectorTest, TurningInPlaceIsPivotingAndStandingStillIsNoProgress) {
  worlds::RobotDef robot;
  {
    TickOdometry odometry(robot);
    Ticker ticker{robot};
    TrapDetector traps;
    double t = 0.0;
    // 1 rad/s in place: 4π is turned after 12.6 s, but the window needs 30 s of history.
    while (traps.trap() == TrapDetector::Trap::kNone && t < 60.0) {
      ticker.Step(odometry, 0.0, 1.0);
      traps.Observe(t += 0.01, odometry, false);
    }
    EXPECT_EQ(traps.trap(), TrapDetector::Trap::kNoProgress);  // 8 cm in 10 s comes first
    EXPECT_NEAR(t, traps.def().stuck_window_s, 0.05);
  }
  {
    TickOdometry odometry(robot);
    Ticker ticker{robot};
    TrapDetectorDef def;
    def.stuck_displacement_m = 0.0;  // only the pivot test,
    def.circuit_max_m = 0.5;         // not the circuit test (the wiggle is a 0.63 m circuit)
    TrapDetector traps(def);
    double t = 0.0;
    while (traps.trap() == TrapDetector::Trap::kNone && t < 60.0) {
      // Wiggle round a 0.2 m circle turning 1 rad/s: never still, never getting anywhere.
      ticker.Step(odometry, 0.1, 1.0);
      traps.Observe(t += 0.01, odometry, false);
    }
    EXPECT_EQ(traps.trap(), TrapDetector::Trap::kPivoting);
    EXPECT_NEAR(t, def.pivot_window_s, 0.05);
  }
}

}  // namespace
}  // namespace irslam::engine
