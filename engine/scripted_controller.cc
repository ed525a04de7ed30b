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

void ScriptedController::StartSegment(double time_s) {
  segment_start_ = odometry_.pose();
  segment_start_heading_rad_ = odometry_.heading_unwrapped_rad();
  segment_start_time_s_ = time_s;
  started_ = true;
}

WheelCommand ScriptedController::Command(const SensorFrame& latest) {
  odometry_.Add(latest.ticks_left, latest.ticks_right);
  const double t = latest.time_s;
  while (!done()) {
    if (!started_) StartSegment(t);
    const ScriptSegment& seg = def_.script[current_];
    double v = 0.0, omega = 0.0;
    bool finished = false;
    switch (seg.kind) {
      case ScriptSegment::Kind::kDrive: {
        // Progress along the segment's start heading.
        const Vec2 along = UnitVector(segment_start_.theta_rad);
        const double progress = Dot(odometry_.pose().translation() - segment_start_.translation(), along);
        const double remaining = seg.distance_m - progress;
        finished = std::abs(remaining) < kDriveTolerance_m ||
                   (seg.distance_m >= 0.0 ? remaining < 0.0 : remaining > 0.0);
        v = std::clamp(kApproachGain_1_s * remaining, -def_.speed_m_s, def_.speed_m_s);
        if (std::abs(v) < 0.02) v = std::copysign(0.02, remaining);
        omega = -kHeadingGain_1_s *
                (odometry_.heading_unwrapped_rad() - segment_start_heading_rad_);
        break;
      }
      case ScriptSegment::Kind::kTurn: {
        const double remaining =
            seg.angle_rad - (odometry_.heading_unwrapped_rad() - segment_start_heading_rad_);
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
      ++current_;
      started_ = false;
      continue;
    }
    return WheelsFromTwist(v, omega, robot_);
  }
  return {};
}

}  // namespace irslam::engine
