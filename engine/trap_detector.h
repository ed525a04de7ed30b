// Tells from the robot's own odometry and bumper that it is caught: bumping again and again
// in one small place, turning in place without getting anywhere, not moving at all, or
// driving round the same short circuit (table legs, a washroom, a pocket beside a cabinet).
//
// Everything is judged in the odometry frame over short horizons (seconds to a few metres),
// where dead reckoning is good to a few centimetres, so no ground truth and no map is needed.
#pragma once

#include <deque>
#include <optional>

#include "core/pose2.h"
#include "engine/tick_odometry.h"

namespace irslam::engine {

struct TrapDetectorDef {
  // Bump cluster: this many bump onsets within the window, all within the radius of the
  // latest one (a robot cleaning a room bumps every 2–5 m of travel, spread over the room).
  int cluster_bumps{5};
  double cluster_window_s{40.0};
  double cluster_radius_m{0.8};
  // Turning in place: more than this much heading turned (Σ|Δθ|) within the window while
  // every position of the window stays within the radius.
  double pivot_turn_rad{12.566370614359172};  // 4π: two full turns
  double pivot_window_s{30.0};
  double pivot_radius_m{0.3};
  // No progress: the robot's positions over the window all lie within this distance of the
  // latest (wheels spinning against something, or wedged).
  double stuck_window_s{10.0};
  double stuck_displacement_m{0.08};
  // Short circuit: back within `circuit_tolerance_m` of a point of its own path, heading the
  // same way (within 30°), after driving between the two lengths since then.
  double circuit_min_m{1.0};
  double circuit_max_m{6.0};
  double circuit_tolerance_m{0.2};
};

class TrapDetector {
 public:
  enum class Trap { kNone, kBumpCluster, kPivoting, kNoProgress, kShortCircuit };

  explicit TrapDetector(const TrapDetectorDef& def = {}) : def_(def) {}

  // Feeds one encoder interval: the robot's odometry after it and whether a bump began.
  void Observe(double time_s, const TickOdometry& odometry, bool bump_onset);

  // The trap found by the latest Observe (kNone most of the time).
  Trap trap() const { return trap_; }
  // Length of the circuit when trap() is kShortCircuit, m.
  double circuit_length_m() const { return circuit_length_m_; }

  // Forgets everything seen so far (after an escape, or when a behaviour starts whose own
  // path must not close a circuit with the path before it).
  void Clear();
  // Forgets only the path used for circuit detection.
  void ClearPath();

  const TrapDetectorDef& def() const { return def_; }

 private:
  struct Bump {
    double time_s;
    Vec2 position;
  };
  struct Sample {
    double time_s;
    Vec2 position;
    double turned_rad;  // Σ|Δθ| since the start, for the pivot test
  };
  struct PathPoint {
    double path_m;  // odometry distance travelled
    Vec2 position;
    double heading_rad;
  };

  TrapDetectorDef def_;
  Trap trap_{Trap::kNone};
  double circuit_length_m_{0.0};
  std::deque<Bump> bumps_;
  std::deque<Sample> samples_;  // every 0.25 s, the longest window's worth
  std::deque<PathPoint> path_;  // every 5 cm of travel, circuit_max_m's worth
  double turned_rad_{0.0};
  double last_heading_rad_{0.0};
  bool have_heading_{false};
  double observed_since_s_{-1.0};
};

}  // namespace irslam::engine
