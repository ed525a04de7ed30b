// Bounce exploration: drive straight until the bumper or a close reading, back up a little,
// turn in place by a random angle (RandomStream(seed, "controller")), drive on.
#pragma once

#include <cstdint>

#include "core/random.h"
#include "engine/controller.h"
#include "engine/tick_odometry.h"

namespace irslam::engine {

class BounceController : public Controller {
 public:
  BounceController(const ControllerDef& def, const worlds::RobotDef& robot, std::uint64_t seed);
  WheelCommand Command(const SensorFrame& latest) override;

 private:
  enum class Mode { kForward, kBackUp, kTurn };
  static constexpr double kCloseRange_m = 0.18;  // a reading this close counts as an obstacle
  static constexpr double kBackUp_m = 0.05;

  ControllerDef def_;
  worlds::RobotDef robot_;
  TickOdometry odometry_;
  RandomStream random_;
  Mode mode_{Mode::kForward};
  double mode_start_distance_m_{0.0};
  double mode_start_heading_rad_{0.0};
  double mode_start_time_s_{0.0};
  double turn_rad_{0.0};
};

}  // namespace irslam::engine
