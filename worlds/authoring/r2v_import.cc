#include "worlds/authoring/r2v_import.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>
#include <string_view>

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/linestring.hpp>

#include "core/angle.h"
#include "core/bounded_read.h"
#include "worlds/true_map.h"
#include "worlds/world_limits.h"
#include "worlds/world_loader.h"

namespace irslam::worlds {
namespace {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;  // clockwise, closed
using BgMulti = bg::model::multi_polygon<BgPolygon>;
using BgLine = bg::model::linestring<BgPoint>;

// Icons that are real, solid fixtures a vacuum robot drives around. `special` is left out:
// its box often covers a whole utility space rather than one object.
// Plans are a few KB with under 200 lines; these bound what any plan can cost.
constexpr std::size_t kMaxPlanBytes = 4u << 20;
constexpr std::size_t kMaxPlanElements = 10000;
constexpr double kMaxPixel = 1.0e6;  // |x|, |y| in pixels: raster images are < 10⁴ px wide
// A fixture icon larger than this on a side is not a fixture (a bathtub is under 2 m).
constexpr double kMaxFixtureSide_m = 4.0;

constexpr std::string_view kFixtureCategories[] = {"bathtub", "toilet", "washing_basin",
                                                   "cooking_counter"};

std::string Quoted(std::string_view s) { return "\"" + std::string(s) + "\""; }

std::string FormatM(double v) {
  std::ostringstream out;
  out.precision(3);
  out << std::fixed << v;
  return out.str();
}

bool IsFixture(std::string_view category) {
  return std::find(std::begin(kFixtureCategories), std::end(kFixtureCategories), category) !=
         std::end(kFixtureCategories);
}

bool IsCategoryName(std::string_view s) {
  if (s.empty()) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// ---------------------------------------------------------------------------------------
// Small 2-D helpers.

double PointSegmentDistance(Vec2 p, Vec2 a, Vec2 b, double* t_out = nullptr) {
  const Vec2 d = b - a;
  const double len2 = Dot(d, d);
  double t = len2 > 0.0 ? Dot(p - a, d) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  if (t_out) *t_out = t;
  return Distance(p, a + t * d);
}

BgPoint ToBg(Vec2 v) { return {v.x, v.y}; }

// The box around segment a→b, half-width h, extended by ext_a / ext_b beyond the ends.
BgPolygon SegmentBox(Vec2 a, Vec2 b, double h, double ext_a, double ext_b) {
  const Vec2 d = (b - a) / Distance(a, b);
  const Vec2 n = Perp(d);
  const Vec2 a2 = a - ext_a * d, b2 = b + ext_b * d;
  BgPolygon poly;
  for (Vec2 p : {a2 - h * n, a2 + h * n, b2 + h * n, b2 - h * n, a2 - h * n}) {
    poly.outer().push_back(ToBg(p));
  }
  bg::correct(poly);
  return poly;
}

BgMulti UnionAll(const std::vector<BgPolygon>& pieces) {
  BgMulti acc;
  for (const BgPolygon& piece : pieces) {
    BgMulti next;
    bg::union_(acc, piece, next);
    acc = std::move(next);
  }
  return acc;
}

// ---------------------------------------------------------------------------------------
// Step 1: snapping in pixels.

// Merges values closer than tol into clusters of span ≤ tol; every value is replaced by its
// cluster's representative: the most frequent "preferred" value (wall coordinates), else
// the most frequent value; ties go to the smaller value. Deterministic.
void SnapAxis(std::vector<double*>& values, const std::vector<bool>& preferred, double tol) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t i, std::size_t j) { return *values[i] < *values[j]; });
  std::size_t begin = 0;
  while (begin < order.size()) {
    const double first = *values[order[begin]];
    std::size_t end = begin;
    while (end < order.size() && *values[order[end]] - first <= tol) ++end;
    std::map<double, std::pair<int, int>> counts;  // value → (preferred count, count)
    for (std::size_t k = begin; k < end; ++k) {
      auto& c = counts[*values[order[k]]];
      if (preferred[order[k]]) ++c.first;
      ++c.second;
    }
    double best = first;
    std::pair<int, int> best_count{-1, -1};
    for (const auto& [value, c] : counts) {
      if (c > best_count) {
        best_count = c;
        best = value;
      }
    }
    for (std::size_t k = begin; k < end; ++k) *values[order[k]] = best;
    begin = end;
  }
}

struct Seg {
  Vec2 a, b;
};

