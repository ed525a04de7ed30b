#include "apps/coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/angle.h"

namespace irslam::app {
namespace {

constexpr double kStampSpacing_m = 0.01;

// Cells whose centre lies inside the polygons (even–odd over every ring), row by row.
void Rasterise(const std::vector<worlds::FloorPolygon>& polygons, CoverageGrid* grid) {
  std::vector<double> xs;
  for (int j = 0; j < grid->ny; ++j) {
    const double y = grid->origin.y + (j + 0.5) * grid->cell_m;
    xs.clear();
    auto add_ring = [&](const worlds::Ring& ring) {
      for (std::size_t k = 0; k < ring.size(); ++k) {
        const Vec2 a = ring[k], b = ring[(k + 1) % ring.size()];
        if ((a.y > y) == (b.y > y)) continue;
        xs.push_back(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
      }
    };
    for (const worlds::FloorPolygon& p : polygons) {
      add_ring(p.outer);
      for (const worlds::Ring& h : p.holes) add_ring(h);
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      // Cells with x0 ≤ centre < x1.
      const int i0 = std::max(0, static_cast<int>(std::ceil((xs[k] - grid->origin.x) / grid->cell_m - 0.5)));
      const int i1 = std::min(grid->nx, static_cast<int>(std::ceil((xs[k + 1] - grid->origin.x) / grid->cell_m - 0.5)));
      for (int i = i0; i < i1; ++i) grid->cells[static_cast<std::size_t>(j) * grid->nx + i] = CoverageGrid::kUnswept;
    }
  }
}

double SegmentDistance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = Dot(d, d);
  const double t = len2 > 0.0 ? std::clamp(Dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
  return Distance(p, a + t * d);
}

}  // namespace

double CleaningTime_s(double reachable_floor_m2) {
  return std::max(1200.0, 1200.0 * reachable_floor_m2 / 25.0);
}

template <typename Fn>
void CoverageTracker::ForCellsWithin(Vec2 a, Vec2 b, Fn&& visit) {
  const double r = radius_m_;
  const int i0 = std::max(0, static_cast<int>(std::floor((std::min(a.x, b.x) - r - grid_.origin.x) / grid_.cell_m)));
  const int i1 = std::min(grid_.nx - 1, static_cast<int>(std::floor((std::max(a.x, b.x) + r - grid_.origin.x) / grid_.cell_m)));
  const int j0 = std::max(0, static_cast<int>(std::floor((std::min(a.y, b.y) - r - grid_.origin.y) / grid_.cell_m)));
  const int j1 = std::min(grid_.ny - 1, static_cast<int>(std::floor((std::max(a.y, b.y) + r - grid_.origin.y) / grid_.cell_m)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      std::uint8_t& cell = grid_.cells[static_cast<std::size_t>(j) * grid_.nx + i];
      if (SegmentDistance(grid_.Centre(i, j), a, b) <= r) visit(cell);
    }
  }
}

CoverageTracker::CoverageTracker(const worlds::World& world, double cell_m)
    : floor_(worlds::ComputeReachableFloor(world)),
      radius_m_(world.robot.radius_m),
      cell_area_m2_(cell_m * cell_m) {
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 hi = -lo;
  for (const worlds::FloorPolygon& p : floor_.centre) {
    for (Vec2 v : p.outer) {
      lo = {std::min(lo.x, v.x), std::min(lo.y, v.y)};
      hi = {std::max(hi.x, v.x), std::max(hi.y, v.y)};
    }
  }
  grid_.cell_m = cell_m;
  if (lo.x <= hi.x) {
    const double margin = radius_m_ + 2.0 * cell_m;
    grid_.origin = {std::floor((lo.x - margin) / cell_m) * cell_m, std::floor((lo.y - margin) / cell_m) * cell_m};
    grid_.nx = static_cast<int>(std::ceil((hi.x + margin - grid_.origin.x) / cell_m));
    grid_.ny = static_cast<int>(std::ceil((hi.y + margin - grid_.origin.y) / cell_m));
  }
  grid_.cells.assign(static_cast<std::size_t>(grid_.nx) * grid_.ny, CoverageGrid::kNotFloor);
  // The opening, exactly on cell centres: the centre region itself, and every point within R
  // of its outline.
  Rasterise(floor_.centre, &grid_);
  for (const worlds::FloorPolygon& p : floor_.centre) {
    auto outline = [&](const worlds::Ring& ring) {
      for (std::size_t k = 0; k < ring.size(); ++k) {
        ForCellsWithin(ring[k], ring[(k + 1) % ring.size()], [](std::uint8_t& cell) {
          if (cell == CoverageGrid::kNotFloor) cell = CoverageGrid::kUnswept;
        });
      }
    };
    outline(p.outer);
    for (const worlds::Ring& h : p.holes) outline(h);
  }
  reachable_cells_ = std::count(grid_.cells.begin(), grid_.cells.end(), CoverageGrid::kUnswept);
}

std::int64_t CoverageTracker::StampCapsule(Vec2 a, Vec2 b) {
  std::int64_t added = 0;
  ForCellsWithin(a, b, [&added](std::uint8_t& cell) {
    if (cell != CoverageGrid::kUnswept) return;
    cell = CoverageGrid::kSwept;
    ++added;
  });
  return added;
}

double CoverageTracker::Visit(Vec2 p) {
  if (!last_) {
    last_ = p;
    const std::int64_t added = StampCapsule(p, p);
    swept_cells_ += added;
    return added * cell_area_m2_;
  }
  if (Distance(p, *last_) < kStampSpacing_m) return 0.0;
  const std::int64_t added = StampCapsule(*last_, p);
  last_ = p;
  swept_cells_ += added;
  return added * cell_area_m2_;
}

CoverageEvaluator::CoverageEvaluator(const worlds::World& world, const TrapWindowDef& traps)
    : traps_(traps), tracker_(world) {
  m_.reachable_floor_m2 = tracker_.reachable_m2();
  m_.free_floor_m2 = tracker_.floor().free_area_m2;
}

void CoverageEvaluator::Add(const StepRecord& s) {
  // Per whole second of the run: new floor, bump onsets, time pressed, in-place turning (the times are
  // increasing, so a step's second is never past the last one's: the bins only grow).
  const auto bin = static_cast<std::size_t>(std::max(0.0, std::floor(s.time_s - 1e-9)));
  if (bin >= seconds_.size()) seconds_.resize(bin + 1);
  SecondBin& second = seconds_[bin];
  second.new_m2 += tracker_.Visit(s.truth.translation());
  const double f = tracker_.fraction();
  if (!m_.time_to_50_s && f >= 0.5) m_.time_to_50_s = s.time_s;
  if (!m_.time_to_90_s && f >= 0.9) m_.time_to_90_s = s.time_s;
  if (s.bumper && !was_bumped_) ++second.bump_onsets;
  was_bumped_ = s.bumper;
  if (started_) {
    const double dt = s.time_s - last_time_s_;
    if (dt > 0.0) {
      const std::int64_t dt_us = std::llround(dt * 1e6);
      if (s.bumper) second.pressed_us += dt_us;  // held over the interval that ends with this step
      const double speed = Distance(s.truth.translation(), last_truth_.translation()) / dt;
      const double turn = std::abs(WrapAngle(s.truth.theta_rad - last_truth_.theta_rad)) / dt;
      if (speed < traps_.pivot_max_speed_m_s && turn > traps_.pivot_min_turn_rad_s) second.pivot_us += dt_us;
    }
  }
  started_ = true;
  last_time_s_ = s.time_s;
  last_truth_ = s.truth;
}

CoverageMetrics CoverageEvaluator::Finish(CoverageGrid* grid) const {
  CoverageMetrics m = m_;
  const TrapWindowDef& traps = traps_;
  const double duration_s = started_ ? last_time_s_ : 0.0;
  const auto seconds = static_cast<std::size_t>(std::ceil(duration_s)) + 1;
  std::vector<SecondBin> bins = seconds_;
  bins.resize(std::max(seconds, bins.size()));
  m.floor_coverage_fraction = tracker_.fraction();
  // The run's totals are the sums of its seconds.
  SecondBin total;
  for (const SecondBin& b : bins) {
    total.pivot_us += b.pivot_us;
    total.pressed_us += b.pressed_us;
    total.bump_onsets += b.bump_onsets;
  }
  m.bumps_per_minute = duration_s > 0.0 ? total.bump_onsets / (duration_s / 60.0) : 0.0;
  m.bumper_pressed_s = static_cast<double>(total.pressed_us) * 1e-6;
  m.in_place_turning_s = static_cast<double>(total.pivot_us) * 1e-6;

  // Sliding windows of whole seconds.
  const auto w = static_cast<std::size_t>(std::llround(traps.window_s));
  const std::int64_t pressed_us = std::llround(traps.pressed_s * 1e6);
  const std::int64_t pivot_us = std::llround(traps.pivot_s * 1e6);
  double trapped_until = -1.0;
  if (w > 0 && seconds > w) {
    SecondBin window;
    for (std::size_t k = 0; k < seconds; ++k) {
      window.new_m2 += bins[k].new_m2;
      window.pivot_us += bins[k].pivot_us;
      window.pressed_us += bins[k].pressed_us;
      window.bump_onsets += bins[k].bump_onsets;
      if (k >= w) {
        window.new_m2 -= bins[k - w].new_m2;
        window.pivot_us -= bins[k - w].pivot_us;
        window.pressed_us -= bins[k - w].pressed_us;
        window.bump_onsets -= bins[k - w].bump_onsets;
      }
      if (k + 1 < w || static_cast<double>(k + 1) > duration_s + 1e-9) continue;
      if (!(window.new_m2 < traps.min_new_floor_m2)) continue;
      ++m.low_gain_windows;
      const bool busy = window.bump_onsets >= traps.bumps || window.pressed_us >= pressed_us ||
                        window.pivot_us >= pivot_us;
      if (!busy) continue;
      const double start = static_cast<double>(k + 1 - w), end = static_cast<double>(k + 1);
      ++m.trap_windows;
      if (!m.first_trap_s) m.first_trap_s = start;
      m.trapped_s += end - std::max(start, trapped_until);
      trapped_until = end;
    }
  }
  if (grid) *grid = tracker_.grid();
  return m;
}

CoverageMetrics EvaluateCoverage(const worlds::World& world, const std::vector<StepRecord>& steps,
                                 const TrapWindowDef& traps, CoverageGrid* grid) {
  CoverageEvaluator evaluator(world, traps);
  for (const StepRecord& s : steps) evaluator.Add(s);
  return evaluator.Finish(grid);
}

}  // namespace irslam::app
