#include "slam/map_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "core/angle.h"
#include "slam/corner_model.h"

namespace irslam::slam {

namespace {

// A line estimate to match: a stand-alone wall or one corner segment.
struct LineEstimate {
  int feature{-1};
  bool standalone{true};
  double r{0.0}, phi{0.0};
  double s_min{0.0}, s_max{0.0};  // extent along u(φ) from the foot point
};

std::vector<LineEstimate> Lines(const std::vector<MapFeature>& features) {
  std::vector<LineEstimate> lines;
  for (int i = 0; i < static_cast<int>(features.size()); ++i) {
    const MapFeature& f = features[i];
    if (f.type == MapFeature::Type::kWall) {
      lines.push_back({i, true, f.params(0), f.params(1), f.extent_min, f.extent_max});
      continue;
    }
    const CornerType type =
        f.type == MapFeature::Type::kConcaveCorner ? CornerType::kConcave : CornerType::kConvex;
    const Vec2 c{f.params(0), f.params(1)};
    for (CornerSegment seg : {CornerSegment::kA, CornerSegment::kB}) {
      const Eigen::Vector2d w = CornerSegmentWall(f.params, type, seg);
      const double s_c = Dot(UnitVector(w(1)), c);
      const double reach = seg == CornerSegment::kA ? f.extent_min : f.extent_max;
      // Segment direction from c: A along φ_c, B along φ_c + π/2; compare with the wall's.
      const double seg_dir = seg == CornerSegment::kA ? f.params(2) : f.params(2) + 0.5 * kPi;
      const double sign = std::cos(WrapAngle(seg_dir - w(1))) > 0.0 ? 1.0 : -1.0;
      const double s_far = s_c + sign * std::max(reach, 0.0);
      lines.push_back({i, false, w(0), w(1), std::min(s_c, s_far), std::max(s_c, s_far)});
    }
  }
  return lines;
}


// The part of [lo, hi] covered by the union of `intervals` (each [a, b]).
double CoveredLength(std::vector<std::pair<double, double>> intervals, double lo, double hi) {
  std::sort(intervals.begin(), intervals.end());
  double covered = 0.0, end = lo;
  for (auto [a, b] : intervals) {
    a = std::max(a, end);
    b = std::min(b, hi);
    if (b > a) {
      covered += b - a;
      end = b;
    }
  }
  return covered;
}

// Length of the intersection of two sorted disjoint interval lists.
double OverlapLength(const std::vector<std::pair<double, double>>& x,
                     const std::vector<std::pair<double, double>>& y) {
  double total = 0.0;
  for (const auto& [a0, a1] : x) {
    for (const auto& [b0, b1] : y) total += std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
  }
  return total;
}

// Sorted, disjoint union of intervals.
std::vector<std::pair<double, double>> Union(std::vector<std::pair<double, double>> v) {
  std::sort(v.begin(), v.end());
  std::vector<std::pair<double, double>> out;
  for (const auto& iv : v) {
    if (!out.empty() && iv.first <= out.back().second + 1e-9) {
      out.back().second = std::max(out.back().second, iv.second);
    } else {
      out.push_back(iv);
    }
  }
  return out;
}

// The seen part of a true wall, as intervals along a → b.
std::vector<std::pair<double, double>> SeenIntervals(const TrueMapRef::Wall& w) {
  if (!w.seen) return {};
  if (w.seen_intervals.empty()) return {{0.0, Distance(w.a, w.b)}};
  return Union(w.seen_intervals);
}

// Lines by length (see the header): pieces, precision, recall, phantom length, duplicates.
void EvaluateLines(const std::vector<MapFeature>& features, const TrueMapRef& truth,
                   const MapMatchOptions& o, MapMetrics& m) {
  const int true_walls = static_cast<int>(truth.walls.size());
  const std::vector<LineEstimate> lines = Lines(features);
  // Per true wall, per line: the intervals along the true wall its right pieces cover.
  std::vector<std::vector<std::vector<std::pair<double, double>>>> cover(
      true_walls, std::vector<std::vector<std::pair<double, double>>>(lines.size()));
  for (std::size_t li = 0; li < lines.size(); ++li) {
    const LineEstimate& line = lines[li];
    const double length = std::max(0.0, line.s_max - line.s_min);
    ++m.lines_mapped;
    m.mapped_length_m += length;
    if (length <= 0.0) continue;
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / o.piece_m)));
    const double piece = length / pieces;
    const Vec2 u = UnitVector(line.phi), n = Perp(u);
    double right = 0.0;
    for (int k = 0; k < pieces; ++k) {
      const Vec2 p = line.r * n + (line.s_min + (k + 0.5) * piece) * u;
      int best = -1;
      double best_d = o.line_offset_m, best_t = 0.0;
      for (int t = 0; t < true_walls; ++t) {
        const TrueMapRef::Wall& w = truth.walls[t];
        if (std::abs(WrapAngle(line.phi - w.phi_rad)) > o.line_angle_rad) continue;
        const double len = Distance(w.a, w.b);
        if (len <= 0.0) continue;
        const Vec2 dir = (w.b - w.a) / len;
        const double along = std::clamp(Dot(dir, p - w.a), 0.0, len);
        const double d = Distance(p, w.a + along * dir);
        if (d <= best_d) {
          best_d = d;
          best = t;
          best_t = Dot(dir, p - w.a);
        }
      }
      if (best < 0) continue;
      right += piece;
      cover[best][li].push_back({best_t - 0.5 * piece, best_t + 0.5 * piece});
    }
    m.right_length_m += right;
    if (right < 0.5 * length) ++m.lines_spurious;
  }
  m.phantom_length_m = std::max(0.0, m.mapped_length_m - m.right_length_m);
  m.line_precision = m.mapped_length_m > 0.0 ? m.right_length_m / m.mapped_length_m : 1.0;

  std::vector<bool> duplicate(lines.size(), false);
  for (int t = 0; t < true_walls; ++t) {
    const TrueMapRef::Wall& w = truth.walls[t];
    const double len = Distance(w.a, w.b);
    std::vector<std::pair<double, double>> all;
    std::vector<std::vector<std::pair<double, double>>> per_line(lines.size());
    double summed = 0.0;
    for (std::size_t li = 0; li < lines.size(); ++li) {
      if (cover[t][li].empty()) continue;
      per_line[li] = Union(cover[t][li]);
      for (const auto& iv : per_line[li]) {
        all.push_back(iv);
        summed += iv.second - iv.first;
      }
    }
    const std::vector<std::pair<double, double>> covered = Union(all);
    double covered_len = 0.0;
    for (const auto& iv : covered) covered_len += iv.second - iv.first;
    m.duplicate_length_m += std::max(0.0, summed - covered_len);
    // A line covering ≥ duplicate_min_m of what an earlier line already covers duplicates it.
    for (std::size_t li = 0; li < lines.size(); ++li) {
      if (per_line[li].empty()) continue;
      for (std::size_t lj = 0; lj < li; ++lj) {
        if (per_line[lj].empty() || lines[lj].feature == lines[li].feature) continue;
        if (OverlapLength(per_line[li], per_line[lj]) >= o.duplicate_min_m) duplicate[li] = true;
      }
    }
    // Recall: the seen part of the wall covered by right pieces.
    const std::vector<std::pair<double, double>> seen = SeenIntervals(w);
    for (const auto& [s0, s1] : seen) {
      const double lo = std::max(0.0, s0), hi = std::min(len, s1);
      if (hi <= lo) continue;
      m.seen_wall_length_m += hi - lo;
      m.covered_wall_length_m += CoveredLength(covered, lo, hi);
    }
  }
  for (bool d : duplicate) m.lines_duplicate += d;
  m.line_recall =
      m.seen_wall_length_m > 0.0 ? m.covered_wall_length_m / m.seen_wall_length_m : 0.0;
}

