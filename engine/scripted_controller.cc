#include "engine/scripted_controller.h"

#include <algorithm>
#include <cmath>

#include "core/angle.h"

namespace irslam::engine {
namespace {

constexpr double kTurnRate_rad_s = 1.0;
constexpr double kHeadingGain_1_s = 4.0;     // keeps a drive segment straight
constexpr double kApproachGain_1_s = 3.0;    // slows down over the last centimetres
constexpr double kDriveTolerance_m = 0.002;
constexpr double kTurnTolerance_rad = 0.003;

}  // namespace

ScriptedController::ScriptedController(const ControllerDef& def, const worlds::RobotDef& robot)
    : def_(def), robot_(robot), odometry_(robot) {}

WheelCommand ScriptedController::Command(const SensorFrame& latest) {
  odometry_.Add(latest.ticks_left, latest.ticks_right);
  const double t = latest.time_s;
  while (!done()) {
    if (!started_) {
      segment_start_time_s_ = t;
      started_ = true;
    }
    const ScriptSegment& seg = def_.script[current_];
    double v = 0.0, omega = 0.0;
    bool finished = false;
    switch (seg.kind) {
      case ScriptSegment::Kind::kDrive: {
        // Progress along the goal heading from the previous goal position.
        const Vec2 along = UnitVector(goal_heading_rad_);
        const double progress = Dot(odometry_.pose().translation() - goal_position_, along);
        const double remaining = seg.distance_m - progress;
        finished = std::abs(remaining) < kDriveTolerance_m ||
                   (seg.distance_m >= 0.0 ? remaining < 0.0 : remaining > 0.0);
        v = std::clamp(kApproachGain_1_s * remaining, -def_.speed_m_s, def_.speed_m_s);
        if (std::abs(v) < 0.02) v = std::copysign(0.02, remaining);
        omega = -kHeadingGain_1_s * (odometry_.heading_unwrapped_rad() - goal_heading_rad_);
        break;
      }
      case ScriptSegment::Kind::kTurn: {
        const double remaining =
            goal_heading_rad_ + seg.angle_rad - odometry_.heading_unwrapped_rad();
        finished = std::abs(remaining) < kTurnTolerance_rad ||
                   (seg.angle_rad >= 0.0 ? remaining < 0.0 : remaining > 0.0);
        omega = std::clamp(kApproachGain_1_s * remaining, -kTurnRate_rad_s, kTurnRate_rad_s);
        if (std::abs(omega) < 0.1) omega = std::copysign(0.1, remaining);
        break;
      }
      case ScriptSegment::Kind::kWait:
        finished = t - segment_start_time_s_ >= seg.duration_s;
        break;
    }
    if (finished) {
      if (seg.kind == ScriptSegment::Kind::kDrive) {
        goal_position_ = goal_position_ + seg.distance_m * UnitVector(goal_heading_rad_);
      } else if (seg.kind == ScriptSegment::Kind::kTurn) {
        goal_heading_rad_ += seg.angle_rad;
      }
      ++current_;
      started_ = false;
      continue;
    }
    return WheelsFromTwist(v, omega, robot_);
  }
  return {};
}

}  // namespace irslam::engine
