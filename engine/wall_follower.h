// Right-hand wall following from the two right-side IR beams, bumper and own odometry.
//
// With both beams on one wall, their hit points p₁ (side, ψ ≈ −90°) and p₂ (front-right,
// ψ ≈ −45°) in the robot frame give the wall's distance d and direction α relative to the
// heading; the turn rate is
//
//   ω = −k_d·(d − d_set) + k_α·α        (α > 0: the wall bends to the left ahead)
//
// A strongly left-bending or close front reading is a concave corner: turn left. Losing
// the wall is a convex corner (or a doorway): arc right around it with radius d_set + R.
// The bumper backs up and turns left. A robot that bumps repeatedly or has not moved in
// its own odometry for a while is stuck and runs a recovery: back up, turn left by a
// random angle, drive straight until it finds a wall again.
#pragma once

#include <cstdint>
#include <deque>

#include "core/random.h"
#include "engine/controller.h"
#include "engine/tick_odometry.h"

namespace irslam::engine {

class WallFollower : public Controller {
 public:
  WallFollower(const ControllerDef& def, const worlds::RobotDef& robot, std::uint64_t seed);
  WheelCommand Command(const SensorFrame& latest) override;

  enum class Mode { kSeek, kFollow, kArcRight, kBackUp, kTurnLeft };
  Mode mode() const { return mode_; }
  int recoveries() const { return recoveries_; }

 private:
  WheelCommand Follow();
  void StartBackUp(double distance_m, double turn_rad);
  bool Stuck(double time_s);

  ControllerDef def_;
  worlds::RobotDef robot_;
  TickOdometry odometry_;
  RandomStream random_;
  int side_{0}, front_{1};  // sensor indices
  RangeReading side_reading_, front_reading_;
  Mode mode_{Mode::kSeek};
  double mode_start_distance_m_{0.0};
  double mode_start_heading_rad_{0.0};
  double mode_start_time_s_{0.0};
  double turn_target_rad_{0.0};
  double turn_distance_m_{0.0};
  double omega_filtered_{0.0};
  double last_wall_time_s_{-1e9};
  bool seek_after_turn_{false};
  bool was_bumped_{false};
  std::deque<double> bump_times_s_;
  struct Sample { double time_s; Pose2 pose; };
  std::deque<Sample> history_;
  double last_recovery_s_{-1e9};
  int recoveries_{0};
};

}  // namespace irslam::engine
