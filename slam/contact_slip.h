// Wheel slip while the bumper is pressed (an extension of SPEC §5.1, documented in
// docs/estimator_extensions.md).
//
// Pressed against a wall or jammed in a corner, the wheels turn and the body does not follow:
// the encoder counts of a contact episode describe motion that may not have happened, all of
// it in the same direction (`irslam run worlds/l_room.json --seed 1000`: pinned for 5 s while
// turning in place, the counts turned the robot 81° more than it turned). White count noise,
// calibrated on free driving, calls such an error impossible.
// The bumper is the robot's own sensor; while it is pressed the estimator treats the
// episode's counts as carrying one unknown scale error s per wheel, s ~ N(0, σ_s²), common to
// the whole episode. Over an episode whose commanded counts so far total U (per wheel,
// Σ |u|), the error is s·U, of variance σ_s² U²; the interval that adds |u| adds
//   q = σ_s² ((U + |u|)² − U²)   counts²
// to that wheel's count variance. The increments sum to σ_s² U² at every point of the
// episode, the marginal of the correlated model, without a state per episode.
//
// Common mode (correlation ρ of the two wheels' scale errors): a robot pinned head-on, or
// wedged in a corner while pivoting, slips both wheels fully and together — s_L = s_R = −1,
// the body does not move whatever the counts say. Independent scale errors call that a
// 2.8 σ event along the track. With correlation ρ the episode's count errors are
//   Cov(e) = σ_s² [[U_L², ρ S_L S_R], [ρ S_L S_R, U_R²]],   S = Σ u (signed, per wheel),
// the cross term signed by the wheels' directions of rotation (a pivot: S_L S_R < 0). The
// increments are q = (1 − ρ) q_ind + ρ q_com, q_ind the diagonal above and
//   q_com = σ_s² ((T + ‖u‖)² − T²) û ûᵀ,   û = u / ‖u‖,  T = Σ ‖u‖ over the episode,
// the common scale error's part along the interval's own count direction: rank one and
// positive semi-definite whatever the wheels do, and summing to σ_s² S Sᵀ (the correlated
// model's common part exactly) while the ratio u_L : u_R stays the same, as it does for a
// push or a pivot.
#pragma once

#include <cmath>

#include <Eigen/Core>

#include "slam/robot_model.h"

namespace irslam::slam {

// The impact of a contact (OdometryNoise::contact_impact_*) as count covariance of the
// episode's first interval: heading θ = (e_R − e_L)·m/b and travel s = (e_R + e_L)·m/2 for
// count errors e (m metres per count, b the wheel base), so σ_θ and σ_s are
//   Q = (σ_d²/4) [[1, −1], [−1, 1]] + (σ_Σ²/4) [[1, 1], [1, 1]],
//   σ_d = σ_θ b / m,  σ_Σ = 2 σ_s / m   (Var(e_R − e_L) = σ_d², Var(e_R + e_L) = σ_Σ²).
inline Eigen::Matrix2d ContactImpactCountCovariance(const OdometryNoise& noise, const RobotModel& robot) {
  const double m = robot.metres_per_count();
  const double d = noise.contact_impact_heading_sigma_rad * robot.wheel_base_m / m;
  const double sum = 2.0 * noise.contact_impact_along_sigma_m / m;
  Eigen::Matrix2d q;
  q << 0.25 * (d * d + sum * sum), 0.25 * (sum * sum - d * d),
       0.25 * (sum * sum - d * d), 0.25 * (d * d + sum * sum);
  return q;
}

class ContactSlip {
 public:
  // sigma_rel: σ_s; correlation: ρ in [0, 1] of the two wheels' scale errors; impact: the
  // count covariance added at the first interval of each episode (ContactImpactCountCovariance).
  explicit ContactSlip(double sigma_rel = 0.0, double correlation = 0.0,
                       const Eigen::Matrix2d& impact = Eigen::Matrix2d::Zero())
      : sigma_rel_(sigma_rel), correlation_(correlation), impact_(impact) {}

  // The extra count covariance (counts², left/right) of the interval with these counts, the
  // bumper pressed or not during it. Released: the episode ends, nothing is added.
  Eigen::Matrix2d Next(bool pressed, double counts_left, double counts_right) {
    Eigen::Matrix2d q = Eigen::Matrix2d::Zero();
    const bool onset = pressed && !was_pressed_;
    was_pressed_ = pressed;
    if (!pressed || sigma_rel_ <= 0.0) {
      total_left_ = total_right_ = total_norm_ = 0.0;
      return onset ? impact_ : q;
    }
    const double v = sigma_rel_ * sigma_rel_;
    const double left = total_left_ + std::abs(counts_left);
    const double right = total_right_ + std::abs(counts_right);
    q(0, 0) = v * (left * left - total_left_ * total_left_);
    q(1, 1) = v * (right * right - total_right_ * total_right_);
    total_left_ = left;
    total_right_ = right;
    if (correlation_ > 0.0) {
      const Eigen::Vector2d u(counts_left, counts_right);
      const double norm = u.norm();
      Eigen::Matrix2d common = Eigen::Matrix2d::Zero();
      if (norm > 0.0) {
        const double total = total_norm_ + norm;
        common = (v * (total * total - total_norm_ * total_norm_) / (norm * norm)) * (u * u.transpose());
        total_norm_ = total;
      }
      q = (1.0 - correlation_) * q + correlation_ * common;
    }
    return onset ? Eigen::Matrix2d(q + impact_) : q;
  }

 private:
  double sigma_rel_;
  double correlation_;
  double total_left_{0.0}, total_right_{0.0};  // Σ |u| of the current episode
  double total_norm_{0.0};                     // Σ ‖u‖ of the current episode
  Eigen::Matrix2d impact_;
  bool was_pressed_{false};
};

}  // namespace irslam::slam
