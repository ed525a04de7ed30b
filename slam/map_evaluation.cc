#include "slam/map_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

  // Corners: each estimate to the nearest true corner within the radius.
  const int true_corners = static_cast<int>(truth.corners.size());
  std::vector<double> corner_best(true_corners, std::numeric_limits<double>::infinity());
  std::vector<int> corner_match(true_corners, -1);
  for (int i = 0; i < static_cast<int>(features.size()); ++i) {
    const MapFeature& f = features[i];
    if (f.type == MapFeature::Type::kWall) continue;
    const Vec2 c{f.params(0), f.params(1)};
    int best = -1;
    double best_d = options.max_corner_distance_m;
    for (int t = 0; t < true_corners; ++t) {
      const double d = Distance(c, truth.corners[t].p);
      if (d <= best_d) {
        best_d = d;
        best = t;
      }
    }
    if (best < 0) {
      ++m.corners_spurious;
      continue;
    }
    if (best_d < corner_best[best]) {
      corner_best[best] = best_d;
      corner_match[best] = i;
    }
  }
  double corner_sq = 0.0;
  for (int t = 0; t < true_corners; ++t) {
    if (truth.corners[t].seen) ++m.corners_seen;
    if (corner_match[t] < 0) {
      if (truth.corners[t].seen) ++m.corners_missed;
      continue;
    }
    ++m.corners_found;
    corner_sq += corner_best[t] * corner_best[t];
    const bool concave = features[corner_match[t]].type == MapFeature::Type::kConcaveCorner;
    if (concave == truth.corners[t].concave) ++m.corners_type_correct;
  }
  if (m.corners_found > 0) m.corner_position_rmse_m = std::sqrt(corner_sq / m.corners_found);
  return m;
}

}  // namespace irslam::slam
