#include "engine/swept_floor_memory.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <unordered_map>

#include "core/angle.h"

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
  visited_.insert(KeyOf(position));
  int added = 0;
  for (std::int64_t ix = lo_x; ix <= hi_x; ++ix) {
    for (std::int64_t iy = lo_y; iy <= hi_y; ++iy) {
      const Vec2 c{(static_cast<double>(ix) + 0.5) * cell_m_, (static_cast<double>(iy) + 0.5) * cell_m_};
      if (Distance(c, position) > footprint_m_) continue;
      added += cells_.insert(Key(ix, iy)).second ? 1 : 0;
    }
  }
  const double area = added * cell_m_ * cell_m_;
  if (added > 0) {
    gains_.push_back({time_s, area});
    ++gains_pushed_;
  }
  while (!gains_.empty() && time_s - gains_.front().time_s > kHistory_s) {
    gains_.pop_front();
    ++gains_popped_;
  }
  return area;
}

std::uint64_t SweptFloorMemory::KeyOf(Vec2 p) const {
  return Key(static_cast<std::int64_t>(std::floor(p.x / cell_m_)),
             static_cast<std::int64_t>(std::floor(p.y / cell_m_)));
}

bool SweptFloorMemory::Visited(Vec2 p) const { return visited_.count(KeyOf(p)) > 0; }

bool SweptFloorMemory::Swept(Vec2 p) const { return cells_.count(KeyOf(p)) > 0; }

void SweptFloorMemory::MarkObstacle(Vec2 p) { obstacles_.insert(KeyOf(p)); }

bool SweptFloorMemory::Obstacle(Vec2 p) const { return obstacles_.count(KeyOf(p)) > 0; }

