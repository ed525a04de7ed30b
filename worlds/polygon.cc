#include "worlds/polygon.h"

#include <algorithm>
#include <cmath>

namespace irslam::worlds {
namespace {

// Orientation of c relative to the directed line a→b: +1 left, −1 right, 0 collinear
// (within a relative tolerance scaled by the segment lengths).
int Orientation(Vec2 a, Vec2 b, Vec2 c) {
  const double cross = Cross(b - a, c - a);
  const double scale = Norm(b - a) * Norm(c - a);
  if (std::abs(cross) <= 1e-12 * scale) return 0;
  return cross > 0 ? 1 : -1;
}

// For c collinear with a–b: whether c lies within the bounding box of a and b.
bool OnSegment(Vec2 a, Vec2 b, Vec2 c) {
  return std::min(a.x, b.x) - 1e-12 <= c.x && c.x <= std::max(a.x, b.x) + 1e-12 &&
         std::min(a.y, b.y) - 1e-12 <= c.y && c.y <= std::max(a.y, b.y) + 1e-12;
}

}  // namespace

double SignedArea(const std::vector<Vec2>& ring) {
  double twice_area = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    twice_area += Cross(ring[i], ring[(i + 1) % ring.size()]);
  }
  return 0.5 * twice_area;
}

bool SegmentsIntersect(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  const int o1 = Orientation(a0, a1, b0), o2 = Orientation(a0, a1, b1);
  const int o3 = Orientation(b0, b1, a0), o4 = Orientation(b0, b1, a1);
  if (o1 != o2 && o3 != o4) return true;  // proper crossing, or an endpoint on the other
  if (o1 == 0 && OnSegment(a0, a1, b0)) return true;
  if (o2 == 0 && OnSegment(a0, a1, b1)) return true;
  if (o3 == 0 && OnSegment(b0, b1, a0)) return true;
  if (o4 == 0 && OnSegment(b0, b1, a1)) return true;
  return false;
}

std::optional<std::pair<int, int>> FindSelfIntersection(const std::vector<Vec2>& points,
                                                        bool closed) {
  const int n = static_cast<int>(points.size());
  const int edges = closed ? n : n - 1;
  auto a = [&](int e) { return points[e]; };
  auto b = [&](int e) { return points[(e + 1) % n]; };
  for (int i = 0; i < edges; ++i) {
    for (int j = i + 1; j < edges; ++j) {
      const bool adjacent = (j == i + 1) || (closed && i == 0 && j == edges - 1);
      if (adjacent) {
        // Neighbours share a vertex; they are bad only when they fold back onto each other
        // (the far end of one lies on the other) or when an edge has zero length.
        const Vec2 shared = (j == i + 1) ? b(i) : a(i);
        const Vec2 far_i = (j == i + 1) ? a(i) : b(i);
        const Vec2 far_j = (j == i + 1) ? b(j) : a(j);
        if (far_i == shared || far_j == shared) return std::make_pair(i, j);
        const Vec2 di = far_i - shared, dj = far_j - shared;
        const bool collinear = std::abs(Cross(di, dj)) <= 1e-12 * Norm(di) * Norm(dj);
        if (collinear && Dot(di, dj) > 0.0) return std::make_pair(i, j);
        continue;
      }
      if (SegmentsIntersect(a(i), b(i), a(j), b(j))) return std::make_pair(i, j);
    }
  }
  return std::nullopt;
}

double DistanceToSegment(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 d = b - a;
  const double len2 = Dot(d, d);
  if (len2 == 0.0) return Distance(p, a);
  const double t = std::clamp(Dot(p - a, d) / len2, 0.0, 1.0);
  return Distance(p, a + t * d);
}

}  // namespace irslam::worlds
