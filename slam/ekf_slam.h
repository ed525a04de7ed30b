// The joint-state EKF / FEJ-EKF SLAM filter (SPEC §5.4): robot pose, walls, corners and
// cloned poses in one Gaussian, with prediction from encoder counts, beam updates, state
// augmentation and removal. A value type: copying it copies the whole belief (a scenario
// hypothesis owns one), and it holds no pointers into itself.
//
// State x = [x_r, y_r, θ_r, features…], covariance P (dense, Eigen dynamic).
//   Predict:  x_r ← f(x_r, u);  P_rr ← F P_rr Fᵀ + F_u Q F_uᵀ;  P_rm ← F P_rm   (O(n))
//   Update (m beams, H sparse, R = diag((σ_rel ĥ_j)²)):
//     ν = z − h(x̂),  S = H P Hᵀ + R,  K = P Hᵀ S⁻¹,  x ← x + K ν
//     P ← (I − K H) P (I − K H)ᵀ + K R Kᵀ   (Joseph form, expanded to O(n² m), then
//     symmetrised), θ and φ entries re-wrapped.
//   Augment:  f = g(x, z):  P_ff = G_x P G_xᵀ + G_z R G_zᵀ,  P_f· = G_x P.
//
// Jacobians ("standard" | "fej"): the standard EKF evaluates F and H at the latest
// estimate. FEJ (Huang, Mourikis, Roumeliotis 2008) uses
//   Φ = [[1, 0, −(ŷ_{k+1|k} − ŷ_{k|k−1})], [0, 1, x̂_{k+1|k} − x̂_{k|k−1}], [0, 0, 1]]
// built from the propagated (prior) positions, and evaluates H at the robot's prior
// x̂_{k|k−1} and each feature's first estimate. Means, residuals and F_u always use the
// latest estimate.
#pragma once

#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "core/pose2.h"
#include "core/vec2.h"
#include "slam/corner_model.h"
#include "slam/robot_model.h"

namespace irslam::slam {

enum class JacobianMode { kStandard, kFej };

// "standard" | "fej"; throws std::invalid_argument naming the expected values otherwise.
JacobianMode ParseJacobianMode(std::string_view name);

// kAxis: the direction α of one axis family of the rectilinear prior (rectilinear.h), 1 entry.
enum class StateKind { kWall, kConcaveCorner, kConvexCorner, kPoseClone, kAxis };

// The corner type of a corner block's kind.
inline CornerType CornerTypeOf(StateKind kind) {
  return kind == StateKind::kConcaveCorner ? CornerType::kConcave : CornerType::kConvex;
}

// The entries of a block of that kind.
inline int DimOf(StateKind kind) {
  return kind == StateKind::kWall ? 2 : kind == StateKind::kAxis ? 1 : 3;
}

// One block of the state vector after the robot pose.
struct StateBlock {
  int id{-1};                 // stable id, never reused within one filter
  StateKind kind{StateKind::kWall};
  int offset{0};              // index of its first entry in x
  int dim{0};                 // 2 for walls, 3 otherwise
  Eigen::Vector3d first_estimate{Eigen::Vector3d::Zero()};  // FEJ linearisation point
  // Walls only: the wall's state is (d, φ) of the line {p : n(φ)·(p − anchor) = d}, a point
  // of the wall where it was first seen (wall_model.h). Anchoring keeps the lever arm of φ
  // at the robot's distance from that point instead of the world origin's (which can be
  // 10 m away in an apartment): with (r, φ) about the origin a first-estimate error of a
  // degree moves the FEJ linearisation point by |n·o|·δφ ≈ 15 cm at 8 m, and the range
  // Jacobian's r and φ terms, which nearly cancel, lose their sign.
  Vec2 anchor;
  // Observed extent (see MapFeature): wall [s_min, s_max] along u(φ_w) from the anchor's
  // foot point on the line; corner: a_max along A (extent_min_m), b_max along B
  // (extent_max_m).
  double extent_min_m{0.0};
  double extent_max_m{0.0};
};

// One linearised beam on one feature: what a hypothesis tester needs to gate and score it
// without committing the update.
struct BeamObservation {
  int feature_id{-1};
  CornerSegment segment{CornerSegment::kA};  // corners only
  int sensor{0};
  double range_m{0.0};      // z
  double predicted_m{0.0};  // h(x̂)
  double nu{0.0};           // z − h(x̂)
  double R{0.0};            // σ(h(x̂))² (range_noise.h)
  bool valid{false};        // geometric validity at the latest estimate
  double along_m{0.0};      // hit position along the feature (RangePrediction::along_m)
  int feature_offset{0};
  int feature_dim{0};
  Eigen::RowVector3d H_pose{Eigen::RowVector3d::Zero()};
  Eigen::RowVector3d H_feature{Eigen::RowVector3d::Zero()};
};

// Walls and corners: the blocks that are the map (not pose clones, not axis directions).
inline bool IsMapFeature(const StateBlock& b) {
  return b.kind == StateKind::kWall || b.kind == StateKind::kConcaveCorner ||
         b.kind == StateKind::kConvexCorner;
}

class EkfSlam {
 public:
  EkfSlam(RobotModel robot, OdometryNoise odometry, JacobianMode mode, Pose2 start,
          const Eigen::Matrix3d& start_covariance = Eigen::Matrix3d::Zero(),
          double max_incidence_rad = kDefaultMaxIncidenceRad);