// Moves wall endpoints within tol of another wall's endpoint onto it, and loose endpoints
// (meeting no other endpoint) within 2·tol of another wall onto that wall — along their own
// direction when the lines cross nearby, else by projection. Loose ends are given the wider
// tolerance because a wall that stops a few pixels short of another is a drawing slip (a
// gap the robot could never pass), and leaving it open would join a room to the outside.
void SnapEndpoints(std::vector<Seg>& walls, double tol) {
  const double loose_tol = 2.0 * tol;
  const int n = static_cast<int>(walls.size());
  auto end_ref = [&](int k) -> Vec2& { return k % 2 == 0 ? walls[k / 2].a : walls[k / 2].b; };
  // Endpoint to endpoint: each endpoint takes the first (lowest index) endpoint within tol.
  for (int k = 0; k < 2 * n; ++k) {
    for (int j = 0; j < k; ++j) {
      if (j / 2 == k / 2) continue;
      if (Distance(end_ref(j), end_ref(k)) <= tol) {
        end_ref(k) = end_ref(j);
        break;
      }
    }
  }
  // Loose endpoint to a crossing wall: moved along its own direction to the crossing, so
  // that the wall keeps its direction (a parallel neighbour is never snapped to — that
  // would tilt the wall; the per-axis snapping already merged small parallel offsets).
  for (int k = 0; k < 2 * n; ++k) {
    Vec2& p = end_ref(k);
    bool shared = false;
    for (int j = 0; j < 2 * n && !shared; ++j) {
      shared = j / 2 != k / 2 && end_ref(j) == p;
    }
    if (shared) continue;
    const Seg& own = walls[k / 2];
    const Vec2 other = k % 2 == 0 ? own.b : own.a;
    const Vec2 d1 = p - other;
    if (Norm(d1) <= 0.0) continue;
    int best = -1;
    double best_d = loose_tol;
    for (int w = 0; w < n; ++w) {
      if (w == k / 2) continue;
      const Vec2 d2 = walls[w].b - walls[w].a;
      if (std::abs(Cross(d1, d2)) < 0.17 * Norm(d1) * Norm(d2)) continue;  // within 10°
      const double d = PointSegmentDistance(p, walls[w].a, walls[w].b);
      if (d <= best_d && d > 0.0) {
        best_d = d;
        best = w;
      }
    }
    if (best < 0) continue;
    const Vec2 d2 = walls[best].b - walls[best].a;
    // Intersection of the own line (other + s·d1) with the other wall's line.
    const double s = Cross(walls[best].a - other, d2) / Cross(d1, d2);
    const Vec2 x = other + s * d1;
    Seg& w = walls[best];
    const double t_on = Dot(x - w.a, d2) / Dot(d2, d2);  // where the crossing lies on w
    if (Distance(x, p) > 1e-9) {
      if (Distance(x, p) <= 2.0 * loose_tol) p = x;
    } else if (t_on < 0.0 || t_on > 1.0) {
      // p already lies on the other wall's line, just beyond its end: extend that wall.
      (Distance(w.a, p) < Distance(w.b, p) ? w.a : w.b) = p;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Step 3: merging collinear pieces (metres).

struct Line {
  Vec2 origin;  // a point on the line
  Vec2 dir;     // unit direction
  // Interval pieces along the line: parameter t (m) and the exact endpoint it came from.
  struct Piece {
    double t0, t1;
    Vec2 p0, p1;
  };
  std::vector<Piece> pieces;
};

double Param(const Line& line, Vec2 p) { return Dot(p - line.origin, line.dir); }
double LineDistance(const Line& line, Vec2 p) { return std::abs(Cross(line.dir, p - line.origin)); }

std::vector<Line> MergeCollinear(const std::vector<Seg>& walls, double on_line_tol,
                                 double join_gap) {
  std::vector<Line> lines;
  for (const Seg& w : walls) {
    Vec2 dir = (w.b - w.a) / Distance(w.a, w.b);
    Line* host = nullptr;
    for (Line& line : lines) {
      if (std::abs(Cross(line.dir, dir)) < 0.02 && LineDistance(line, w.a) <= on_line_tol &&
          LineDistance(line, w.b) <= on_line_tol) {
        host = &line;
        break;
      }
    }
    if (!host) {
      // Canonical direction: +x, or +y for vertical lines.
      if (dir.x < -1e-12 || (std::abs(dir.x) <= 1e-12 && dir.y < 0.0)) dir = -dir;
      lines.push_back(Line{w.a, dir, {}});
      host = &lines.back();
    }
    double t0 = Param(*host, w.a), t1 = Param(*host, w.b);
    Vec2 p0 = w.a, p1 = w.b;
    if (t0 > t1) {
      std::swap(t0, t1);
      std::swap(p0, p1);
    }
    host->pieces.push_back({t0, t1, p0, p1});
  }
  for (Line& line : lines) {
    std::sort(line.pieces.begin(), line.pieces.end(),
              [](const Line::Piece& u, const Line::Piece& v) { return u.t0 < v.t0; });
    std::vector<Line::Piece> merged;
    for (const Line::Piece& piece : line.pieces) {
      if (!merged.empty() && piece.t0 <= merged.back().t1 + join_gap) {
        if (piece.t1 > merged.back().t1) {
          merged.back().t1 = piece.t1;
          merged.back().p1 = piece.p1;
        }
      } else {
        merged.push_back(piece);
      }
    }
    line.pieces = std::move(merged);
  }
  return lines;
}

// ---------------------------------------------------------------------------------------
// Step 4: faces of the wall graph.

struct Faces {
  BgMulti solid;                  // union of the thick walls
  std::vector<BgPolygon> faces;   // each hole of the union, as a polygon
  std::vector<double> area_m2;
};

Faces ComputeFaces(const std::vector<Seg>& walls, double half_thickness) {
  std::vector<BgPolygon> boxes;
  for (const Seg& w : walls) {
    boxes.push_back(SegmentBox(w.a, w.b, half_thickness, half_thickness, half_thickness));
  }
  Faces faces;
  faces.solid = UnionAll(boxes);
  for (const BgPolygon& piece : faces.solid) {
    for (const auto& hole : piece.inners()) {
      BgPolygon face;
      face.outer().assign(hole.begin(), hole.end());
      bg::correct(face);
      faces.area_m2.push_back(bg::area(face));
      faces.faces.push_back(std::move(face));
    }
  }
  return faces;
}

constexpr int kOutside = -1;
constexpr int kInSolid = -2;

int FaceOf(const Faces& faces, Vec2 p) {
  const BgPoint q = ToBg(p);
  for (const BgPolygon& piece : faces.solid) {
    if (bg::covered_by(q, piece)) return kInSolid;
  }
  for (std::size_t i = 0; i < faces.faces.size(); ++i) {
    if (bg::within(q, faces.faces[i])) return static_cast<int>(i);
  }
  return kOutside;
}

// The face holding a label box: its centre, else the first corner not inside a wall.
int FaceOfBox(const Faces& faces, Vec2 a, Vec2 b) {
  for (Vec2 p : {0.5 * (a + b), a, b, Vec2{a.x, b.y}, Vec2{b.x, a.y}}) {
    const int f = FaceOf(faces, p);
    if (f != kInSolid) return f;
  }
  return kInSolid;
}

// ---------------------------------------------------------------------------------------
// Step 7: the start pose.

struct Spot {
  Vec2 p;
  double clearance_m{-1.0};
};

// The point of `face` farthest from its boundary and from the obstacles: a grid search
// refined twice around the best cell. Deterministic (strictly greater wins).
Spot WidestSpot(const BgPolygon& face, const std::vector<BgPolygon>& obstacles) {
  BgLine boundary(face.outer().begin(), face.outer().end());
  auto clearance = [&](Vec2 p) {
    const BgPoint q = ToBg(p);
    if (!bg::within(q, face)) return -1.0;
    double c = bg::distance(q, boundary);
    for (const BgPolygon& obstacle : obstacles) {
      if (bg::covered_by(q, obstacle)) return -1.0;
      c = std::min(c, bg::distance(q, obstacle));
    }
    return c;
  };
  bg::model::box<BgPoint> box;
  bg::envelope(face, box);
  const Vec2 lo{box.min_corner().x(), box.min_corner().y()};
  const Vec2 hi{box.max_corner().x(), box.max_corner().y()};
  double step = std::max(0.02, std::max(hi.x - lo.x, hi.y - lo.y) / 80.0);
  Spot best;
  for (double y = lo.y + 0.5 * step; y < hi.y; y += step) {
    for (double x = lo.x + 0.5 * step; x < hi.x; x += step) {
      const double c = clearance({x, y});
      if (c > best.clearance_m + 1e-9) best = {{x, y}, c};  // 1 nm: ties go to scan order
    }
  }
  for (int round = 0; round < 2 && best.clearance_m > 0.0; ++round) {
    const Vec2 centre = best.p;
    const double fine = step / 5.0;
    for (int j = -5; j <= 5; ++j) {
      for (int i = -5; i <= 5; ++i) {
        const Vec2 p{centre.x + i * fine, centre.y + j * fine};
        const double c = clearance(p);
        if (c > best.clearance_m + 1e-9) best = {p, c};
      }
    }
    step = fine;
  }
  return best;
}

// ---------------------------------------------------------------------------------------
// Output walls: pieces → polylines.

bool SegmentsCross(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  auto orient = [](Vec2 p, Vec2 q, Vec2 r) { return Cross(q - p, r - p); };
  const double d1 = orient(b0, b1, a0), d2 = orient(b0, b1, a1);
  const double d3 = orient(a0, a1, b0), d4 = orient(a0, a1, b1);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 &&
         d4 != 0;
}

// True when the polyline (closed or not) has two non-neighbouring edges that cross.
bool ChainCrossesItself(const std::vector<Vec2>& pts, bool closed) {
  const std::size_t n = pts.size();
  const std::size_t edges = closed ? n : n - 1;
  for (std::size_t i = 0; i < edges; ++i) {
    for (std::size_t j = i + 2; j < edges; ++j) {
      if (closed && i == 0 && j == edges - 1) continue;
      if (SegmentsCross(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n])) return true;
    }
  }
  return false;
}

// A wall end that meets nothing (no other piece's end, no other piece's side) but passes a
// junction with another piece less than max_trim before it overshoots that wall: the stub
// would be a wall shorter than the sensors resolve. Such ends are pulled back to the junction.
void TrimOvershoots(std::vector<Seg>& pieces, double tol, double max_trim) {
  const std::vector<Seg> before = pieces;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const Seg own = before[i];
    const double len = Distance(own.a, own.b);
    const Vec2 dir = (own.b - own.a) / len;
    // Junction parameters along this piece: other pieces' ends on it, and crossings.
    std::vector<double> junctions;
    bool a_anchored = false, b_anchored = false;
    for (std::size_t j = 0; j < before.size(); ++j) {
      if (j == i) continue;
      const Seg& o = before[j];
      for (Vec2 p : {own.a, own.b}) {
        const bool anchored = Distance(p, o.a) <= tol || Distance(p, o.b) <= tol ||
                              PointSegmentDistance(p, o.a, o.b) <= tol;
        if (anchored) (p == own.a ? a_anchored : b_anchored) = true;
      }
      for (Vec2 p : {o.a, o.b}) {
        if (PointSegmentDistance(p, own.a, own.b) <= tol) junctions.push_back(Dot(p - own.a, dir));
      }
      const Vec2 od = o.b - o.a;
      const double denom = Cross(dir, od);
      if (std::abs(denom) > 1e-9 * Norm(od)) {
        const double t = Cross(o.a - own.a, od) / denom;   // along own
        const double u = Cross(o.a - own.a, dir) / denom;  // along o, 0…1
        if (t > 0.0 && t < len && u > 0.0 && u < 1.0) junctions.push_back(t);
      }
    }
    // Pull each loose end back to the junction nearest to it.
    double t0 = 0.0, t1 = len;
    if (!a_anchored) {
      double nearest = len;
      for (double t : junctions) {
        if (t > 1e-9 && t <= max_trim) nearest = std::min(nearest, t);
      }
      if (nearest < len) t0 = nearest;
    }
    if (!b_anchored) {
      double nearest = t0;
      for (double t : junctions) {
        if (len - t > 1e-9 && len - t <= max_trim && t > t0) nearest = std::max(nearest, t);
      }
      if (nearest > t0) t1 = nearest;
    }
    pieces[i] = {own.a + t0 * dir, own.a + t1 * dir};
  }
  std::erase_if(pieces, [&](const Seg& w) { return Distance(w.a, w.b) < 1e-9; });
}

// Joins pieces whose endpoints meet exactly two at a time (within tol) into polylines and
// extends every other end that meets a non-collinear piece by `ext` (square L/X corners).
std::vector<WallDef> ChainWalls(const std::vector<Seg>& pieces, double tol, double ext) {
  const int n = static_cast<int>(pieces.size());
  auto end_point = [&](int k) { return k % 2 == 0 ? pieces[k / 2].a : pieces[k / 2].b; };
  // Ends meeting each end (other pieces only).
  std::vector<std::vector<int>> meets(2 * n);
  for (int k = 0; k < 2 * n; ++k) {
    for (int j = 0; j < 2 * n; ++j) {
      if (j / 2 != k / 2 && Distance(end_point(j), end_point(k)) <= tol) meets[k].push_back(j);
    }
  }
  auto dir_of = [&](int piece) {
    return (pieces[piece].b - pieces[piece].a) / Distance(pieces[piece].a, pieces[piece].b);
  };
  auto extension = [&](int k) {
    for (int j : meets[k]) {
      if (std::abs(Cross(dir_of(k / 2), dir_of(j / 2))) >= 0.02) return ext;
    }
    return 0.0;
  };
  std::vector<bool> used(n, false);
  std::vector<WallDef> out;
  auto emit_single = [&](int i) {
    const Vec2 d = dir_of(i);
    WallDef def;
    def.points = {pieces[i].a - extension(2 * i) * d, pieces[i].b + extension(2 * i + 1) * d};
    out.push_back(std::move(def));
  };
  for (int start = 0; start < n; ++start) {
    if (used[start]) continue;
    // Walk backwards from `start`'s a-end to the chain's first piece (or around a loop).
    int first = start, first_end = 0;  // entering end of `first` (0 = a)
    for (int guard = 0; guard < n; ++guard) {
      const int k = 2 * first + first_end;
      if (meets[k].size() != 1) break;
      const int j = meets[k][0];
      if (meets[j].size() != 1 || used[j / 2] || j / 2 == start) break;
      first = j / 2;
      first_end = 1 - j % 2;  // we arrived at j; the chain continues from j's other end
    }
    // Walk forwards from `first`.
    std::vector<int> chain_pieces;
    std::vector<Vec2> pts;
    int cur = first, enter = first_end;
    pts.push_back(end_point(2 * cur + enter));
    bool closed = false;
    while (true) {
      used[cur] = true;
      chain_pieces.push_back(cur);
      const int leave = 2 * cur + (1 - enter);
      pts.push_back(end_point(leave));
      if (meets[leave].size() != 1) break;
      const int j = meets[leave][0];
      if (meets[j].size() != 1) break;
      if (j / 2 == first && chain_pieces.size() >= 3) {
        closed = true;
        break;
      }
      if (used[j / 2]) break;
      cur = j / 2;
      enter = j % 2;
    }
    if (closed) pts.pop_back();  // the last point repeats the first
    if (chain_pieces.size() == 1 || ChainCrossesItself(pts, closed)) {
      for (int i : chain_pieces) emit_single(i);
      continue;
    }
    WallDef def;
    def.closed = closed;
    if (!closed) {
      const int a_end = 2 * first + first_end;
      const int b_end = 2 * cur + (1 - enter);
      const Vec2 d0 = (pts[1] - pts[0]) / Distance(pts[1], pts[0]);
      const std::size_t m = pts.size();
      const Vec2 d1 = (pts[m - 1] - pts[m - 2]) / Distance(pts[m - 1], pts[m - 2]);
      pts.front() = pts.front() - extension(a_end) * d0;
      pts.back() = pts.back() + extension(b_end) * d1;
    }
    def.points = std::move(pts);
    out.push_back(std::move(def));
  }
  return out;
}

// True when two wall boxes of thickness t would touch exactly — parallel centre lines t
// apart, or a wall's end cap flush on another wall's face — without overlapping. Unions of
// exactly touching boxes are where Boost.Geometry's overlay is fragile (a hole can be lost),
// and mm-rounded plans produce them: a double wall drawn 4 px apart at 40 px/m.
bool HasTouchingWalls(const std::vector<WallDef>& walls, double t) {
  struct S {
    Vec2 a, b;
    bool a_free, b_free;  // the polyline ends here (a flat end cap)
  };
  std::vector<S> segs;
  for (const WallDef& w : walls) {
    const std::size_t n = w.points.size();
    const std::size_t m = w.closed ? n : n - 1;
    for (std::size_t i = 0; i < m; ++i) {
      segs.push_back({w.points[i], w.points[(i + 1) % n], !w.closed && i == 0,
                      !w.closed && i + 1 == n - 1});
    }
  }
  constexpr double kEps = 2e-4;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Vec2 di = (segs[i].b - segs[i].a) / Distance(segs[i].a, segs[i].b);
    const double li = Distance(segs[i].a, segs[i].b);
    for (std::size_t j = 0; j < segs.size(); ++j) {
      if (i == j) continue;
      const Vec2 dj = (segs[j].b - segs[j].a) / Distance(segs[j].a, segs[j].b);
      auto along = [&](Vec2 p) { return Dot(p - segs[i].a, di); };
      auto off = [&](Vec2 p) { return std::abs(Cross(di, p - segs[i].a)); };
      if (std::abs(Cross(di, dj)) < 1e-9) {
        const double lo = std::min(along(segs[j].a), along(segs[j].b));
        const double hi = std::max(along(segs[j].a), along(segs[j].b));
        if (std::abs(off(segs[j].a) - t) < kEps && std::min(hi, li) - std::max(lo, 0.0) > -t) {
          return true;
        }
      } else {
        for (const auto& [p, free] : {std::pair{segs[j].a, segs[j].a_free},
                                      std::pair{segs[j].b, segs[j].b_free}}) {
          if (!free) continue;
          const double u = along(p);
          if (std::abs(off(p) - 0.5 * t) < kEps && u > -0.5 * t && u < li + 0.5 * t) return true;
        }
      }
    }
  }
  return false;
}

