// Remembers, in the robot's own odometry frame, which floor its body has swept and where its
// beams and bumper met obstacles, so that a controller can tell new floor from floor it has
// cleaned already, and open floor from a wall, without any ground truth.
//
// A sparse grid of square cells (10 cm by default); a cell is swept once its centre has
// been inside the body's footprint (a disc of the body radius, less half a cell so that
// only cells the body certainly covered count), and an obstacle cell once an IR hit point or
// a bump's contact point fell in it. Dead reckoning drifts (centimetres per minute, more
// after collisions), so the memory is trustworthy over minutes, not hours: its users ask
// about recent sweeping (NewAreaSince) and about the neighbourhood ahead.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/vec2.h"

namespace irslam::engine {

class SweptFloorMemory {
 public:
  SweptFloorMemory(double body_radius_m, double cell_m = 0.10);

  // The body is at `position` (odometry frame) at `time_s`; returns the area it sweeps
  // there for the first time, m².
  double Sweep(double time_s, Vec2 position);

  bool Swept(Vec2 p) const;
  // Something solid was sensed at `p` (an IR hit point, a bump's contact point).
  void MarkObstacle(Vec2 p);
  bool Obstacle(Vec2 p) const;
  // Floor swept for the first time within the last `window_s`, m².
  double NewAreaSince(double time_s, double window_s) const;
  // The share of samples along the ray from `from` in direction `heading_rad`, one per cell
  // over [start_m, start_m + length_m], that are unswept floor before the first obstacle
  // (an obstacle at a quarter of the length scores at most a quarter).
  double UnsweptFractionAlong(Vec2 from, double heading_rad, double start_m, double length_m) const;
  // Everything swept so far, m².
  double total_m2() const { return static_cast<double>(cells_.size()) * cell_m_ * cell_m_; }
  // Whether the body's centre has been in the cell of `p` (floor the robot certainly drove).
  bool Visited(Vec2 p) const;

  // The way to the nearest frontier: the boundary between floor the centre has driven and
  // floor nobody has swept nor sensed anything on. Searched (Dijkstra, 8-neighbour) over
  // the cells the centre has visited — floor it drove on, so free up to the odometry's drift
  // — except cells where an obstacle has been sensed since (a bump on the way: the memory
  // is off there), with cells beside a sensed obstacle costing more, from the visited cell nearest
  // `from`. A visited cell c is at a frontier in direction u when the disc of
  // `kFrontierProbe_m` around c + `kFrontierReach_m`·u holds mostly unswept cells and no
  // obstacle, and no obstacle lies between c and it. `excluded(goal)` turns a goal down
  // (frontiers tried already). nullopt: no frontier within `max_cost_m` of path.
  struct FrontierPath {
    std::vector<Vec2> waypoints;  // cell centres from the start's cell to the goal cell
    Vec2 goal;
    double heading_rad{0.0};      // towards the unswept floor at the goal
    double length_m{0.0};
  };
  static constexpr double kFrontierReach_m = 0.30;
  static constexpr double kFrontierProbe_m = 0.16;
  std::optional<FrontierPath> PathToFrontier(Vec2 from, const std::function<bool(Vec2)>& excluded,
                                             double max_cost_m) const;

 private:
  std::uint64_t Key(std::int64_t ix, std::int64_t iy) const;

  double cell_m_;
  double footprint_m_;  // radius within which a cell centre counts as swept
  std::uint64_t KeyOf(Vec2 p) const;
  bool FrontierAt(std::int64_t ix, std::int64_t iy, double heading_rad) const;
  bool NearObstacle(std::int64_t ix, std::int64_t iy) const;

  std::unordered_set<std::uint64_t> cells_;
  std::unordered_set<std::uint64_t> obstacles_;
  std::unordered_set<std::uint64_t> visited_;  // cells the centre has been in
  struct Gain {
    double time_s;
    double area_m2;
  };
  std::deque<Gain> gains_;  // new area per Sweep call that found some, the last 10 minutes
  std::uint64_t gains_pushed_{0}, gains_popped_{0};  // gains_[k] is gain number gains_popped_ + k
  // The latest answer of NewAreaSince per window length (a controller asks for a few, every
  // step): the window's gains were numbers [first, pushed).
  struct WindowSum {
    double window_s{0.0};
    double time_s{0.0};
    std::uint64_t pushed{0};
    std::uint64_t first{0};
    double area_m2{0.0};
  };
  static constexpr std::size_t kWindowSumsKept = 4;
  mutable std::vector<WindowSum> window_sums_;
};

}  // namespace irslam::engine