  // Propagates the pose by one encoder interval.
  void Predict(double counts_left, double counts_right);

  // Linearises one beam on feature `feature_id` (segment ignored for walls).
  BeamObservation PredictBeam(int feature_id, CornerSegment segment, int sensor,
                              double range_m) const;
  // S = H P Hᵀ + R of a set of beams (correlated through the pose and shared features).
  Eigen::MatrixXd InnovationCovariance(std::span<const BeamObservation> beams) const;
  // νᵀ S⁻¹ ν.
  double MahalanobisSquared(std::span<const BeamObservation> beams) const;
  // Joint update with all beams (all must be valid).
  void ApplyUpdate(std::span<const BeamObservation> beams);
  // Update with a dense Jacobian H (m × state_size()), residual ν = z − h(x̂) and noise R
  // (m × m), Joseph form: e.g. a constraint between features (R ≈ 0: two map lines are one).
  void ApplyLinearUpdate(const Eigen::MatrixXd& H, const Eigen::VectorXd& nu,
                         const Eigen::MatrixXd& R);

  // Appends a copy of the current robot pose (stochastic cloning); returns its id.
  int AddPoseClone();
  // Appends a feature of value `value` = g(x, z) with G_x (dim × state_size()) and the
  // measurement part G_z R G_zᵀ (dim × dim); returns its id. A wall's value is (d, φ)
  // about `anchor` (the origin by default: then d = r_w).
  int AddFeature(StateKind kind, const Eigen::VectorXd& value, const Eigen::MatrixXd& G_x,
                 const Eigen::MatrixXd& measurement_covariance, Vec2 anchor = {});
  // Removes a block; the joint covariance of the rest is kept.
  void RemoveState(int id);
  // Widens a feature's observed extent to include `along_m` on `segment`.
  void ExtendExtent(int id, CornerSegment segment, double along_m);
  void SetExtent(int id, double extent_min_m, double extent_max_m);

  const StateBlock* Find(int id) const;
  // Index in the state of the block's angle entry (φ_w, φ_c, a clone's θ, α).
  static int AngleIndex(const StateBlock& b);
  Eigen::VectorXd value(int id) const;  // the block's current estimate
  const std::vector<StateBlock>& blocks() const { return blocks_; }

  int state_size() const { return static_cast<int>(x_.size()); }
  const Eigen::VectorXd& mean() const { return x_; }
  const Eigen::MatrixXd& covariance() const { return P_; }
  Pose2 pose() const { return {x_(0), x_(1), x_(2)}; }
  Eigen::Matrix3d pose_covariance() const { return P_.topLeftCorner<3, 3>(); }
  // Robot states: the pose (3), then the wheel radius errors (ε_L, ε_R) when estimated.
  int robot_dim() const { return robot_dim_; }
  // x̂_{k|k−1}: the latest propagated pose (FEJ linearisation point of the robot).
  const Eigen::Vector3d& pose_prior() const { return pose_prior_; }
  // The last propagation Jacobian used (Φ for FEJ, F_x for standard).
  const Eigen::Matrix3d& last_propagation_jacobian() const { return last_F_; }
  JacobianMode mode() const { return mode_; }
  const RobotModel& robot() const { return robot_; }

 private:
  // The update given M = P Hᵀ and S = H P Hᵀ + R: gain, mean, Joseph-form covariance.
  void JosephUpdate(const Eigen::MatrixXd& M, const Eigen::MatrixXd& S, const Eigen::VectorXd& nu);
  void WrapAngles();

  RobotModel robot_;
  OdometryNoise odometry_;
  JacobianMode mode_;
  double max_incidence_rad_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
  std::vector<StateBlock> blocks_;
  Eigen::Vector3d pose_prior_;
  Eigen::Matrix3d last_F_{Eigen::Matrix3d::Identity()};
  int next_id_{0};
  int robot_dim_{3};
};

}  // namespace irslam::slam
