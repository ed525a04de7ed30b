// The interface every controller implements and the definition a run builds one from
// (SPEC §4 controllers).
//
// A controller sees only what a real robot has: encoder ticks (its own odometry), the IR
// readings and the bumper. It is called once per encoder interval with the latest frame;
// `ranges` is non-empty only on scan frames, so controllers keep the last scan. The
// controllers themselves live in their own headers (vacuum_controller.h, wall_follower.h,
// bounce_controller.h, scripted_controller.h); make_controller.h builds one by name.
#pragma once

#include <string>
#include <vector>

#include "core/sensor_frame.h"
#include "engine/wheel_command.h"

namespace irslam::engine {

class Controller {
 public:
  virtual ~Controller() = default;
  virtual WheelCommand Command(const SensorFrame& latest) = 0;
};

// One step of a scripted run.
struct ScriptSegment {
  enum class Kind { kDrive, kTurn, kWait };
  Kind kind{Kind::kWait};
  double distance_m{0.0};  // kDrive: signed, negative drives backwards
  double angle_rad{0.0};   // kTurn: signed, counter-clockwise positive, turned in place
  double duration_s{0.0};  // kWait
};

// The robot-vacuum controller's edge-cleaning distance (vacuum_controller.h).
struct VacuumDef {
  // Side beam set point while edge cleaning: close to the wall, as a vacuum's side brush
  // wants it, but above the IR's 0.10 m minimum range with room for its 10 % noise.
  double edge_distance_m{0.12};
  // A held bumper is a contact (spiral, straight runs and edge passes turn away while it is
  // pressed, the escape's forward retrace backs off). false: the vacuum reacts to bump onsets
  // only, as it did before 3433994, and so, wedged, keeps turning its wheels against the
  // obstacle; tests/apps/consistency_test.cc drives it to put the estimator's contact slip
  // model to the test. config.json: controller.vacuum.react_to_held_bumper (no flag of its own;
  // `--set controller.vacuum.react_to_held_bumper=false`).
  bool react_to_held_bumper{true};
};

struct ControllerDef {
  // "vacuum" | "wall-follow" | "bounce" | "script". The library's default stays the wall
  // follower the estimator's loop tests were measured with; the irslam program's default
  // is "vacuum" (apps/commands.h).
  std::string kind = "wall-follow";
  double follow_distance_m = 0.25;   // wall following: side beam set point
  double speed_m_s = 0.2;            // cruise speed
  std::vector<ScriptSegment> script;
  VacuumDef vacuum;
};

}  // namespace irslam::engine