// The start heading: of 16 directions (0°, 22.5°, …), the one whose ray meets the outer
// boundary of the free space (true-map loop 0) soonest. A wall follower drives ahead to the
// first wall and keeps it on its side; starting towards a free-standing wall piece (an
// island, e.g. a partition between two doorways) it would circle that piece for ever.
// 0 when no ray meets the outer boundary first.
double StartHeading(const TrueMap& map, Vec2 start) {
  double best_heading = 0.0;
  double best_t = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 16; ++k) {
    const double heading = WrapAngle(k * kPi / 8.0);
    const Vec2 u = UnitVector(heading);
    double nearest = std::numeric_limits<double>::infinity();
    int nearest_loop = -1;
    for (const TrueWall& w : map.walls) {
      // start + t·u = a + s·(b − a), t > 0, 0 ≤ s ≤ 1.
      const Vec2 e = w.b - w.a;
      const double denom = Cross(u, e);
      if (std::abs(denom) < 1e-12) continue;
      const double t = Cross(w.a - start, e) / denom;
      const double s = Cross(w.a - start, u) / denom;
      if (t > 0.0 && s >= 0.0 && s <= 1.0 && t < nearest) {
        nearest = t;
        nearest_loop = w.loop;
      }
    }
    if (nearest_loop == 0 && nearest < best_t - 1e-9) {
      best_t = nearest;
      best_heading = heading;
    }
  }
  return best_heading;
}

