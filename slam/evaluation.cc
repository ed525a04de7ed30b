#include "slam/evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "core/angle.h"
#include "slam/corner_model.h"

namespace irslam::slam {

PoseNees ComputePoseNees(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& P) {
  const Eigen::Vector3d e(truth.x - estimate.x, truth.y - estimate.y,
                          WrapAngle(truth.theta_rad - estimate.theta_rad));
  PoseNees out;
  const Eigen::LLT<Eigen::Matrix3d> llt(P);
  if (llt.info() != Eigen::Success || !(P(2, 2) > 0.0)) return out;
  const Eigen::LLT<Eigen::Matrix2d> llt2(P.topLeftCorner<2, 2>());
  if (llt2.info() != Eigen::Success) return out;
  out.pose = e.dot(llt.solve(e));
  out.position = e.head<2>().dot(llt2.solve(e.head<2>()));
  out.heading = e(2) * e(2) / P(2, 2);
  out.valid = true;
  return out;
}

TrajectoryMetrics EvaluateTrajectory(std::span<const TrajectorySample> samples,
                                     double nees_start_time_s) {
  TrajectoryMetrics m;
  if (samples.empty()) return m;
  double sq = 0.0;
  for (const TrajectorySample& s : samples) {
    sq += std::pow(s.truth.x - s.estimate.x, 2) + std::pow(s.truth.y - s.estimate.y, 2);
    if (s.time_s >= nees_start_time_s) {
      const PoseNees nees = ComputePoseNees(s.truth, s.estimate, s.covariance);
      if (nees.valid) {
        m.mean_nees_pose += nees.pose;
        m.mean_nees_position += nees.position;
        m.mean_nees_heading += nees.heading;
        ++m.nees_steps;
      }
    }
  }
  m.ate_rmse_m = std::sqrt(sq / samples.size());
  if (m.nees_steps > 0) {
    m.mean_nees_pose /= m.nees_steps;
    m.mean_nees_position /= m.nees_steps;
    m.mean_nees_heading /= m.nees_steps;
  }
  const TrajectorySample& last = samples.back();
  m.final_position_error_m = std::hypot(last.truth.x - last.estimate.x, last.truth.y - last.estimate.y);
  m.final_heading_error_rad = std::abs(WrapAngle(last.truth.theta_rad - last.estimate.theta_rad));

  // Cumulative true travel.
  std::vector<double> travel(samples.size(), 0.0);
  for (std::size_t k = 1; k < samples.size(); ++k) {
    travel[k] = travel[k - 1] + Distance(samples[k].truth.translation(), samples[k - 1].truth.translation());
  }
  m.distance_m = travel.back();
  double rpe_t = 0.0, rpe_r = 0.0;
  int rpe_n = 0;
  std::size_t j = 0;
  for (std::size_t k = 0; k < samples.size(); ++k) {
    j = std::max(j, k);
    while (j < samples.size() && travel[j] - travel[k] < 1.0) ++j;
    if (j >= samples.size()) break;
    const Pose2 true_rel = samples[k].truth.Inverse() * samples[j].truth;
    const Pose2 est_rel = samples[k].estimate.Inverse() * samples[j].estimate;
    const double d = travel[j] - travel[k];
    rpe_t += std::pow(Distance(true_rel.translation(), est_rel.translation()) / d, 2);
    rpe_r += std::pow(WrapAngle(true_rel.theta_rad - est_rel.theta_rad) / d, 2);
    ++rpe_n;
  }
  if (rpe_n > 0) {
    m.rpe_translation_per_m = std::sqrt(rpe_t / rpe_n);
    m.rpe_heading_rad_per_m = std::sqrt(rpe_r / rpe_n);
  }
  return m;
}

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
