#include "slam/feature_init.h"

#include <cmath>
#include <stdexcept>

#include "core/angle.h"
#include "slam/range_prediction.h"

namespace irslam::slam {

HitPoint ComputeHitPoint(const Eigen::Vector3d& pose, const SensorModel& sensor,
                         double range_m) {
  const BeamRay ray = MakeBeamRay(pose, sensor);
  const Vec2 u = UnitVector(ray.beam_rad);
  HitPoint hit;
  hit.point = ray.origin + range_m * u;
  const Vec2 dtheta = ray.dorigin_dtheta + range_m * Perp(u);
  hit.J_pose << 1.0, 0.0, dtheta.x, 0.0, 1.0, dtheta.y;
  hit.J_range << u.x, u.y;
  return hit;
}

WallFit FitWallTls(const std::vector<Vec2>& points, Vec2 free_point) {
  const int m = static_cast<int>(points.size());
  if (m < 2) throw std::invalid_argument("FitWallTls: needs at least 2 points, got " +
                                         std::to_string(m));
  Vec2 mean{};
  for (const Vec2& p : points) mean += p;
  mean = mean / static_cast<double>(m);
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (const Vec2& p : points) {
    const Vec2 d = p - mean;
    sxx += d.x * d.x;
    syy += d.y * d.y;
    sxy += d.x * d.y;
  }
  const double A = sxx - syy, B = 2.0 * sxy;
  const double AB2 = A * A + B * B;
  if (!(AB2 > 1e-24)) throw std::invalid_argument("FitWallTls: points have no direction");
  double phi = 0.5 * std::atan2(B, A);
  Vec2 n{-std::sin(phi), std::cos(phi)};
  if (Dot(n, free_point) - Dot(n, mean) < 0.0) {
    phi = WrapAngle(phi + kPi);
    n = -n;
  }
  const Vec2 u{std::cos(phi), std::sin(phi)};
  WallFit fit;
  fit.wall << Dot(n, mean), phi;
  fit.J_points.resize(2, 2 * m);
  const double u_dot_mean = Dot(u, mean);
  for (int i = 0; i < m; ++i) {
    const Vec2 d = points[i] - mean;
    const double dA_dx = 2.0 * d.x, dA_dy = -2.0 * d.y;
    const double dB_dx = 2.0 * d.y, dB_dy = 2.0 * d.x;
    const double dphi_dx = 0.5 * (A * dB_dx - B * dA_dx) / AB2;
    const double dphi_dy = 0.5 * (A * dB_dy - B * dA_dy) / AB2;
    fit.J_points(1, 2 * i) = dphi_dx;
    fit.J_points(1, 2 * i + 1) = dphi_dy;
    fit.J_points(0, 2 * i) = n.x / m - u_dot_mean * dphi_dx;
    fit.J_points(0, 2 * i + 1) = n.y / m - u_dot_mean * dphi_dy;
  }
  return fit;
}

CornerInit InitCornerFromWall(const Eigen::Vector2d& wall, Vec2 point, CornerType type,
                              CornerSegment wall_segment) {
  const double r = wall(0), phi = wall(1);
  const Vec2 n{-std::sin(phi), std::cos(phi)};
  const Vec2 u{std::cos(phi), std::sin(phi)};
  const double offset_m = Dot(n, point) - r;
  const Vec2 c = point - offset_m * n;
  double phi_offset = 0.0;
  if (type == CornerType::kConcave) {
    phi_offset = wall_segment == CornerSegment::kA ? 0.0 : 0.5 * kPi;
  } else {
    phi_offset = wall_segment == CornerSegment::kA ? -kPi : -0.5 * kPi;
  }
  CornerInit init;
  init.corner << c.x, c.y, WrapAngle(phi + phi_offset);
  init.J_point << 1.0 - n.x * n.x, -n.x * n.y, -n.x * n.y, 1.0 - n.y * n.y, 0.0, 0.0;
  const Vec2 dphi = Dot(u, point) * n + offset_m * u;
  init.J_wall << n.x, dphi.x, n.y, dphi.y, 0.0, 1.0;
  return init;
}

}  // namespace irslam::slam
