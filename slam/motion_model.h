// The odometric motion model of a differential-drive robot (SPEC §5.1, thesis eq. 4–11):
// pose propagation from encoder counts, its Jacobians and the encoder noise covariance.
//
//   Θ_{L,R} = 2π r u_{L,R} / C,   Δs = (Θ_L + Θ_R)/2,   Δθ = (Θ_R − Θ_L)/b
//   x' = x + Δs cos(θ + Δθ/2)
//   y' = y + Δs sin(θ + Δθ/2)
//   θ' = θ + Δθ                                  (wrapped to (−π, π])
//
//   F_x = ∂f/∂x = [[1, 0, −Δs sin(θ+Δθ/2)], [0, 1, Δs cos(θ+Δθ/2)], [0, 0, 1]]
//   F_u = ∂f/∂(u_L, u_R), with k = 2πr/C:
//     ∂x'/∂u_L = k/2 cos a + Δs sin a · k/(2b),   ∂x'/∂u_R = k/2 cos a − Δs sin a · k/(2b)
//     ∂y'/∂u_L = k/2 sin a − Δs cos a · k/(2b),   ∂y'/∂u_R = k/2 sin a + Δs cos a · k/(2b)
//     ∂θ'/∂u_L = −k/b,                            ∂θ'/∂u_R = k/b          (a = θ + Δθ/2)
//   Q = [[σ_uL², ρ s σ_uL σ_uR], [ρ s σ_uL σ_uR, σ_uR²]],  σ_u = a_u |u| + c_u t + b_u,
//     t = |u_R − u_L|/2 the interval's turning counts, s = sgn(u_L u_R) (slip follows each
//     wheel's direction of rotation).
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "slam/robot_model.h"

namespace irslam::slam {

// Travel of the robot centre and heading change in one interval.
struct OdometryIncrement {
  double ds_m{0.0};
  double dtheta_rad{0.0};
};

OdometryIncrement IncrementFromCounts(double counts_left, double counts_right,
                                      const RobotModel& robot);

// f(x, u): the pose (x, y, θ) after counts (u_L, u_R). Counts are real-valued so that the
// Jacobian can be checked by finite differences and truth can be simulated off-grid.
Eigen::Vector3d PropagatePose(const Eigen::Vector3d& pose, double counts_left,
                              double counts_right, const RobotModel& robot);

// F_x = ∂f/∂x at (pose, u).
Eigen::Matrix3d MotionJacobianPose(const Eigen::Vector3d& pose, double counts_left,
                                   double counts_right, const RobotModel& robot);

// F_u = ∂f/∂u at (pose, u).
Eigen::Matrix<double, 3, 2> MotionJacobianCounts(const Eigen::Vector3d& pose,
                                                 double counts_left, double counts_right,
                                                 const RobotModel& robot);

// The noise model's two per-interval quantities, shared with the calibration that fits it
// (apps/odometry_calibration.h): the turning counts t = |u_R − u_L|/2 (a pivot in place:
// t = |u|) and s = sgn(u_L u_R), the sign of the wheels' error correlation (0 while a wheel
// stands).
inline double TurningCounts(double counts_left, double counts_right) {
  return 0.5 * std::abs(counts_right - counts_left);
}
inline double WheelRotationSign(double counts_left, double counts_right) {
  const double product = counts_left * counts_right;
  return product > 0.0 ? 1.0 : (product < 0.0 ? -1.0 : 0.0);
}
// σ_u = a_u |u| + c_u t + b_u of one wheel's counts u in an interval turning by t.
inline double EncoderSigma(double counts, double turning_counts, const OdometryNoise& noise) {
  return noise.a_u * std::abs(counts) + noise.c_u * turning_counts + noise.b_u;
}

// Q = [[σ_uL², ρ s σ_uL σ_uR], [ρ s σ_uL σ_uR, σ_uR²]] in counts².
Eigen::Matrix2d OdometryCovariance(double counts_left, double counts_right,
                                   const OdometryNoise& noise);

// The count quantisation's part of the pose error now (OdometryNoise::count_quantisation).
// Each count is the floor of its wheel's angle in counts, so the true angles lead the counted
// ones by e = (e_L, e_R) ∈ [0, 1)²: the true pose is the counted one moved by J e, with
//   J = ∂f/∂u at u = 0 = [[k/2 cos θ, k/2 cos θ], [k/2 sin θ, k/2 sin θ], [−k/b, k/b]],
// a bounded error (it telescopes over intervals, it does not accumulate). The estimator does
// not know e, so its pose error holds J e with second moment
//   E[e eᵀ] = [[1/3, 1/4], [1/4, 1/3]]   (e_L, e_R independent, uniform on [0, 1))
// and the returned J E[e eᵀ] Jᵀ: along the heading 7k²/24 (σ 0.24 mm by default: the mean half
// count, 0.22 mm, is in it), heading (k/b)²/6 (σ 0.044°), none across the heading.
Eigen::Matrix3d CountQuantisationCovariance(double heading_rad, const RobotModel& robot);

}  // namespace irslam::slam
