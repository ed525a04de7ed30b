// The wheel model on its own (engine/wheel.h): speed control, implicit grip, the friction
// circle, and the encoder's count accounting.
#include <gtest/gtest.h>

#include <cmath>

#include "core/angle.h"
#include "engine/wheel.h"

namespace irslam::engine {
namespace {

constexpr double kDt_s = 0.005;

TEST(WheelTest, LiftedWheelTracksTheCommandedSpeed) {
  Wheel wheel(WheelDef{});
  WheelContact air;
  air.friction = 0.0;
  air.normal_n = 11.8;
  WheelForce f;
  for (int i = 0; i < 200; ++i) f = wheel.Step(0.2, air, kDt_s);
  EXPECT_NEAR(wheel.surface_speed_m_s(), 0.2, 1e-6);
  EXPECT_EQ(f.long_n, 0.0);
  EXPECT_EQ(f.lat_n, 0.0);
}

TEST(WheelTest, GrippingWheelHasNoSlipAndPushesWithMassTimesRampAcceleration) {
  // A point mass m at the contact: v' = v + F·dt/m. While the setpoint ramps at a, the
  // force is m·a plus the wheel's own inertia J·a/r².
  WheelDef def;
  Wheel wheel(def);
  const double m = 1.5;
  WheelContact c;
  c.friction = 0.8;
  c.normal_n = 11.8;
  c.mass_long_kg = m;
  double v = 0.0;
  for (int i = 0; i < 200; ++i) {
    c.v_long_m_s = v;
    const WheelForce f = wheel.Step(0.2, c, kDt_s);
    v += f.long_n * kDt_s / m;
    ASSERT_NEAR(wheel.surface_speed_m_s(), v, 1e-12) << "step " << i;
    ASSERT_FALSE(f.slipping);
    if (i == 10) {  // mid-ramp, after the PI has caught up with the ramp
      EXPECT_NEAR(f.long_n, (m + def.inertia_kg_m2 / (def.radius_m * def.radius_m)) *
                                def.max_surface_accel_m_s2, 0.05 * m * def.max_surface_accel_m_s2);
    }
  }
  EXPECT_NEAR(v, 0.2, 1e-4);
}

TEST(WheelTest, FrictionCircleCapsTheGroundForceAtMuTimesN) {
  Wheel wheel(WheelDef{});
  WheelContact c;
  c.friction = 0.1;
  c.normal_n = 11.8;
  c.v_lat_m_s = 0.05;  // sliding sideways too
  c.mass_long_kg = 1000.0;  // a wall: the body hardly moves
  c.mass_lat_kg = 1000.0;
  WheelForce f;
  for (int i = 0; i < 50; ++i) f = wheel.Step(0.2, c, kDt_s);
  EXPECT_TRUE(f.slipping);
  EXPECT_NEAR(std::hypot(f.long_n, f.lat_n), 0.1 * 11.8, 1e-9);
  EXPECT_LT(f.lat_n, 0.0);  // opposes the lateral velocity
  EXPECT_GT(wheel.surface_speed_m_s(), 0.1);  // the wheel spins up although the body stays
}

TEST(WheelTest, EncoderEmitsEveryCountExactlyOnce) {
  Wheel wheel(WheelDef{});
  WheelContact air;
  air.friction = 0.0;
  long total = 0;
  for (int i = 0; i < 1000; ++i) {
    wheel.Step(i < 500 ? 0.17 : -0.23, air, kDt_s);
    total += wheel.TakeTicks();
  }
  const double counts = wheel.angle_rad() * WheelDef{}.encoder_counts_per_rev / (2.0 * kPi);
  EXPECT_EQ(total, static_cast<long>(std::floor(counts)));
  EXPECT_EQ(wheel.TakeTicks(), 0);
}

}  // namespace
}  // namespace irslam::engine
