#include "engine/wheel_command.h"

#include <algorithm>
#include <cmath>

namespace irslam::engine {

WheelCommand WheelsFromTwist(double v_m_s, double omega_rad_s, const worlds::RobotDef& robot) {
  const double half = 0.5 * robot.wheel_base_m * omega_rad_s;
  double left = v_m_s - half, right = v_m_s + half;
  const double peak = std::max(std::abs(left), std::abs(right));
  if (peak > robot.max_speed_m_s && peak > 0.0) {
    const double scale = robot.max_speed_m_s / peak;
    left *= scale;
    right *= scale;
  }
  return {left, right};
}

}  // namespace irslam::engine
