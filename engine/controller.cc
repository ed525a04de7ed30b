#include "engine/controller.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/bounce_controller.h"
#include "engine/scripted_controller.h"
#include "engine/wall_follower.h"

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

std::unique_ptr<Controller> MakeController(const ControllerDef& def,
                                           const worlds::RobotDef& robot, std::uint64_t seed) {
  if (!(def.speed_m_s > 0.0) || !std::isfinite(def.speed_m_s)) {
    throw std::invalid_argument("controller: speed_m_s: expected a positive speed in m/s");
  }
  if (def.kind == "wall-follow") {
    if (!(def.follow_distance_m > 0.0) || !std::isfinite(def.follow_distance_m)) {
      throw std::invalid_argument(
          "controller: follow_distance_m: expected a positive distance in metres");
    }
    return std::make_unique<WallFollower>(def, robot, seed);
  }
  if (def.kind == "bounce") return std::make_unique<BounceController>(def, robot, seed);
  if (def.kind == "script") return std::make_unique<ScriptedController>(def, robot);
  throw std::invalid_argument("controller: kind: expected wall-follow, bounce or script, got \"" +
                              def.kind + "\"");
}

}  // namespace irslam::engine
