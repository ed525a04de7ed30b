#include "slam/corner_model.h"

#include <cmath>

namespace irslam::slam {

RangePrediction PredictCornerRange(const Eigen::Vector3d& pose, const Eigen::Vector3d& corner,
                                   CornerType type, CornerSegment segment,
                                   const SensorModel& sensor, double max_incidence_rad) {
  return PredictCornerRange(pose, corner, type, segment, sensor,
                            MakePredictionTrig(pose(2), corner(2), max_incidence_rad));
}

RangePrediction PredictCornerRange(const Eigen::Vector3d& pose, const Eigen::Vector3d& corner,
                                   CornerType type, CornerSegment segment,
                                   const SensorModel& sensor, const PredictionTrig& trig) {
  const BeamRay ray = MakeBeamRay(pose, sensor, trig.cos_theta, trig.sin_theta);
  const Vec2 c{corner(0), corner(1)};
  const double phi = corner(2);
  const Vec2 n{-trig.sin_phi, trig.cos_phi};
  const Vec2 u{trig.cos_phi, trig.sin_phi};
  const double sin_d = std::sin(ray.beam_rad - phi);
  const double cos_d = std::cos(ray.beam_rad - phi);
  const Vec2 c_minus_o = c - ray.origin;
  const double sign = type == CornerType::kConcave ? 1.0 : -1.0;
  RangePrediction out;
  double D = 0.0;
  double free_distance = 0.0;  // sensor origin's distance from the segment's line, + if free
  if (segment == CornerSegment::kA) {
    D = sin_d;
    if (std::abs(D) < 1e-9) return out;
    const double z = Dot(n, c_minus_o) / D;
    out.range_m = z;
    out.H_pose << -n.x / D, -n.y / D, (-Dot(n, ray.dorigin_dtheta) - z * cos_d) / D;
    out.H_feature << n.x / D, n.y / D, (-Dot(u, c_minus_o) + z * cos_d) / D;
    free_distance = -sign * Dot(n, c_minus_o);
    out.along_m = Dot(u, ray.origin + z * UnitVector(ray.beam_rad) - c);
  } else {
    D = cos_d;
    if (std::abs(D) < 1e-9) return out;
    const double z = Dot(u, c_minus_o) / D;
    out.range_m = z;
    out.H_pose << -u.x / D, -u.y / D, (-Dot(u, ray.dorigin_dtheta) + z * sin_d) / D;
    out.H_feature << u.x / D, u.y / D, (Dot(n, c_minus_o) - z * sin_d) / D;
    free_distance = -sign * Dot(u, c_minus_o);
    out.along_m = Dot(n, ray.origin + out.range_m * UnitVector(ray.beam_rad) - c);
  }
  out.valid = std::abs(D) >= trig.cos_max_incidence && out.range_m > 0.0 &&
              free_distance > 0.0;
  return out;
}

Eigen::Vector2d CornerSegmentWall(const Eigen::Vector3d& corner, CornerType type,
                                  CornerSegment segment) {
  double direction = 0.0;
  if (type == CornerType::kConcave) {
    direction = segment == CornerSegment::kA ? corner(2) : corner(2) - 0.5 * kPi;
  } else {
    direction = segment == CornerSegment::kA ? corner(2) + kPi : corner(2) + 0.5 * kPi;
  }
  direction = WrapAngle(direction);
  const double r = -std::sin(direction) * corner(0) + std::cos(direction) * corner(1);
  return {r, direction};
}

}  // namespace irslam::slam
