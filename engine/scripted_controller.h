// Plays a list of segments (drive d metres, turn α in place, wait t seconds), each tracked
// with the robot's own odometry; stops when the list is done.
#pragma once

#include <cstddef>
#include <vector>

#include "engine/controller.h"
#include "engine/tick_odometry.h"

namespace irslam::engine {

class ScriptedController : public Controller {
 public:
  ScriptedController(const ControllerDef& def, const worlds::RobotDef& robot);
  WheelCommand Command(const SensorFrame& latest) override;

  bool done() const { return current_ >= def_.script.size(); }
  std::size_t current_segment() const { return current_; }

 private:

  ControllerDef def_;
  worlds::RobotDef robot_;
  TickOdometry odometry_;
  std::size_t current_{0};
  bool started_{false};
  // Targets chain from segment to segment (not from where the last one happened to stop),
  // so a small overshoot at the end of one segment does not accumulate.
  Vec2 goal_position_{};               // odometry frame
  double goal_heading_rad_{0.0};       // unwrapped
  double segment_start_time_s_{0.0};
};

}  // namespace irslam::engine