double RoundMm(double v) {
  const double r = std::round(v * 1000.0) / 1000.0;
  return r == 0.0 ? 0.0 : r;  // no "-0.0" in the JSON
}
Vec2 RoundMm(Vec2 v) { return {RoundMm(v.x), RoundMm(v.y)}; }

void ValidateOptions(const R2vImportOptions& o, const std::string& source) {
  auto check = [&](const char* name, double v, double lo, double hi, const char* what) {
    if (std::isfinite(v) && v >= lo && v <= hi) return;
    std::ostringstream out;
    out << source << ": import option " << name << ": expected " << what << " in [" << lo
        << ", " << hi << "], got " << v;
    throw WorldError(out.str());
  };
  check("px_per_m", o.px_per_m, 1.0, 10000.0,
        "a scale in pixels per metre (see the plan README's est. px/m)");
  check("snap_px", o.snap_px, 0.0, 20.0, "a snapping tolerance in pixels");
  check("wall_thickness_m", o.wall_thickness_m, kWallThickness_m.lo, 1.0, "a thickness in metres");
  check("start_margin_m", o.start_margin_m, 0.0, 1.0, "a margin in metres");
}

}  // namespace

// ---------------------------------------------------------------------------------------

R2vPlan ParseR2vPlan(const std::string& text, const std::string& source_name) {
  static constexpr const char* kFieldNames[] = {"x1", "y1", "x2", "y2", "category", "aux1",
                                                "aux2"};
  R2vPlan plan;
  plan.source_name = source_name;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string_view> fields;
    std::string_view rest(line);
    while (true) {
      const auto tab = rest.find('\t');
      fields.push_back(rest.substr(0, tab));
      if (tab == std::string_view::npos) break;
      rest.remove_prefix(tab + 1);
    }
    if (line.back() == '\t') fields.pop_back();  // the trailing tab ends the last field
    const std::string where = source_name + ":" + std::to_string(line_no) + ": ";
    if (fields.size() != 7) {
      throw WorldError(where + "expected 7 tab-separated fields 'x1 y1 x2 y2 category aux1 "
                       "aux2', got " + std::to_string(fields.size()) + " in " +
                       Quoted(line.size() > 80 ? line.substr(0, 77) + "..." : line));
    }
    double xy[4];
    for (int i = 0; i < 4; ++i) {
      const std::string_view f = fields[i];
      const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), xy[i]);
      if (f.empty() || ec != std::errc() || ptr != f.data() + f.size() || !std::isfinite(xy[i])) {
        throw WorldError(where + "field " + std::to_string(i + 1) + " (" + kFieldNames[i] +
                         "): expected a number of pixels, got " + Quoted(f.substr(0, 40)));
      }
      if (std::abs(xy[i]) > kMaxPixel) {
        throw WorldError(where + "field " + std::to_string(i + 1) + " (" + kFieldNames[i] +
                         "): expected a number of pixels in [-1e+06, 1e+06], got " +
                         Quoted(f.substr(0, 40)));
      }
    }
    if (!IsCategoryName(fields[4])) {
      throw WorldError(where + "field 5 (category): expected a name like wall, door or bedroom, "
                       "got " + Quoted(fields[4].substr(0, 40)));
    }
    for (int i = 5; i < 7; ++i) {
      const std::string_view f = fields[i];
      long value = 0;
      const auto [ptr, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
      if (f.empty() || ec != std::errc() || ptr != f.data() + f.size()) {
        throw WorldError(where + "field " + std::to_string(i + 1) + " (" + kFieldNames[i] +
                         "): expected an integer, got " + Quoted(f.substr(0, 40)));
      }
    }
    if (plan.elements.size() >= kMaxPlanElements) {
      throw WorldError(where + "expected at most " + std::to_string(kMaxPlanElements) +
                       " element lines in a plan, got more");
    }
    R2vElement e;
    e.a_px = {xy[0], xy[1]};
    e.b_px = {xy[2], xy[3]};
    e.category = std::string(fields[4]);
    e.line = line_no;
    if (e.category == "wall") {
      e.kind = R2vKind::kWall;
    } else if (e.category == "door") {
      e.kind = R2vKind::kDoor;
    } else if (IsFixture(e.category)) {
      e.kind = R2vKind::kFixture;
    } else {
      e.kind = R2vKind::kRoomLabel;
    }
    plan.elements.push_back(std::move(e));
  }
  return plan;
}

