#include "core/angle.h"

#include <gtest/gtest.h>

#include "core/pose2.h"

namespace irslam {
namespace {

TEST(AngleTest, WrapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(2.0 * kPi + 0.1), 0.1, 1e-12);
  EXPECT_NEAR(WrapAngle(-2.0 * kPi - 0.1), -0.1, 1e-12);
  EXPECT_DOUBLE_EQ(WrapAngle(0.3), 0.3);
}

TEST(Pose2Test, ComposeWithInverseIsIdentity) {
  const Pose2 a{1.0, -2.0, 0.7};
  const Pose2 id = a * a.Inverse();
  EXPECT_NEAR(id.x, 0.0, 1e-12);
  EXPECT_NEAR(id.y, 0.0, 1e-12);
  EXPECT_NEAR(id.theta_rad, 0.0, 1e-12);
  const Vec2 p = a * Vec2{1.0, 0.0};
  EXPECT_NEAR(p.x, 1.0 + std::cos(0.7), 1e-12);
  EXPECT_NEAR(p.y, -2.0 + std::sin(0.7), 1e-12);
}

}  // namespace
}  // namespace irslam
