// Scores an estimated trajectory against ground truth (SPEC §6): position errors, relative
// pose error per metre, and pose NEES. Plain data in, plain numbers out.
//
//   ATE (unaligned) = √(mean_k |p̂_k − p_k|²)
//   NEES ε_k = e_kᵀ P_k⁻¹ e_k,  e = (x − x̂, y − ŷ, wrap(θ − θ̂))   (3 DOF; 2 DOF position; 1 DOF heading)
//   RPE per metre: for each start k, the first j with true travel ≥ 1 m; the relative motion
//   (T_k⁻¹ T_j) of truth and estimate compared, translation error / travel and heading error
//   / travel, RMS over all starts.
#pragma once

#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/pose2.h"

namespace irslam::slam {

struct TrajectorySample {
  double time_s{0.0};
  Pose2 truth;
  Pose2 estimate;
  Eigen::Matrix3d covariance{Eigen::Matrix3d::Zero()};
};

struct PoseNees {
  double pose{0.0};      // 3 DOF
  double position{0.0};  // 2 DOF
  double heading{0.0};   // 1 DOF
  bool valid{false};     // false when the covariance is not positive definite
};

// True when P is symmetric positive definite in a sense that survives rounding: finite, and
// its correlation matrix D^{-1/2} P D^{-1/2} has its smallest eigenvalue above 1e-9. The
// first step's covariance (one encoder interval of noise: rank 2, 10⁻⁴⁴ m²) passes a plain
// Cholesky but is singular; its NEES (8298 in one run) says nothing about the filter.
bool IsPositiveDefinite(const Eigen::Matrix3d& P);

PoseNees ComputePoseNees(const Pose2& truth, const Pose2& estimate, const Eigen::Matrix3d& P);

struct TrajectoryMetrics {
  double ate_rmse_m{0.0};
  double final_position_error_m{0.0};
  double final_heading_error_rad{0.0};
  double rpe_translation_per_m{0.0};  // m of error per m travelled (RMS)
  double rpe_heading_rad_per_m{0.0};  // rad of error per m travelled (RMS)
  double distance_m{0.0};             // true travel
  // Time averages of ε(k) over steps with time ≥ nees_start_time_s and a positive definite
  // covariance; the steps left out for their covariance are counted, never averaged in.
  double mean_nees_pose{0.0};
  double mean_nees_position{0.0};
  double mean_nees_heading{0.0};
  int nees_steps{0};
  int nees_steps_excluded{0};
};

// The same metrics one sample at a time, in time order, without keeping the trajectory:
// sums for ATE and NEES, and for the RPE only the samples of the last metre of true travel
// (a start waits for the first later sample ≥ 1 m of travel away). Finish() gives what
// EvaluateTrajectory gives for the samples added, bit for bit (the same sums in the same
// order; EvaluateTrajectory is this class).
class TrajectoryAccumulator {
 public:
  explicit TrajectoryAccumulator(double nees_start_time_s = 0.0)
      : nees_start_time_s_(nees_start_time_s) {}
  void Add(const TrajectorySample& s);
  TrajectoryMetrics Finish() const;
  std::int64_t samples() const { return count_; }

 private:
  struct Pending {  // a start of the RPE that has no end yet
    double travel_m;
    Pose2 truth, estimate;
  };
  double nees_start_time_s_;
  TrajectoryMetrics m_;  // NEES sums until Finish()
  std::int64_t count_{0};
  double sq_{0.0};
  double travel_m_{0.0};
  Pose2 last_truth_, last_estimate_;
  std::deque<Pending> pending_;
  double rpe_t_{0.0}, rpe_r_{0.0};
  int rpe_n_{0};
};

TrajectoryMetrics EvaluateTrajectory(std::span<const TrajectorySample> samples,
                                     double nees_start_time_s = 0.0);

}  // namespace irslam::slam
