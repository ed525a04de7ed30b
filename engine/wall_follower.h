// Right-hand wall following from the right-side IR beams, the bumper and own odometry, with
// trap detection.
//
// Along a wall the robot steers with WallFollowLaw (wall_follow_law.h: hold the side beam's
// set distance, turn left at concave corners, arc right around convex ones). The bumper
// backs up and turns left. With nothing in sight it drives straight until a beam finds a
// wall ("seek").
//
// Traps (TrapDetector: repeated bumps in one small place, turning in place, no progress, or
// the same short circuit driven again — the follower latched onto table legs, a small
// washroom, a pocket beside a cabinet) start an escape: back up, turn left by a random
// angle of 90°–180°, and seek a wall straight ahead for at least 1 m before following
// anything again, so that it leaves the place that caught it. The place is remembered (in
// odometry, ten minutes); where it has caught the follower twice, following a wall back to
// within 0.8 m of it, the follower turns 34°–138° (random) away from the wall and seeks the next wall from
// 1.5 m on — a detour round the legs instead of being caught there every lap. Circuits longer than 6 m are the follower's
// normal business (a room, an island of furniture it maps).
#pragma once

#include <cstdint>
#include <deque>

#include "core/random.h"
#include "engine/controller.h"
#include "engine/tick_odometry.h"
#include "engine/trap_detector.h"
#include "engine/wall_follow_law.h"

namespace irslam::engine {

class WallFollower : public Controller {
 public:
  // Throws std::invalid_argument when the robot has no side and front-right beam.
  WallFollower(const ControllerDef& def, const worlds::RobotDef& robot, std::uint64_t seed);
  WheelCommand Command(const SensorFrame& latest) override;

  enum class Mode { kSeek, kFollow, kArcRight, kBackUp, kTurnLeft };
  Mode mode() const;
  // Escapes started so far (traps detected).
  int recoveries() const { return recoveries_; }
  // Times it left a wall near a place where it had been caught before.
  int detours() const { return detours_; }
  TrapDetector::Trap last_trap() const { return last_trap_; }

 private:
  void StartBackUp(double distance_m, double turn_rad);

  ControllerDef def_;
  worlds::RobotDef robot_;
  TickOdometry odometry_;
  RandomStream random_;
  WallFollowLaw law_;
  TrapDetector traps_;
  std::vector<RangeReading> scan_;  // the latest scan
  Mode mode_{Mode::kSeek};
  double mode_start_distance_m_{0.0};
  double mode_start_heading_rad_{0.0};
  double mode_start_time_s_{0.0};
  double turn_target_rad_{0.0};
  double turn_distance_m_{0.0};
  double seek_blind_until_m_{0.0};  // odometry distance before which a seek ignores beams
  bool seek_after_turn_{false};
  bool was_bumped_{false};
  int recoveries_{0};
  int detours_{0};
  double seek_blind_m_{0.0};
  struct TrapPlace {
    double time_s;
    Vec2 position;  // odometry frame
  };
  std::deque<TrapPlace> trap_places_;
  TrapDetector::Trap last_trap_{TrapDetector::Trap::kNone};
};

}  // namespace irslam::engine