// Corners by position, type and orientation (see the header).
void EvaluateCorners(const std::vector<MapFeature>& features, const TrueMapRef& truth,
                     const MapMatchOptions& o, MapMetrics& m) {
  const int true_corners = static_cast<int>(truth.corners.size());
  for (const TrueMapRef::Corner& c : truth.corners) {
    if (!c.seen) continue;
    ++(c.right_angle ? m.corners_seen : m.corners_seen_other);
  }
  // Pair every estimate with its nearest vertex; each vertex keeps its nearest estimate.
  std::vector<int> best_estimate(true_corners, -1);
  std::vector<double> best_distance(true_corners, std::numeric_limits<double>::infinity());
  for (int i = 0; i < static_cast<int>(features.size()); ++i) {
    const MapFeature& f = features[i];
    if (f.type == MapFeature::Type::kWall) continue;
    const Vec2 c{f.params(0), f.params(1)};
    int nearest = -1;
    double nearest_d = o.max_corner_distance_m;
    for (int t = 0; t < true_corners; ++t) {
      const double d = Distance(c, truth.corners[t].p);
      if (d <= nearest_d) {
        nearest_d = d;
        nearest = t;
      }
    }
    if (nearest < 0 || !truth.corners[nearest].right_angle) {
      ++m.corners_spurious;
      if (nearest >= 0) ++m.corners_at_non_right_vertex;
      continue;
    }
    if (best_estimate[nearest] >= 0) {
      ++m.corners_duplicate;
      if (nearest_d >= best_distance[nearest]) continue;
    }
    best_estimate[nearest] = i;
    best_distance[nearest] = nearest_d;
  }
  double position_sq = 0.0, angle_sq = 0.0;
  for (int t = 0; t < true_corners; ++t) {
    const TrueMapRef::Corner& c = truth.corners[t];
    const int i = best_estimate[t];
    if (i < 0) {
      if (c.seen && c.right_angle) ++m.corners_missed;
      continue;
    }
    if (!c.seen) continue;  // estimated where no beam showed the corner: not scored
    ++m.corners_matched;
    const MapFeature& f = features[i];
    const bool type_right = (f.type == MapFeature::Type::kConcaveCorner) == c.concave;
    const double angle = std::abs(WrapAngle(f.params(2) - c.phi_c_rad));
    angle_sq += angle * angle;
    m.corner_angle_max_rad = std::max(m.corner_angle_max_rad, angle);
    m.corners_type_correct += type_right;
    if (type_right && angle <= o.corner_angle_rad) {
      ++m.corners_found;
      position_sq += best_distance[t] * best_distance[t];
    } else {
      ++m.corners_wrong;
      ++m.corners_missed;
    }
  }
  if (m.corners_found > 0) m.corner_position_rmse_m = std::sqrt(position_sq / m.corners_found);
  if (m.corners_matched > 0) m.corner_angle_rmse_rad = std::sqrt(angle_sq / m.corners_matched);
}

}  // namespace

