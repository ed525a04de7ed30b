// Turns the robot's own sensor frames into wheel speed commands (SPEC §4 controllers).
//
// A controller sees only what a real robot has: encoder ticks (its own odometry), the IR
// readings and the bumper. It is called once per encoder interval with the latest frame;
// `ranges` is non-empty only on scan frames, so controllers keep the last scan.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/sensor_frame.h"
#include "engine/simulation.h"
#include "worlds/world.h"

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

struct ControllerDef {
  std::string kind = "wall-follow";  // "wall-follow" | "bounce" | "script"
  double follow_distance_m = 0.25;   // wall following: side beam set point
  double speed_m_s = 0.2;            // cruise speed
  std::vector<ScriptSegment> script;
};

// Throws std::invalid_argument for an unknown kind or a non-positive speed/distance.
std::unique_ptr<Controller> MakeController(const ControllerDef& def,
                                           const worlds::RobotDef& robot, std::uint64_t seed);

// Wheel speeds for a body twist: v_{L,R} = v ∓ ω·b/2, scaled down together so neither
// exceeds max speed (the turn radius is kept).
WheelCommand WheelsFromTwist(double v_m_s, double omega_rad_s, const worlds::RobotDef& robot);

}  // namespace irslam::engine