std::string R2vWorldName(const std::string& plan_path) {
  return "r2v_" + std::filesystem::path(plan_path).stem().string();
}

World ImportR2vPlan(const R2vPlan& plan, const R2vImportOptions& options,
                    R2vImportReport* report_out) {
  const std::string& source = plan.source_name;
  ValidateOptions(options, source);
  R2vImportReport report;
  auto refuse = [&](const std::string& why) -> void {
    throw WorldError(source + ": cannot import this plan: " + why);
  };

  // --- 1. Snap in pixels. -----------------------------------------------------------------
  std::vector<Seg> walls_px, doors_px;
  std::vector<int> door_lines;
  for (const R2vElement& e : plan.elements) {
    if (e.kind == R2vKind::kWall) {
      ++report.wall_lines;
      walls_px.push_back({e.a_px, e.b_px});
    } else if (e.kind == R2vKind::kDoor) {
      doors_px.push_back({e.a_px, e.b_px});
      door_lines.push_back(e.line);
    }
  }
  if (walls_px.empty()) refuse("it has no wall lines");
  {
    std::vector<double*> xs, ys;
    std::vector<bool> preferred;
    for (Seg& w : walls_px) {
      for (Vec2* p : {&w.a, &w.b}) {
        xs.push_back(&p->x);
        ys.push_back(&p->y);
        preferred.push_back(true);
      }
    }
    for (Seg& d : doors_px) {
      for (Vec2* p : {&d.a, &d.b}) {
        xs.push_back(&p->x);
        ys.push_back(&p->y);
        preferred.push_back(false);
      }
    }
    SnapAxis(xs, preferred, options.snap_px);
    SnapAxis(ys, preferred, options.snap_px);
  }
  SnapEndpoints(walls_px, options.snap_px);
  const double min_len_px = std::max(options.snap_px, 1e-6);
  std::erase_if(walls_px, [&](const Seg& w) { return Distance(w.a, w.b) < min_len_px; });
  if (walls_px.empty()) refuse("every wall is shorter than the snap tolerance");

  // --- 2. Pixels → metres, y up, lower-left corner of the walls at (0, 0). ----------------
  double x_min = walls_px[0].a.x, y_max = walls_px[0].a.y;
  for (const Seg& w : walls_px) {
    x_min = std::min({x_min, w.a.x, w.b.x});
    y_max = std::max({y_max, w.a.y, w.b.y});
  }
  const double s = options.px_per_m;
  auto to_m = [&](Vec2 p) { return Vec2{(p.x - x_min) / s, (y_max - p.y) / s}; };
  {
    double x_max = x_min, y_min = y_max;
    for (const Seg& w : walls_px) {
      x_max = std::max({x_max, w.a.x, w.b.x});
      y_min = std::min({y_min, w.a.y, w.b.y});
    }
    const double width_m = (x_max - x_min) / s, height_m = (y_max - y_min) / s;
    if (width_m > kMaxCoordinate_m || height_m > kMaxCoordinate_m) {
      refuse("its walls span " + FormatM(width_m) + " m × " + FormatM(height_m) + " m at " +
             FormatM(s) + " px/m; a world is at most " + FormatM(kMaxCoordinate_m) +
             " m across — is px_per_m right?");
    }
  }
  const double snap_m = options.snap_px / s;
  const double half_t = 0.5 * options.wall_thickness_m;

  // --- 3. Merge collinear pieces. -----------------------------------------------------------
  std::vector<Seg> walls_m;
  for (const Seg& w : walls_px) walls_m.push_back({to_m(w.a), to_m(w.b)});
  std::vector<Line> lines = MergeCollinear(walls_m, 0.5 / s, snap_m);
  std::vector<Seg> merged;
  for (const Line& line : lines) {
    for (const Line::Piece& piece : line.pieces) merged.push_back({piece.p0, piece.p1});
  }
  report.walls_merged = static_cast<int>(merged.size());

  // --- 4. Rooms = faces of the thick-wall union. -------------------------------------------
  const Faces faces = ComputeFaces(merged, half_t);
  report.rooms = static_cast<int>(faces.faces.size());
  if (faces.faces.empty()) {
    refuse("its walls enclose no room (is the outline open?)");
  }
  std::vector<bool> balcony(faces.faces.size(), false);
  std::vector<std::string> face_label(faces.faces.size());
  for (const R2vElement& e : plan.elements) {
    if (e.kind != R2vKind::kRoomLabel) continue;
    const int f = FaceOfBox(faces, to_m(e.a_px), to_m(e.b_px));
    if (f < 0) continue;
    if (e.category == "balcony") balcony[f] = true;
    if (face_label[f].empty() || face_label[f] == "closet") face_label[f] = e.category;
  }
  report.balconies = static_cast<int>(std::count(balcony.begin(), balcony.end(), true));

  // --- 5. Doors: cut interior openings out of their walls. ---------------------------------
  // Cut intervals per (line, piece).
  std::map<std::pair<int, int>, std::vector<std::pair<double, double>>> cuts;
  for (std::size_t k = 0; k < doors_px.size(); ++k) {
    const Vec2 da = to_m(doors_px[k].a), db = to_m(doors_px[k].b);
    const double door_len = Distance(da, db);
    if (door_len < 1e-9) {
      ++report.doors_unmatched;
      continue;
    }
    const Vec2 ddir = (db - da) / door_len;
    int best_line = -1, best_piece = -1;
    double best_dist = snap_m + 1.0 / s;
    double best_t0 = 0.0, best_t1 = 0.0;
    for (std::size_t li = 0; li < lines.size(); ++li) {
      const Line& line = lines[li];
      if (std::abs(Cross(line.dir, ddir)) > 0.09) continue;  // > ~5° off the wall
      const double dist = std::max(LineDistance(line, da), LineDistance(line, db));
      if (dist > best_dist) continue;
      double t0 = Param(line, da), t1 = Param(line, db);
      if (t0 > t1) std::swap(t0, t1);
      for (std::size_t pi = 0; pi < line.pieces.size(); ++pi) {
        const Line::Piece& piece = line.pieces[pi];
        const double overlap = std::min(t1, piece.t1) - std::max(t0, piece.t0);
        if (overlap < 0.5 * door_len) continue;
        best_dist = dist;
        best_line = static_cast<int>(li);
        best_piece = static_cast<int>(pi);
        best_t0 = std::max(t0, piece.t0);
        best_t1 = std::min(t1, piece.t1);
      }
    }
    if (best_line < 0) {
      ++report.doors_unmatched;
      continue;
    }
    const Line& line = lines[best_line];
    const Vec2 n = Perp(line.dir);
    // A wall drawn as two parallel lines closer than one thickness (their boxes merge into
    // one thick wall): the opening goes through both.
    struct Cut {
      int line, piece;
      double t0, t1;
    };
    std::vector<Cut> door_cuts{{best_line, best_piece, best_t0, best_t1}};
    double reach_pos = 0.0, reach_neg = 0.0;  // how far the companions stand off, m
    const Vec2 c0 = line.origin + best_t0 * line.dir, c1 = line.origin + best_t1 * line.dir;
    for (std::size_t li = 0; li < lines.size(); ++li) {
      if (static_cast<int>(li) == best_line) continue;
      const Line& other = lines[li];
      if (std::abs(Cross(line.dir, other.dir)) > 0.02) continue;
      const double offset = Cross(line.dir, other.origin - line.origin);  // along n
      if (std::abs(offset) > options.wall_thickness_m + 1e-9) continue;
      double u0 = Param(other, c0), u1 = Param(other, c1);
      if (u0 > u1) std::swap(u0, u1);
      for (std::size_t pi = 0; pi < other.pieces.size(); ++pi) {
        const Line::Piece& piece = other.pieces[pi];
        const double lo = std::max(u0, piece.t0), hi = std::min(u1, piece.t1);
        if (hi - lo < 0.5 * (u1 - u0)) continue;
        door_cuts.push_back({static_cast<int>(li), static_cast<int>(pi), lo, hi});
        reach_pos = std::max(reach_pos, offset);
        reach_neg = std::max(reach_neg, -offset);
      }
    }
    // Which faces lie on the two sides of the opening? Probed at several points along it
    // (a wall may meet the opening's middle from one side) and a few distances out; an
    // opening with the outside or a balcony on either side, or a side where every probe
    // lands in a wall, is exterior.
    bool exterior = false, found_pos = false, found_neg = false;
    for (double f : {0.5, 0.3, 0.7, 0.15, 0.85}) {
      const Vec2 at = line.origin + (best_t0 + f * (best_t1 - best_t0)) * line.dir;
      for (double side : {1.0, -1.0}) {
        const double reach = side > 0 ? reach_pos : reach_neg;
        for (double off : {half_t + 2.0 / s, half_t + 0.10, half_t + 0.25}) {
          const int face = FaceOf(faces, at + side * (reach + off) * n);
          if (face == kInSolid) continue;
          (side > 0 ? found_pos : found_neg) = true;
          if (face == kOutside || balcony[face]) exterior = true;
          break;
        }
      }
    }
    exterior = exterior || !found_pos || !found_neg;
    if (exterior) ++report.doors_exterior;
    if (exterior || options.doors == R2vDoorHandling::kKeepClosed) continue;
    ++report.doors_cut;
    for (const Cut& c : door_cuts) cuts[{c.line, c.piece}].push_back({c.t0, c.t1});
  }

  // Cut pieces: each remaining wall interval. A remnant between an opening and a junction
  // that would stick out of the crossing wall by less than 5 cm (below what the sensors
  // resolve, SPEC §4 spot width) is dropped: the opening widens a little instead.
  const double min_piece_m = std::max(snap_m, half_t + 0.05);
  std::vector<Seg> pieces_m;
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const Line& line = lines[li];
    for (std::size_t pi = 0; pi < line.pieces.size(); ++pi) {
      const Line::Piece& piece = line.pieces[pi];
      auto it = cuts.find({static_cast<int>(li), static_cast<int>(pi)});
      if (it == cuts.end()) {
        pieces_m.push_back({piece.p0, piece.p1});
        continue;
      }
      std::vector<std::pair<double, double>> holes = it->second;
      std::sort(holes.begin(), holes.end());
      // Keep [cursor, hole.start) runs; exact original endpoints where untouched.
      double cursor = piece.t0;
      bool at_start = true;
      auto point_at = [&](double t) { return line.origin + t * line.dir; };
      for (const auto& [h0, h1] : holes) {
        if (h0 - cursor >= min_piece_m) {
          pieces_m.push_back({at_start ? piece.p0 : point_at(cursor), point_at(h0)});
        }
        if (h1 > cursor) {
          cursor = h1;
          at_start = false;
        }
      }
      if (piece.t1 - cursor >= min_piece_m) {
        pieces_m.push_back({at_start ? piece.p0 : point_at(cursor), piece.p1});
      }
    }
  }

  TrimOvershoots(pieces_m, 0.5 / s, half_t + 0.05);

  // --- Walls of the world: chains of pieces meeting two at a time become polylines (their
  // joints are mitred by the solid); at other junctions an end meeting a non-collinear piece
  // is extended by half a thickness so that L corners are square.
  World world;
  world.name = options.name.empty() ? R2vWorldName(source) : options.name;
  {
    std::ostringstream d;
    d << "Imported from R2V plan " << std::filesystem::path(source).filename().string()
      << " at " << options.px_per_m << " px/m (LIFULL HOME'S annotations, Raster-to-Vector, "
      << "MIT licence)";
    world.description = d.str();
  }
  // The thickness asked for, unless some walls would touch exactly: then 1 mm more, up to
  // 5 mm (reported), so that every pair of boxes either overlaps or leaves a gap.
  for (int k = 0; k <= 5; ++k) {
    const double thickness = options.wall_thickness_m + 0.001 * k;
    world.walls.clear();
    for (WallDef& def : ChainWalls(pieces_m, 0.5 / s, 0.5 * thickness)) {
      for (Vec2& p : def.points) p = RoundMm(p);
      def.thickness_m = thickness;
      world.walls.push_back(std::move(def));
    }
    report.wall_thickness_m = thickness;
    if (!HasTouchingWalls(world.walls, thickness)) break;
  }
  report.walls_written = static_cast<int>(world.walls.size());

  // --- 6. Fixtures. ------------------------------------------------------------------------
  std::vector<BgPolygon> obstacle_polys;
  if (options.keep_fixtures) {
    for (const R2vElement& e : plan.elements) {
      if (e.kind != R2vKind::kFixture) continue;
      const Vec2 p = RoundMm(to_m(e.a_px)), q = RoundMm(to_m(e.b_px));
      const Vec2 lo{std::min(p.x, q.x), std::min(p.y, q.y)};
      const Vec2 hi{std::max(p.x, q.x), std::max(p.y, q.y)};
      if (hi.x - lo.x < 0.02 || hi.y - lo.y < 0.02) continue;  // degenerate icon
      // Outside the walls' box or larger than any fixture: an annotation slip, not an object.
      if (hi.x - lo.x > kMaxFixtureSide_m || hi.y - lo.y > kMaxFixtureSide_m) continue;
      if (lo.x < -1.0 || lo.y < -1.0 || hi.x > kMaxCoordinate_m || hi.y > kMaxCoordinate_m) continue;
      ObstacleDef obstacle;
      obstacle.polygon = {lo, {hi.x, lo.y}, hi, {lo.x, hi.y}};
      BgPolygon poly;
      for (Vec2 v : obstacle.polygon) poly.outer().push_back(ToBg(v));
      poly.outer().push_back(ToBg(lo));
      bg::correct(poly);
      obstacle_polys.push_back(poly);
      world.obstacles.push_back(std::move(obstacle));
    }
    report.fixtures = static_cast<int>(world.obstacles.size());
  }

  // --- 7. Start: widest free spot of the largest non-balcony room. -------------------------
  std::vector<int> order(faces.faces.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int i, int j) { return faces.area_m2[i] > faces.area_m2[j]; });
  const double needed = world.robot.radius_m + options.start_margin_m;
  Spot best_seen;
  int best_seen_face = -1;
  bool placed = false;
  for (int f : order) {
    if (balcony[f]) continue;
    const Spot spot = WidestSpot(faces.faces[f], obstacle_polys);
    if (spot.clearance_m > best_seen.clearance_m) {
      best_seen = spot;
      best_seen_face = f;
    }
    // The mm rounding of the start moves it by < 1 mm, a thickness nudge (below) by 2.5 mm.
    if (spot.clearance_m >= needed + 0.004) {
      world.start = {RoundMm(spot.p.x), RoundMm(spot.p.y), 0.0};
      report.start_room = face_label[f];
      report.start_clearance_m = spot.clearance_m;
      placed = true;
      break;
    }
  }
  if (!placed) {
    std::string why = "no room has space for the robot: it needs " + FormatM(needed) +
                      " m of clearance";
    if (best_seen_face >= 0) {
      why += ", the widest spot (in room '" + face_label[best_seen_face] + "') has " +
             FormatM(best_seen.clearance_m) + " m";
    }
    refuse(why + " — is px_per_m (" + std::to_string(options.px_per_m) + ") right?");
  }

  // --- 8. Check: the free space around the start is closed and no balcony is in it. --------
  TrueMap true_map;
  try {
    true_map = ComputeTrueMap(world);
  } catch (const WorldError& e) {
    refuse(std::string("the imported world is not valid: ") + e.what());
  }
  world.start.theta_rad = StartHeading(true_map, world.start.translation());
  {
    // Free region around the start: outer loop minus island loops of the true map.
    std::map<int, BgLine> loops;
    for (const TrueWall& w : true_map.walls) {
      BgLine& ring = loops[w.loop];
      if (ring.empty()) ring.push_back(ToBg(w.a));
      ring.push_back(ToBg(w.b));
    }
    BgPolygon outer;
    if (auto it = loops.find(0); it != loops.end()) {
      outer.outer().assign(it->second.begin(), it->second.end());
      bg::correct(outer);
      for (const R2vElement& e : plan.elements) {
        if (e.category != "balcony") continue;
        const Vec2 c = to_m(0.5 * (e.a_px + e.b_px));
        if (bg::within(ToBg(c), outer) && FaceOf(faces, c) >= 0 &&
            balcony[FaceOf(faces, c)]) {
          // Reachable only if no island (solid) holds it; islands are walls, never balconies.
          refuse("the balcony at line " + std::to_string(e.line) +
                 " is reachable from the start");
        }
      }
    }
  }
  // What is written must load: the loader's every check (ranges, edges, the robot body's
  // clearance at the start), on the very text `import-r2v` writes.
  try {
    ParseWorld(WorldToJson(world), source);
  } catch (const WorldError& e) {
    refuse(std::string("the imported world does not validate: ") + e.what());
  }
  if (report_out) *report_out = report;
  return world;
}

World ImportR2v(const std::string& plan_path, const R2vImportOptions& options,
                R2vImportReport* report) {
  BoundedRead file = ReadFileAtMost(plan_path, kMaxPlanBytes);
  switch (file.status) {
    case BoundedRead::Status::kDirectory:
      throw WorldError(plan_path + ": expected a plan file, got a directory");
    case BoundedRead::Status::kCannotOpen: throw WorldError(plan_path + ": cannot open the plan file");
    case BoundedRead::Status::kReadError: throw WorldError(plan_path + ": cannot read the plan file");
    case BoundedRead::Status::kTooLarge:
      throw WorldError(plan_path + ": expected a plan file of at most 4 MiB");
    case BoundedRead::Status::kOk: break;
  }
  R2vPlan plan = ParseR2vPlan(file.text, plan_path);
  R2vImportOptions named = options;
  if (named.name.empty()) named.name = R2vWorldName(plan_path);
  return ImportR2vPlan(plan, named, report);
}

}  // namespace irslam::worlds
