// The wheel speeds a controller asks the motor drivers for, one encoder interval at a time.
#pragma once

#include "worlds/world.h"

namespace irslam::engine {

// Wheel surface speeds, m/s (positive drives forward).
struct WheelCommand {
  double left_m_s{0.0};
  double right_m_s{0.0};
};

// Wheel speeds for a body twist: v_{L,R} = v ∓ ω·b/2, scaled down together so neither
// exceeds max speed (the turn radius is kept).
WheelCommand WheelsFromTwist(double v_m_s, double omega_rad_s, const worlds::RobotDef& robot);

}  // namespace irslam::engine
