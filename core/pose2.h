// A rigid 2-D pose (x, y, θ): `world_from_robot` maps robot-frame points to the world.
#pragma once

#include "core/angle.h"
#include "core/vec2.h"

namespace irslam {

struct Pose2 {
  double x{0.0};          // m
  double y{0.0};          // m
  double theta_rad{0.0};  // counter-clockwise from the x-axis, in (−π, π]

  Vec2 translation() const { return {x, y}; }

  // Maps a point given in this pose's frame to the parent frame.
  Vec2 operator*(Vec2 p) const {
    const double c = std::cos(theta_rad), s = std::sin(theta_rad);
    return {x + c * p.x - s * p.y, y + s * p.x + c * p.y};
  }
  // Rotates a direction (no translation).
  Vec2 Rotate(Vec2 d) const {
    const double c = std::cos(theta_rad), s = std::sin(theta_rad);
    return {c * d.x - s * d.y, s * d.x + c * d.y};
  }
  // a_from_c = a_from_b * b_from_c.
  Pose2 operator*(const Pose2& b_from_c) const {
    const Vec2 t = (*this) * b_from_c.translation();
    return {t.x, t.y, WrapAngle(theta_rad + b_from_c.theta_rad)};
  }
  Pose2 Inverse() const {
    const double c = std::cos(theta_rad), s = std::sin(theta_rad);
    return {-(c * x + s * y), -(-s * x + c * y), WrapAngle(-theta_rad)};
  }
};

}  // namespace irslam
