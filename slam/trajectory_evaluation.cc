#include "slam/trajectory_evaluation.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/angle.h"

namespace irslam::slam {

bool IsPositiveDefinite(const Eigen::Matrix3d& P) {
  if (!P.allFinite()) return false;
  const Eigen::Vector3d d = P.diagonal();
  if (!(d.array() > 0.0).all()) return false;
  const Eigen::Vector3d s = d.cwiseSqrt().cwiseInverse();
  const Eigen::Matrix3d C = s.asDiagonal() * P * s.asDiagonal();
  const Eigen::Matrix3d S = 0.5 * (C + C.transpose());
  constexpr double kMinEigenvalue = 1e-9;
  // The common case without the iterative solver (which was a sixth of an mc sweep's time).
  // When the leading minors of A = S − τI are all above 1e-6 — far above their rounding,
  // about 1e-15 — A is positive definite (Sylvester); then S's eigenvalues are positive and
  // sum to its trace, 3, so λ_min(S) − τ ≥ det A / 3² > 1e-7, far beyond the solver's error:
  // the solver would say the same, and the answer never depends on the path.
  const Eigen::Matrix3d A = S - kMinEigenvalue * Eigen::Matrix3d::Identity();
  const double minor2 = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0);
  if (A(0, 0) > 0.0 && minor2 > 1e-6 && A.determinant() > 1e-6) return true;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(S, Eigen::EigenvaluesOnly);
  return eig.info() == Eigen::Success && eig.eigenvalues()(0) > kMinEigenvalue;
}

PoseNees ComputePoseNees(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& P) {
  const Eigen::Vector3d e(truth.x - estimate.x, truth.y - estimate.y,
                          WrapAngle(truth.theta_rad - estimate.theta_rad));
  PoseNees out;
  if (!IsPositiveDefinite(P)) return out;
  const Eigen::LLT<Eigen::Matrix3d> llt(P);
  if (llt.info() != Eigen::Success) return out;
  const Eigen::LLT<Eigen::Matrix2d> llt2(P.topLeftCorner<2, 2>());
  if (llt2.info() != Eigen::Success) return out;
  out.pose = e.dot(llt.solve(e));
  out.position = e.head<2>().dot(llt2.solve(e.head<2>()));
  out.heading = e(2) * e(2) / P(2, 2);
  out.valid = true;
  return out;
}

void TrajectoryAccumulator::Add(const TrajectorySample& s) {
  sq_ += std::pow(s.truth.x - s.estimate.x, 2) + std::pow(s.truth.y - s.estimate.y, 2);
  if (s.time_s >= nees_start_time_s_) {
    const PoseNees nees = ComputePoseNees(s.truth, s.estimate, s.covariance);
    if (nees.valid) {
      m_.mean_nees_pose += nees.pose;
      m_.mean_nees_position += nees.position;
      m_.mean_nees_heading += nees.heading;
      ++m_.nees_steps;
    } else {
      ++m_.nees_steps_excluded;
    }
  }
  // Cumulative true travel.
  if (count_ > 0) travel_m_ = travel_m_ + Distance(s.truth.translation(), last_truth_.translation());
  ++count_;
  last_truth_ = s.truth;
  last_estimate_ = s.estimate;
  // RPE per metre: each start k, in order, ends at the first sample j with travel ≥ 1 m.
  pending_.push_back({travel_m_, s.truth, s.estimate});
  while (!pending_.empty() && travel_m_ - pending_.front().travel_m >= 1.0) {
    const Pending& k = pending_.front();
    const Pose2 true_rel = k.truth.Inverse() * s.truth;
    const Pose2 est_rel = k.estimate.Inverse() * s.estimate;
    const double d = travel_m_ - k.travel_m;
    rpe_t_ += std::pow(Distance(true_rel.translation(), est_rel.translation()) / d, 2);
    rpe_r_ += std::pow(WrapAngle(true_rel.theta_rad - est_rel.theta_rad) / d, 2);
    ++rpe_n_;
    pending_.pop_front();
  }
}

TrajectoryMetrics TrajectoryAccumulator::Finish() const {
  TrajectoryMetrics m = m_;
  if (count_ == 0) return TrajectoryMetrics{};
  m.ate_rmse_m = std::sqrt(sq_ / static_cast<double>(count_));
  if (m.nees_steps > 0) {
    m.mean_nees_pose /= m.nees_steps;
    m.mean_nees_position /= m.nees_steps;
    m.mean_nees_heading /= m.nees_steps;
  }
  m.final_position_error_m = std::hypot(last_truth_.x - last_estimate_.x, last_truth_.y - last_estimate_.y);
  m.final_heading_error_rad = std::abs(WrapAngle(last_truth_.theta_rad - last_estimate_.theta_rad));
  m.distance_m = travel_m_;
  if (rpe_n_ > 0) {
    m.rpe_translation_per_m = std::sqrt(rpe_t_ / rpe_n_);
    m.rpe_heading_rad_per_m = std::sqrt(rpe_r_ / rpe_n_);
  }
  return m;
}

TrajectoryMetrics EvaluateTrajectory(std::span<const TrajectorySample> samples,
                                     double nees_start_time_s) {
  TrajectoryAccumulator acc(nees_start_time_s);
  for (const TrajectorySample& s : samples) acc.Add(s);
  return acc.Finish();
}

}  // namespace irslam::slam
