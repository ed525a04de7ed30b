// Wheel slip while the bumper is pressed (an extension of SPEC §5.1, documented in
// docs/estimator_extensions.md).
//
// Pressed against a wall or jammed in a corner, the wheels turn and the body does not follow:
// the encoder counts of a contact episode describe motion that may not have happened, all of
// it in the same direction (`irslam run worlds/l_room.json --seed 1000`: pinned for 5 s while
// turning in place, the counts turned the robot 81° more than it turned). White count noise, calibrated on free driving, calls such an error impossible.
// The bumper is the robot's own sensor; while it is pressed the estimator treats the
// episode's counts as carrying one unknown scale error s per wheel, s ~ N(0, σ_s²), common to
// the whole episode. Over an episode whose commanded counts so far total U (per wheel,
// Σ |u|), the error is s·U, of variance σ_s² U²; the interval that adds |u| adds
//   q = σ_s² ((U + |u|)² − U²)   counts²
// to that wheel's count variance. The increments sum to σ_s² U² at every point of the
// episode, the marginal of the correlated model, without a state per episode.
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace irslam::slam {

class ContactSlip {
 public:
  explicit ContactSlip(double sigma_rel = 0.0) : sigma_rel_(sigma_rel) {}

  // The extra count covariance (diagonal, counts²) of the interval with these counts, the
  // bumper pressed or not during it. Released: the episode ends, nothing is added.
  Eigen::Matrix2d Next(bool pressed, double counts_left, double counts_right) {
    Eigen::Matrix2d q = Eigen::Matrix2d::Zero();
    if (!pressed || sigma_rel_ <= 0.0) {
      total_left_ = total_right_ = 0.0;
      return q;
    }
    const double v = sigma_rel_ * sigma_rel_;
    const double left = total_left_ + std::abs(counts_left);
    const double right = total_right_ + std::abs(counts_right);
    q(0, 0) = v * (left * left - total_left_ * total_left_);
    q(1, 1) = v * (right * right - total_right_ * total_right_);
    total_left_ = left;
    total_right_ = right;
    return q;
  }

 private:
  double sigma_rel_;
  double total_left_{0.0}, total_right_{0.0};  // Σ |u| of the current episode
};

}  // namespace irslam::slam
