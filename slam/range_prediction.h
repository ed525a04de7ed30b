// The predicted range of one IR beam on one map feature with its Jacobians: the common
// result of the wall and corner observation models (SPEC §5.2).
#pragma once

#include <Eigen/Core>

#include "core/angle.h"
#include "core/vec2.h"
#include "slam/robot_model.h"

namespace irslam::slam {

// Beams hitting a line more obliquely than this (angle between beam and line normal) are
// not used: the real spot smears along the surface and the range model no longer holds.
inline constexpr double kDefaultMaxIncidenceRad = DegToRad(70.0);

// Sensor i in the world for robot pose (x, y, θ):
//   o_i = p_r + R(θ) s_i,  β_i = θ + ψ_i,  ∂o_i/∂θ = R(θ + π/2) s_i.
struct BeamRay {
  Vec2 origin;            // o_i, m
  double beam_rad{0.0};   // β_i
  Vec2 dorigin_dtheta;    // ∂o_i/∂θ
};

// The trigonometry one prediction needs that does not depend on the ray: of the robot's
// heading, of the feature's angle φ (a wall's or a corner's) and the incidence limit. A
// spot's rays share it (the same values the single-ray functions compute).
struct PredictionTrig {
  double cos_theta{1.0}, sin_theta{0.0};  // of the pose heading
  double cos_phi{1.0}, sin_phi{0.0};      // of φ
  double cos_max_incidence{0.0};
};

inline PredictionTrig MakePredictionTrig(double theta_rad, double phi_rad,
                                         double max_incidence_rad) {
  return {std::cos(theta_rad), std::sin(theta_rad), std::cos(phi_rad), std::sin(phi_rad),
          std::cos(max_incidence_rad)};
}

inline BeamRay MakeBeamRay(const Eigen::Vector3d& pose, const SensorModel& sensor, double c,
                           double s) {
  const Vec2 m{sensor.robot_from_sensor.x, sensor.robot_from_sensor.y};
  const Vec2 rotated{c * m.x - s * m.y, s * m.x + c * m.y};
  return {Vec2{pose(0), pose(1)} + rotated, WrapAngle(pose(2) + sensor.robot_from_sensor.theta_rad),
          Perp(rotated)};
}

inline BeamRay MakeBeamRay(const Eigen::Vector3d& pose, const SensorModel& sensor) {
  return MakeBeamRay(pose, sensor, std::cos(pose(2)), std::sin(pose(2)));
}

struct RangePrediction {
  double range_m{0.0};                                  // h(x): z along the beam
  Eigen::RowVector3d H_pose{Eigen::RowVector3d::Zero()};     // ∂z/∂(x_r, y_r, θ_r)
  Eigen::RowVector3d H_feature{Eigen::RowVector3d::Zero()};  // ∂z/∂(feature params); wall: 2 used
  // Geometric validity: denominator away from zero (incidence ≤ the limit), z > 0, and the
  // sensor origin on the feature's free side.
  bool valid{false};
  // Where the beam meets the feature: wall: s along u(φ_w) from the foot point n(φ_w)·r_w;
  // corner: distance from c along the hit segment (negative: beyond the corner point).
  double along_m{0.0};
};

}  // namespace irslam::slam
