#include "slam/wall_model.h"

#include <cmath>

#include "core/vec2.h"

namespace irslam::slam {

double WallSignedDistance(const Eigen::Vector2d& wall, Vec2 p) {
  return -std::sin(wall(1)) * p.x + std::cos(wall(1)) * p.y - wall(0);
}

Eigen::Vector2d WallAboutOrigin(const Eigen::Vector2d& anchored, Vec2 anchor) {
  return {anchored(0) + Dot(Perp(UnitVector(anchored(1))), anchor), anchored(1)};
}

Eigen::Matrix2d WallAboutOriginJacobian(double phi_rad, Vec2 anchor) {
  Eigen::Matrix2d J;
  J << 1.0, -Dot(UnitVector(phi_rad), anchor), 0.0, 1.0;
  return J;
}

Eigen::Vector2d WallAboutAnchor(const Eigen::Vector2d& line, Vec2 anchor) {
  return {line(0) - Dot(Perp(UnitVector(line(1))), anchor), line(1)};
}

Eigen::Matrix2d WallAboutAnchorJacobian(double phi_rad, Vec2 anchor) {
  Eigen::Matrix2d J;
  J << 1.0, Dot(UnitVector(phi_rad), anchor), 0.0, 1.0;
  return J;
}

RangePrediction PredictWallRange(const Eigen::Vector3d& pose, const Eigen::Vector2d& wall,
                                 const SensorModel& sensor, double max_incidence_rad) {
  return PredictWallRange(pose, wall, sensor, MakePredictionTrig(pose(2), wall(1), max_incidence_rad));
}

RangePrediction PredictWallRange(const Eigen::Vector3d& pose, const Eigen::Vector2d& wall,
                                 const SensorModel& sensor, const PredictionTrig& trig) {
  const BeamRay ray = MakeBeamRay(pose, sensor, trig.cos_theta, trig.sin_theta);
  const double r = wall(0), phi = wall(1);
  const Vec2 n{-trig.sin_phi, trig.cos_phi};
  const Vec2 u{trig.cos_phi, trig.sin_phi};
  const double D = std::sin(ray.beam_rad - phi);
  const double C = std::cos(ray.beam_rad - phi);
  RangePrediction out;
  const double signed_distance = Dot(n, ray.origin) - r;
  if (std::abs(D) < 1e-9) return out;
  out.range_m = (r - Dot(n, ray.origin)) / D;
  const double z = out.range_m;
  out.H_pose << -n.x / D, -n.y / D, (-Dot(n, ray.dorigin_dtheta) - z * C) / D;
  out.H_feature << 1.0 / D, (Dot(u, ray.origin) + z * C) / D, 0.0;
  out.valid = std::abs(D) >= trig.cos_max_incidence && z > 0.0 && signed_distance > 0.0;
  out.along_m = Dot(u, ray.origin + z * UnitVector(ray.beam_rad));
  return out;
}

}  // namespace irslam::slam
