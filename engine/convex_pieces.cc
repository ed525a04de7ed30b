#include "engine/convex_pieces.h"

#include <algorithm>
#include <cstddef>

namespace irslam::engine {
namespace {

constexpr double kAreaEps = 1e-12;

bool InTriangle(Vec2 p, Vec2 a, Vec2 b, Vec2 c) {
  // Closed triangle test for a counter-clockwise triangle.
  return Cross(b - a, p - a) >= -kAreaEps && Cross(c - b, p - b) >= -kAreaEps &&
         Cross(a - c, p - c) >= -kAreaEps;
}

bool IsConvex(const std::vector<Vec2>& poly) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n], c = poly[(i + 2) % n];
    if (Cross(b - a, c - b) < -1e-12) return false;
  }
  return true;
}

// Ear clipping of a counter-clockwise simple polygon into index triangles.
std::vector<std::vector<int>> EarClip(const std::vector<Vec2>& poly) {
  std::vector<int> remaining(poly.size());
  for (std::size_t i = 0; i < poly.size(); ++i) remaining[i] = static_cast<int>(i);
  std::vector<std::vector<int>> triangles;
  while (remaining.size() > 3) {
    const std::size_t n = remaining.size();
    bool clipped = false;
    for (std::size_t i = 0; i < n && !clipped; ++i) {
      const int ip = remaining[(i + n - 1) % n], ic = remaining[i], in = remaining[(i + 1) % n];
      const Vec2 a = poly[ip], b = poly[ic], c = poly[in];
      const double turn = Cross(b - a, c - b);
      if (turn <= kAreaEps) {
        if (std::abs(turn) <= kAreaEps) {  // collinear vertex: drop it, no area lost
          remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(i));
          clipped = true;
        }
        continue;
      }
      bool ear = true;
      for (int k : remaining) {
        if (k == ip || k == ic || k == in) continue;
        if (InTriangle(poly[k], a, b, c)) {
          ear = false;
          break;
        }
      }
      if (!ear) continue;
      triangles.push_back({ip, ic, in});
      remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) break;  // numerically degenerate remainder: nothing safe left to clip
  }
  if (remaining.size() == 3) triangles.push_back(remaining);
  return triangles;
}

// Merges pieces (index lists, counter-clockwise) across shared diagonals while convex.
void MergePieces(const std::vector<Vec2>& poly, std::vector<std::vector<int>>& pieces) {
  auto to_points = [&](const std::vector<int>& idx) {
    std::vector<Vec2> pts;
    for (int k : idx) pts.push_back(poly[k]);
    return pts;
  };
  bool merged_any = true;
  while (merged_any) {
    merged_any = false;
    for (std::size_t i = 0; i < pieces.size() && !merged_any; ++i) {
      for (std::size_t j = i + 1; j < pieces.size() && !merged_any; ++j) {
        const auto& pi = pieces[i];
        const auto& pj = pieces[j];
        for (std::size_t ei = 0; ei < pi.size() && !merged_any; ++ei) {
          const int u = pi[ei], v = pi[(ei + 1) % pi.size()];
          const auto it = std::find(pj.begin(), pj.end(), v);
          if (it == pj.end()) continue;
          const std::size_t vj = static_cast<std::size_t>(it - pj.begin());
          if (pj[(vj + 1) % pj.size()] != u) continue;
          // i walked from v round to u, then j from after u round to before v.
          std::vector<int> merged;
          for (std::size_t k = 0; k < pi.size(); ++k) merged.push_back(pi[(ei + 1 + k) % pi.size()]);
          const std::size_t uj = (vj + 1) % pj.size();
          for (std::size_t k = 1; k + 1 < pj.size(); ++k) merged.push_back(pj[(uj + k) % pj.size()]);
          if (static_cast<int>(merged.size()) > kMaxPieceVertices) continue;
          if (!IsConvex(to_points(merged))) continue;
          pieces[i] = merged;
          pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(j));
          merged_any = true;
        }
      }
    }
  }
}

// Box2D's b2PolygonShape::Set welds vertices closer than half its linear slop (2.5 mm) and
// asserts when fewer than 3 are left; 3 mm keeps clear of its float arithmetic.
constexpr double kBox2dWeldDistance_m = 0.003;

