#include "engine/swept_floor_memory.h"

#include <algorithm>
#include <cmath>

namespace irslam::engine {
namespace {

constexpr double kHistory_s = 600.0;

}  // namespace

SweptFloorMemory::SweptFloorMemory(double body_radius_m, double cell_m)
    : cell_m_(cell_m), footprint_m_(std::max(0.5 * cell_m, body_radius_m - 0.5 * cell_m)) {}

std::uint64_t SweptFloorMemory::Key(std::int64_t ix, std::int64_t iy) const {
  // Two's-complement 32-bit halves: cells within ±214 km of the start never collide.
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(ix)) << 32) |
         static_cast<std::uint32_t>(iy);
}

double SweptFloorMemory::Sweep(double time_s, Vec2 position) {
  const auto lo_x = static_cast<std::int64_t>(std::floor((position.x - footprint_m_) / cell_m_));
  const auto hi_x = static_cast<std::int64_t>(std::floor((position.x + footprint_m_) / cell_m_));
  const auto lo_y = static_cast<std::int64_t>(std::floor((position.y - footprint_m_) / cell_m_));
  const auto hi_y = static_cast<std::int64_t>(std::floor((position.y + footprint_m_) / cell_m_));
  int added = 0;
  for (std::int64_t ix = lo_x; ix <= hi_x; ++ix) {
    for (std::int64_t iy = lo_y; iy <= hi_y; ++iy) {
      const Vec2 c{(static_cast<double>(ix) + 0.5) * cell_m_, (static_cast<double>(iy) + 0.5) * cell_m_};
      if (Distance(c, position) > footprint_m_) continue;
      added += cells_.insert(Key(ix, iy)).second ? 1 : 0;
    }
  }
  const double area = added * cell_m_ * cell_m_;
  if (added > 0) gains_.push_back({time_s, area});
  while (!gains_.empty() && time_s - gains_.front().time_s > kHistory_s) gains_.pop_front();
  return area;
}

std::uint64_t SweptFloorMemory::KeyOf(Vec2 p) const {
  return Key(static_cast<std::int64_t>(std::floor(p.x / cell_m_)),
             static_cast<std::int64_t>(std::floor(p.y / cell_m_)));
}

bool SweptFloorMemory::Swept(Vec2 p) const { return cells_.count(KeyOf(p)) > 0; }

void SweptFloorMemory::MarkObstacle(Vec2 p) { obstacles_.insert(KeyOf(p)); }

bool SweptFloorMemory::Obstacle(Vec2 p) const { return obstacles_.count(KeyOf(p)) > 0; }

double SweptFloorMemory::NewAreaSince(double time_s, double window_s) const {
  double area = 0.0;
  for (auto it = gains_.rbegin(); it != gains_.rend() && time_s - it->time_s <= window_s; ++it) {
    area += it->area_m2;
  }
  return area;
}

double SweptFloorMemory::UnsweptFractionAlong(Vec2 from, double heading_rad, double start_m,
                                              double length_m) const {
  const Vec2 u = UnitVector(heading_rad);
  int samples = 0, unswept = 0;
  bool blocked = false;
  for (double s = start_m; s <= start_m + length_m + 1e-9; s += cell_m_) {
    ++samples;
    const Vec2 p = from + s * u;
    blocked = blocked || Obstacle(p);
    unswept += !blocked && !Swept(p) ? 1 : 0;
  }
  return samples > 0 ? static_cast<double>(unswept) / samples : 0.0;
}

}  // namespace irslam::engine
