// Dead reckoning from encoder counts (SPEC §5.1), as the robot's own controllers see it.
//
// Θ_{L,R} = 2π r u_{L,R} / C,  Δs = (Θ_L + Θ_R)/2,  Δθ = (Θ_R − Θ_L)/b,
// x' = x + Δs cos(θ + Δθ/2),  y' = y + Δs sin(θ + Δθ/2),  θ' = θ + Δθ.
#pragma once

#include <cmath>
#include <cstdint>

#include "core/angle.h"
#include "core/pose2.h"
#include "worlds/world.h"

namespace irslam::engine {

class TickOdometry {
 public:
  explicit TickOdometry(const worlds::RobotDef& robot)
      : metres_per_count_(2.0 * kPi * robot.wheel_radius_m / robot.encoder_counts_per_rev),
        wheel_base_m_(robot.wheel_base_m) {}

  void Add(std::int32_t ticks_left, std::int32_t ticks_right) {
    const double travel_left_m = metres_per_count_ * ticks_left;
    const double travel_right_m = metres_per_count_ * ticks_right;
    const double ds = 0.5 * (travel_left_m + travel_right_m);
    const double dtheta = (travel_right_m - travel_left_m) / wheel_base_m_;
    const double mid = pose_.theta_rad + 0.5 * dtheta;
    pose_.x += ds * std::cos(mid);
    pose_.y += ds * std::sin(mid);
    pose_.theta_rad = WrapAngle(pose_.theta_rad + dtheta);
    heading_unwrapped_rad_ += dtheta;
    distance_m_ += std::abs(ds);
  }

  const Pose2& pose() const { return pose_; }                  // odom_from_robot
  double heading_unwrapped_rad() const { return heading_unwrapped_rad_; }
  double distance_m() const { return distance_m_; }            // Σ|Δs|

 private:
  double metres_per_count_;
  double wheel_base_m_;
  Pose2 pose_{};
  double heading_unwrapped_rad_{0.0};
  double distance_m_{0.0};
};

}  // namespace irslam::engine
