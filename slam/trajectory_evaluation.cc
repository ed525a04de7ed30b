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
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (C + C.transpose()),
                                                           Eigen::EigenvaluesOnly);
  return eig.info() == Eigen::Success && eig.eigenvalues()(0) > 1e-9;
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
      } else {
        ++m.nees_steps_excluded;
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

}  // namespace irslam::slam
