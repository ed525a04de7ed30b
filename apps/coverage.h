// Floor coverage as users of robot vacuums measure it (SPEC §6), from ground truth: the
// reachable floor the robot's body swept, over the floor it could have reached.
//
// The reachable floor is the free space opened by the body radius R: every point within R of
// the region the centre can reach (worlds::ComputeReachableFloor), rasterised on a grid of
// 2 cm cells by the cells' centres — the region's cells and every cell within R of its
// outline. The body sweeps a cell when the cell's centre comes within R of the true centre's
// path (the path is stamped as capsules between positions 1 cm apart).
// Evaluation only: controllers never see any of this.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "apps/run_loop.h"
#include "core/vec2.h"
#include "worlds/reachable_floor.h"
#include "worlds/world.h"

namespace irslam::app {

// The cleaning time a run of the coverage sweep gets, as a real robot's grows with the
// flat: 20 simulated minutes per 25 m² of reachable floor, at least 20 minutes (a 150 m²
// flat gets 2 hours).
double CleaningTime_s(double reachable_floor_m2);

// A floor grid: cell (i, j) covers [origin + (i, j)·cell, origin + (i+1, j+1)·cell).
struct CoverageGrid {
  enum Cell : std::uint8_t { kNotFloor = 0, kUnswept = 1, kSwept = 2 };
  Vec2 origin;
  double cell_m{0.02};
  int nx{0}, ny{0};
  std::vector<std::uint8_t> cells;  // row-major, j·nx + i

  Vec2 Centre(int i, int j) const {
    return origin + Vec2{(i + 0.5) * cell_m, (j + 0.5) * cell_m};
  }
};

// Sweeps the robot's body along its true path over the reachable floor, one position at a
// time.
class CoverageTracker {
 public:
  explicit CoverageTracker(const worlds::World& world, double cell_m = 0.02);

  // The true centre is at `p` now; returns the floor swept for the first time, m².
  double Visit(Vec2 p);

  double reachable_m2() const { return reachable_cells_ * cell_area_m2_; }
  double swept_m2() const { return swept_cells_ * cell_area_m2_; }
  double fraction() const {
    return reachable_cells_ > 0 ? static_cast<double>(swept_cells_) / reachable_cells_ : 0.0;
  }
  const worlds::ReachableFloor& floor() const { return floor_; }
  const CoverageGrid& grid() const { return grid_; }

 private:
  // Calls visit(cell) for every cell whose centre lies within R of the segment a–b.
  template <typename Fn>
  void ForCellsWithin(Vec2 a, Vec2 b, Fn&& visit);
  std::int64_t StampCapsule(Vec2 a, Vec2 b);

  worlds::ReachableFloor floor_;
  CoverageGrid grid_;
  double radius_m_;
  double cell_area_m2_;
  std::int64_t reachable_cells_{0};
  std::int64_t swept_cells_{0};
  std::optional<Vec2> last_;
};

// Trap windows (issue 11, in its words: "no 60-second window with less than 0.25 m² of new
// floor while the robot is bumping or turning in place"): a 60 s window, sliding by 1 s, in
// which the body swept less than 0.25 m² of new floor while the robot was bumping (≥ 3 bump
// onsets in the window, or the bumper held for ≥ 15 s of it: a robot wedged against an
// obstacle bumps once and then presses on) or turning in place (≥ 15 s of it with the centre
// slower than 3 cm/s and the body turning faster than 0.3 rad/s). Nothing else is asked of the window: a robot
// that bounces on across a room it has finished is as trapped by this rule as one caught in
// a closet, so a controller meets it only by not bumping or pivoting where it finds no new
// floor (for the vacuum: edge cleaning along the walls, which its bumper rarely meets).
// Windows with less than 0.25 m² of new floor whatever the robot did are counted apart, as
// low-gain windows (edge cleaning over swept floor is one).
struct TrapWindowDef {
  double window_s{60.0};
  double min_new_floor_m2{0.25};
  int bumps{3};
  double pressed_s{15.0};  // bumper held this long in the window: bumping too
  double pivot_s{15.0};
  double pivot_max_speed_m_s{0.03};
  double pivot_min_turn_rad_s{0.3};
};

struct CoverageMetrics {
  double reachable_floor_m2{0.0};    // on the grid (the denominator)
  double free_floor_m2{0.0};         // the whole free piece holding the start (polygon)
  double floor_coverage_fraction{0.0};
  std::optional<double> time_to_50_s;  // first time the fraction reached 0.5
  std::optional<double> time_to_90_s;
  double bumps_per_minute{0.0};
  int trap_windows{0};               // windows that met TrapWindowDef
  int low_gain_windows{0};           // windows with less new floor than its minimum, busy or not
  double trapped_s{0.0};             // time covered by those windows (their union)
  std::optional<double> first_trap_s;  // start of the first such window
  double in_place_turning_s{0.0};    // time turning in place over the whole run
  double bumper_pressed_s{0.0};      // time with the bumper held over the whole run
};

// Coverage of a run one step at a time, in order, without keeping the steps: per second of
// the run its new floor, bump onsets, time pressed and in-place turning (a few bytes per
// second).
// Finish() gives what EvaluateCoverage gives for the steps added (EvaluateCoverage is this
// class).
class CoverageEvaluator {
 public:
  explicit CoverageEvaluator(const worlds::World& world, const TrapWindowDef& traps = {});
  void Add(const StepRecord& s);
  // `grid`, when given, receives the final grid (for the overlay).
  CoverageMetrics Finish(CoverageGrid* grid = nullptr) const;

 private:
  TrapWindowDef traps_;
  CoverageTracker tracker_;
  CoverageMetrics m_;
  // One whole second of the run. Times are whole microseconds, so that a window's sum is its
  // exact total (a sum of 60 seconds' doubles falls a hair under it at times).
  struct SecondBin {
    double new_m2{0.0};
    std::int64_t pivot_us{0};
    std::int64_t pressed_us{0};
    int bump_onsets{0};
  };
  std::vector<SecondBin> seconds_;
  bool was_bumped_{false};
  bool started_{false};
  double last_time_s_{0.0};
  Pose2 last_truth_;
};

// Coverage of a run from its true path and bumper record. `grid`, when given, receives the
// final grid (for the overlay).
CoverageMetrics EvaluateCoverage(const worlds::World& world, const std::vector<StepRecord>& steps,
                                 const TrapWindowDef& traps = {}, CoverageGrid* grid = nullptr);

}  // namespace irslam::app