// Adds the hull of `points` unless Box2D could not take it: a sliver under ~3 mm wide (a
// joint of a nearly straight thin wall) is left out — the robot cannot enter such a gap.
void AddIfSolid(std::vector<ConvexPolygon>& out, std::vector<Vec2> points) {
  ConvexPolygon hull = ConvexHull(std::move(points));
  if (hull.size() < 3 || SignedArea(hull) <= 1e-6) return;
  std::vector<Vec2> welded;
  for (Vec2 p : hull) {
    bool near = false;
    for (Vec2 q : welded) near = near || Distance(p, q) < kBox2dWeldDistance_m;
    if (!near) welded.push_back(p);
  }
  if (welded.size() < 3 || SignedArea(ConvexHull(welded)) <= 1e-6) return;
  out.push_back(std::move(hull));
}

}  // namespace

double SignedArea(const std::vector<Vec2>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    twice += Cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return 0.5 * twice;
}

ConvexPolygon ConvexHull(std::vector<Vec2> points) {
  std::sort(points.begin(), points.end(),
            [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Vec2> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && Cross(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && Cross(hull[k - 1] - hull[k - 2], points[i - 1] - hull[k - 2]) <= 0.0) --k;
    hull[k++] = points[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

std::vector<ConvexPolygon> DecomposeSimplePolygon(const std::vector<Vec2>& polygon) {
  std::vector<Vec2> poly = polygon;
  if (poly.size() >= 2 && poly.front() == poly.back()) poly.pop_back();
  if (SignedArea(poly) < 0.0) std::reverse(poly.begin(), poly.end());
  std::vector<ConvexPolygon> out;
  if (poly.size() < 3) return out;
  if (static_cast<int>(poly.size()) <= kMaxPieceVertices && IsConvex(poly)) {
    AddIfSolid(out, poly);
    return out;
  }
  std::vector<std::vector<int>> pieces = EarClip(poly);
  MergePieces(poly, pieces);
  for (const auto& piece : pieces) {
    std::vector<Vec2> pts;
    for (int k : piece) pts.push_back(poly[k]);
    AddIfSolid(out, pts);
  }
  return out;
}

std::vector<ConvexPolygon> WallPieces(const worlds::WallDef& wall) {
  std::vector<ConvexPolygon> out;
  std::vector<Vec2> pts = wall.points;
  if (wall.closed && pts.size() >= 2 && pts.front() == pts.back()) pts.pop_back();
  const std::size_t n = pts.size();
  if (n < 2) return out;
  const double h = 0.5 * wall.thickness_m;
  const std::size_t segments = wall.closed ? n : n - 1;
  auto normal = [&](std::size_t s) {  // left unit normal of segment s
    const Vec2 d = pts[(s + 1) % n] - pts[s];
    const double len = Norm(d);
    return len > 0.0 ? Perp(d / len) : Vec2{};
  };
  for (std::size_t s = 0; s < segments; ++s) {
    const Vec2 a = pts[s], b = pts[(s + 1) % n], nl = normal(s) * h;
    AddIfSolid(out, {a + nl, a - nl, b - nl, b + nl});
  }
  // Joints at inner vertices (every vertex of a closed wall).
  for (std::size_t v = 0; v < n; ++v) {
    if (!wall.closed && (v == 0 || v == n - 1)) continue;
    const std::size_t in = (v + segments - 1) % segments, out_seg = v % segments;
    const Vec2 n1 = normal(in), n2 = normal(out_seg), p = pts[v];
    std::vector<Vec2> joint = {p + n1 * h, p - n1 * h, p + n2 * h, p - n2 * h};
    // Miter points: where the offset lines of both segments meet, on both sides (the inner
    // one lies inside both boxes). Beyond a 120° turn the miter tip would reach more than
    // 2 half-thicknesses out and the joint is left bevelled, as in worlds::ComputeSolid.
    const double cos_between = Dot(n1, n2);  // cos(turn)
    if (1.0 + cos_between >= 0.5 - 1e-12) {
      const Vec2 miter = (n1 + n2) * (h / (1.0 + cos_between));
      joint.push_back(p + miter);
      joint.push_back(p - miter);
    }
    AddIfSolid(out, joint);
  }
  return out;
}

}  // namespace irslam::engine