MapMetrics EvaluateMap(const std::vector<MapFeature>& features, const TrueMapRef& truth,
                       const MapMatchOptions& options) {
  MapMetrics m;
  const int true_walls = static_cast<int>(truth.walls.size());
  m.wall_match.assign(true_walls, -1);
  m.wall_angle_error_rad.assign(true_walls, 0.0);
  m.wall_offset_error_m.assign(true_walls, 0.0);
  std::vector<double> best_cost(true_walls, std::numeric_limits<double>::infinity());

  for (const LineEstimate& line : Lines(features)) {
    const Vec2 n{-std::sin(line.phi), std::cos(line.phi)};
    const Vec2 u = UnitVector(line.phi);
    int best = -1;
    double best_line_cost = std::numeric_limits<double>::infinity();
    double best_angle = 0.0, best_offset = 0.0;
    for (int t = 0; t < true_walls; ++t) {
      const TrueMapRef::Wall& w = truth.walls[t];
      if (!w.seen) continue;
      const double angle = std::abs(WrapAngle(line.phi - w.phi_rad));
      const Vec2 mid = 0.5 * (w.a + w.b);
      const double offset = std::abs(Dot(n, mid) - line.r);
      if (angle > options.max_wall_angle_rad || offset > options.max_wall_offset_m) continue;
      // The estimate's observed extent must overlap the true segment (with 10 cm slack).
      const double length = Distance(w.a, w.b);
      const Vec2 dir = (w.b - w.a) / length;
      const double t1 = Dot(dir, line.r * n + line.s_min * u - w.a);
      const double t2 = Dot(dir, line.r * n + line.s_max * u - w.a);
      if (std::max(t1, t2) < -0.10 || std::min(t1, t2) > length + 0.10) continue;
      const double cost = offset + 0.5 * angle;  // 0.5 m per rad: 1° ≈ 9 mm
      if (cost < best_line_cost) {
        best_line_cost = cost;
        best = t;
        best_angle = angle;
        best_offset = offset;
      }
    }
    if (best < 0) {
      if (line.standalone) ++m.walls_spurious;
      continue;
    }
    if (best_line_cost < best_cost[best]) {
      best_cost[best] = best_line_cost;
      m.wall_match[best] = line.feature;
      m.wall_angle_error_rad[best] = best_angle;
      m.wall_offset_error_m[best] = best_offset;
    }
  }
  double angle_sq = 0.0, offset_sq = 0.0;
  for (int t = 0; t < true_walls; ++t) {
    if (!truth.walls[t].seen) continue;
    ++m.walls_seen;
    if (m.wall_match[t] < 0) {
      ++m.walls_missed;
      continue;
    }
    ++m.walls_found;
    angle_sq += std::pow(m.wall_angle_error_rad[t], 2);
    offset_sq += std::pow(m.wall_offset_error_m[t], 2);
    m.wall_angle_max_rad = std::max(m.wall_angle_max_rad, m.wall_angle_error_rad[t]);
    m.wall_offset_max_m = std::max(m.wall_offset_max_m, m.wall_offset_error_m[t]);
  }
  if (m.walls_found > 0) {
    m.wall_angle_rmse_rad = std::sqrt(angle_sq / m.walls_found);
    m.wall_offset_rmse_m = std::sqrt(offset_sq / m.walls_found);
  }

  EvaluateLines(features, truth, options, m);
  EvaluateCorners(features, truth, options, m);
  return m;
}

}  // namespace irslam::slam
