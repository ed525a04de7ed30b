// Steers along a wall on the robot's right from its side and front-right IR readings: the
// tracking law that right-hand wall following and the vacuum's edge cleaning share.
//
// With both beams on one wall, their hit points p₁ (side, ψ ≈ −90°) and p₂ (front-right,
// ψ ≈ −45°) in the robot frame give the wall's distance d from the robot's centre and its
// direction α relative to the heading; the turn rate is
//
//   ω = −k_d·(d − (d_set + R)) + k_α·α        (α > 0: the wall bends to the left ahead)
//
// with d_set the side beam's set point and R the body radius. A strongly left-bending wall
// or a front-right reading closer than half its straight-wall value is a concave corner:
// turn left. Losing both beams is a convex corner (or a doorway): arc right around it with
// radius d_set + R; an arc that turns a full circle without finding anything is "lost".
// ω is low-passed (0.1 s) against the IR noise.
#pragma once

#include "core/sensor_frame.h"
#include "worlds/world.h"

namespace irslam::engine {

// The beams right-hand wall following uses: the one nearest ψ = −90° (side) and the one
// nearest ψ = −45° (front-right).
struct RightSideBeams {
  int side{0};
  int front{1};
};

// Throws std::invalid_argument when the layout has no beam within 30° of −90° or none
// within 25° of −45° (distinct from the side beam): wall following on the right needs both.
RightSideBeams FindRightSideBeams(const worlds::RobotDef& robot, const char* controller);

class WallFollowLaw {
 public:
  enum class State {
    kTrack,     // both or one beam on the wall: hold the set distance
    kCorner,    // concave corner or something close ahead: turning left
    kArcRight,  // both beams lost: arcing right around a convex corner
    kLost,      // the arc turned a full circle without finding a wall
  };
  struct Twist {
    double v_m_s{0.0};
    double omega_rad_s{0.0};
  };

  // `set_distance_m`: the side beam's set point; `speed_m_s`: cruise speed along the wall.
  WallFollowLaw(const worlds::RobotDef& robot, RightSideBeams beams, double set_distance_m,
                double speed_m_s);

  // Starts afresh: no arc in progress, the turn-rate filter at `omega_rad_s` (the rate the
  // robot is turning at under the behaviour that hands over).
  void Reset(double omega_rad_s = 0.0);

  // The twist for the latest scan (`ranges` of the last scan frame) at the robot's
  // unwrapped odometry heading. Call once per encoder interval.
  Twist Step(const std::vector<RangeReading>& ranges, double heading_unwrapped_rad);

  State state() const { return state_; }
  double set_distance_m() const { return set_m_; }

 private:
  worlds::RobotDef robot_;
  RightSideBeams beams_;
  double set_m_;
  double speed_m_s_;
  double front_too_close_m_;  // about half the front-right range along a straight wall at d_set
  State state_{State::kTrack};
  double arc_start_heading_rad_{0.0};
  double omega_filtered_{0.0};
};

}  // namespace irslam::engine
