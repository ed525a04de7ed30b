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

namespace irslam::slam {

class ContactSlip {
 public:
  // sigma_rel: σ_s; correlation: ρ in [0, 1] of the two wheels' scale errors.
  explicit ContactSlip(double sigma_rel = 0.0, double correlation = 0.0)
      : sigma_rel_(sigma_rel), correlation_(correlation) {}

  // The extra count covariance (counts², left/right) of the interval with these counts, the
  // bumper pressed or not during it. Released: the episode ends, nothing is added.
  Eigen::Matrix2d Next(bool pressed, double counts_left, double counts_right) {
    Eigen::Matrix2d q = Eigen::Matrix2d::Zero();
    if (!pressed || sigma_rel_ <= 0.0) {
      total_left_ = total_right_ = total_norm_ = 0.0;
      return q;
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
    return q;
  }

 private:
  double sigma_rel_;
  double correlation_;
  double total_left_{0.0}, total_right_{0.0};  // Σ |u| of the current episode
  double total_norm_{0.0};                     // Σ ‖u‖ of the current episode
};

}  // namespace irslam::slam
