#include "engine/bounce_controller.h"

#include <cmath>

#include "core/angle.h"

namespace irslam::engine {

BounceController::BounceController(const ControllerDef& def, const worlds::RobotDef& robot,
                                   std::uint64_t seed)
    : def_(def), robot_(robot), odometry_(robot), random_(seed, "controller") {}

WheelCommand BounceController::Command(const SensorFrame& latest) {
  odometry_.Add(latest.ticks_left, latest.ticks_right);
  const double t = latest.time_s;
  bool obstacle = latest.bumper;
  for (const RangeReading& r : latest.ranges) {
    if (r.status == RangeReading::Status::kInvalid || (r.valid() && r.range_m < kCloseRange_m)) {
      obstacle = true;
    }
  }
  double v = 0.0, omega = 0.0;
  switch (mode_) {
    case Mode::kForward:
      if (obstacle) {
        mode_ = Mode::kBackUp;
        mode_start_distance_m_ = odometry_.distance_m();
        mode_start_time_s_ = t;
      } else {
        v = def_.speed_m_s;
      }
      break;
    case Mode::kBackUp:
      v = -0.1;
      if (odometry_.distance_m() - mode_start_distance_m_ >= kBackUp_m ||
          t - mode_start_time_s_ > 2.0) {
        // A random turn of 45°..180° either way.
        const double magnitude = random_.Uniform(0.25 * kPi, kPi);
        turn_rad_ = random_.Uniform() < 0.5 ? -magnitude : magnitude;
        mode_ = Mode::kTurn;
        mode_start_heading_rad_ = odometry_.heading_unwrapped_rad();
        mode_start_time_s_ = t;
      }
      break;
    case Mode::kTurn: {
      const double remaining = turn_rad_ - (odometry_.heading_unwrapped_rad() - mode_start_heading_rad_);
      omega = std::copysign(1.0, remaining);
      if (std::abs(remaining) < 0.02 || t - mode_start_time_s_ > 8.0) mode_ = Mode::kForward;
      break;
    }
  }
  return WheelsFromTwist(v, omega, robot_);
}

}  // namespace irslam::engine
