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
  void StartSegment(double time_s);

  ControllerDef def_;
  worlds::RobotDef robot_;
  TickOdometry odometry_;
  std::size_t current_{0};
  bool started_{false};
  Pose2 segment_start_{};
  double segment_start_heading_rad_{0.0};
  double segment_start_time_s_{0.0};
};

}  // namespace irslam::engine