double SweptFloorMemory::NewAreaSince(double time_s, double window_s) const {
  // The window holds a suffix of gains_. Asked again later for the same window with no gain
  // added and the suffix's oldest gain still inside, the suffix — and so its sum, added
  // newest first — is the same: the answer is the one kept, bit for bit.
  WindowSum* kept = nullptr;
  for (WindowSum& w : window_sums_) {
    if (w.window_s == window_s) kept = &w;
  }
  if (kept != nullptr && kept->pushed == gains_pushed_ && time_s >= kept->time_s &&
      kept->first >= gains_popped_ &&
      (kept->first == gains_pushed_ ||
       time_s - gains_[static_cast<std::size_t>(kept->first - gains_popped_)].time_s <= window_s)) {
    kept->time_s = time_s;
    return kept->area_m2;
  }
  double area = 0.0;
  std::uint64_t first = gains_pushed_;
  for (auto it = gains_.rbegin(); it != gains_.rend() && time_s - it->time_s <= window_s; ++it) {
    area += it->area_m2;
    --first;
  }
  if (kept == nullptr) {
    if (window_sums_.size() >= kWindowSumsKept) window_sums_.erase(window_sums_.begin());
    window_sums_.push_back({});
    kept = &window_sums_.back();
  }
  *kept = {window_s, time_s, gains_pushed_, first, area};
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

bool SweptFloorMemory::NearObstacle(std::int64_t ix, std::int64_t iy) const {
  for (std::int64_t dx = -2; dx <= 2; ++dx) {
    for (std::int64_t dy = -2; dy <= 2; ++dy) {
      if (obstacles_.count(Key(ix + dx, iy + dy))) return true;
    }
  }
  return false;
}

bool SweptFloorMemory::FrontierAt(std::int64_t ix, std::int64_t iy, double heading_rad) const {
  const Vec2 c{(static_cast<double>(ix) + 0.5) * cell_m_, (static_cast<double>(iy) + 0.5) * cell_m_};
  const Vec2 u = UnitVector(heading_rad);
  const Vec2 q = c + kFrontierReach_m * u;
  if (Swept(q) || Obstacle(q)) return false;  // quick refusal
  // Nothing sensed on the way there and a little beyond.
  for (double s = 0.05; s <= kFrontierReach_m + kFrontierProbe_m + 1e-9; s += 0.05) {
    if (Obstacle(c + s * u)) return false;
  }
  const double clear = kFrontierProbe_m + 0.05;
  const auto lo_x = static_cast<std::int64_t>(std::floor((q.x - clear) / cell_m_));
  const auto hi_x = static_cast<std::int64_t>(std::floor((q.x + clear) / cell_m_));
  const auto lo_y = static_cast<std::int64_t>(std::floor((q.y - clear) / cell_m_));
  const auto hi_y = static_cast<std::int64_t>(std::floor((q.y + clear) / cell_m_));
  int in_disc = 0, unswept = 0;
  for (std::int64_t jx = lo_x; jx <= hi_x; ++jx) {
    for (std::int64_t jy = lo_y; jy <= hi_y; ++jy) {
      const Vec2 d{(static_cast<double>(jx) + 0.5) * cell_m_, (static_cast<double>(jy) + 0.5) * cell_m_};
      const double r = Distance(d, q);
      if (r > clear) continue;
      const std::uint64_t key = Key(jx, jy);
      if (obstacles_.count(key)) return false;
      if (r > kFrontierProbe_m) continue;
      ++in_disc;
      unswept += cells_.count(key) ? 0 : 1;
    }
  }
  return in_disc > 0 && unswept * 10 >= in_disc * 7;
}

std::optional<SweptFloorMemory::FrontierPath> SweptFloorMemory::PathToFrontier(
    Vec2 from, const std::function<bool(Vec2)>& excluded, double max_cost_m) const {
  const auto sx = static_cast<std::int64_t>(std::floor(from.x / cell_m_));
  const auto sy = static_cast<std::int64_t>(std::floor(from.y / cell_m_));
  const auto ix_of = [](std::uint64_t k) { return static_cast<std::int64_t>(static_cast<std::int32_t>(k >> 32)); };
  const auto iy_of = [](std::uint64_t k) {
    return static_cast<std::int64_t>(static_cast<std::int32_t>(k & 0xffffffffu));
  };
  const auto centre = [&](std::uint64_t k) {
    return Vec2{(static_cast<double>(ix_of(k)) + 0.5) * cell_m_, (static_cast<double>(iy_of(k)) + 0.5) * cell_m_};
  };
  // The start: the own cell, or the nearest visited one around it.
  std::uint64_t start = Key(sx, sy);
  if (!visited_.count(start)) {
    double best = 1e18;
    bool found = false;
    for (std::int64_t dx = -2; dx <= 2; ++dx) {
      for (std::int64_t dy = -2; dy <= 2; ++dy) {
        const std::uint64_t k = Key(sx + dx, sy + dy);
        const double d = Distance(centre(k), from);
        if (visited_.count(k) && d < best) {
          best = d;
          start = k;
          found = true;
        }
      }
    }
    if (!found) return std::nullopt;
  }
  constexpr int kDirections = 16;
  using Item = std::pair<double, std::uint64_t>;  // ties broken by key: deterministic
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  std::unordered_map<std::uint64_t, std::pair<double, std::uint64_t>> best;  // cost, parent
  best[start] = {0.0, start};
  open.push({0.0, start});
  while (!open.empty()) {
    const auto [cost, key] = open.top();
    open.pop();
    if (cost > best[key].first) continue;
    if (cost > max_cost_m) break;
    const std::int64_t ix = ix_of(key), iy = iy_of(key);
    const Vec2 c = centre(key);
    for (int d = 0; d < kDirections; ++d) {
      const double heading = 2.0 * kPi * d / kDirections;
      if (!FrontierAt(ix, iy, heading)) continue;
      const Vec2 goal = c + kFrontierReach_m * UnitVector(heading);
      if (excluded && excluded(goal)) continue;
      FrontierPath path;
      path.goal = c;
      path.heading_rad = heading;
      path.length_m = cost;
      for (std::uint64_t k = key;; k = best[k].second) {
        path.waypoints.push_back(centre(k));
        if (k == start) break;
      }
      std::reverse(path.waypoints.begin(), path.waypoints.end());
      return path;
    }
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        if (dx == 0 && dy == 0) continue;
        const std::uint64_t next = Key(ix + dx, iy + dy);
        if (!visited_.count(next) || obstacles_.count(next)) continue;  // driven, and nothing met there since
        const double step = (dx != 0 && dy != 0 ? 1.41421356 : 1.0) * cell_m_;
        const double c_next = cost + step * (NearObstacle(ix + dx, iy + dy) ? 4.0 : 1.0);
        auto it = best.find(next);
        if (it != best.end() && it->second.first <= c_next) continue;
        best[next] = {c_next, key};
        open.push({c_next, next});
      }
    }
  }
  return std::nullopt;
}

}  // namespace irslam::engine
