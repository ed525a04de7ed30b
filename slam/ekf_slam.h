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
//
// "oc" (observability-constrained; the rule of Huang, Mourikis & Roumeliotis 2010, H N = 0
// and Φ N_k = N_{k+1}, met with the latest estimate's Jacobians): F and H are evaluated at the
// latest estimate as in the standard EKF, and the unobservable directions N (n × 3: global
// translation x, y and rotation about the origin) are carried with the state: N_r ← F_r N_r at
// every predict, N_f = G_x N for a new block, rows dropped with their block. Every measurement
// Jacobian is replaced by the nearest one (least squares on its non-zero columns S) with
// H N = 0:   H_S ← H_S − (H_S N_S)(N_Sᵀ N_S)⁺ N_Sᵀ.
// So, as under FEJ, no measurement gains information along N, while every Jacobian stays the
// latest estimate's up to that projection. FEJ's Φ is built from prior positions, which the
// updates move step by step; where the corrections are large it maps the heading's
// uncertainty wrongly, and with the wheel radii estimated such runs diverge
// (docs/estimator_extensions.md "Observability-constrained EKF").
//
// Compressed representation (EkfSlamOptions::compressed, Guivant & Nebot 2001; see
// docs/compressed_ekf.md). The same estimate, at a per-step cost that does not grow with the
// map: the state is split into an active part A (robot states, pose clones, axis directions
// and the map features whose observed extent lies within `active_radius_m` of the estimated
// pose) and a passive part B. Local steps touch only A, O(n_A²), and gather their effect on B
// relative to the cross covariance P_A₀B of the last global update:
//   P_AB = Φ P_A₀B,   P_BB = P_BB⁰ − P_BA₀ ψ P_A₀B,   x_B = x_B⁰ + P_BA₀ μ,
//   predict: Φ ← F Φ;   update (H zero on B): ψ += (HΦ)ᵀ S⁻¹ (HΦ), μ += (HΦ)ᵀ S⁻¹ ν,
//   Φ ← Φ − K_A (HΦ);   augmentation f = g(x_A, z): Φ_f = G_A Φ.
// A global update (O(n_B² n_A)) evaluates these, re-chooses A and restarts Φ = I, ψ = 0,
// μ = 0. It happens when a step touches B (a beam, a linear update or an augmentation with
// non-zero columns there), when a passive feature comes within `enter_radius_m` or an active
// one leaves `leave_radius_m` (checked every `recheck_distance_m` of travel), and when the
// whole covariance() is read. mean() of B needs only x_B ← x_B + P_BA₀ μ (O(n_B n_A), once
// after each update that is read); CovarianceEntry/CovarianceOf read single entries of B
// from the formulas above without a global update. P_BB⁰ and P_A₀B are immutable and shared
// between copies (a hypothesis branch copies O(n_A²) + O(n), not P).
#pragma once

#include <memory>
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

enum class JacobianMode { kStandard, kFej, kObservabilityConstrained };

// "standard" (or "ekf") | "fej" | "oc"; throws std::invalid_argument naming the expected
// values otherwise.
JacobianMode ParseJacobianMode(std::string_view name);
// The estimator's name of a mode: "ekf", "fej", "oc".
std::string_view EstimatorName(JacobianMode mode);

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

// The compressed representation (see the top of this file). Any choice of radii gives the
// same estimate; they move cost between local steps (n_A²) and global updates (n_B² n_A).
struct CompressedOptions {
  bool enabled{false};
  // Made active at a global update: the IR reach (0.8 m range + 0.17 m rim) plus about 1 m
  // of travel.
  double active_radius_m{2.0};
  // A passive feature this close starts a global update (before a beam can touch it).
  double enter_radius_m{1.25};
  // An active feature this far starts a global update (A would otherwise only grow).
  double leave_radius_m{3.0};
  // Travel of the estimated pose between two checks of the radii.
  double recheck_distance_m{0.25};
};

struct EkfSlamOptions {
  double max_incidence_rad{kDefaultMaxIncidenceRad};
  CompressedOptions compressed;
};

class EkfSlam {
 public:
  EkfSlam(RobotModel robot, OdometryNoise odometry, JacobianMode mode, Pose2 start,
          const Eigen::Matrix3d& start_covariance = Eigen::Matrix3d::Zero(),
          double max_incidence_rad = kDefaultMaxIncidenceRad);
  EkfSlam(RobotModel robot, OdometryNoise odometry, JacobianMode mode, Pose2 start,
          const Eigen::Matrix3d& start_covariance, const EkfSlamOptions& options);

  // Propagates the pose by one encoder interval.
  void Predict(double counts_left, double counts_right);
  // … with `extra_count_covariance` (counts², left/right) added to the odometry's Q for this
  // interval: the wheel slip of a contact episode (slam/contact_slip.h).
  void Predict(double counts_left, double counts_right,
               const Eigen::Matrix2d& extra_count_covariance);

  // Linearises one beam on feature `feature_id` (segment ignored for walls).
  BeamObservation PredictBeam(int feature_id, CornerSegment segment, int sensor,
                              double range_m) const;
  // PredictBeam's prediction at the latest estimate alone (`latest`: range, validity, where
  // the beam meets the feature; no FEJ Jacobians), for rejecting features before
  // linearising, with what PredictBeam needs to finish it (the spot's ray), so that a feature
  // that passes is not predicted again: PredictBeam(PredictBeamStart(id, segment, sensor),
  // range) is PredictBeam(id, segment, sensor, range), bit for bit, while the filter is
  // unchanged in between.
  struct BeamStart {
    int feature_id{-1};
    CornerSegment segment{CornerSegment::kA};
    int sensor{0};
    int ray{0};
    RangePrediction latest;
  };
  BeamStart PredictBeamStart(int feature_id, CornerSegment segment, int sensor) const;
  BeamObservation PredictBeam(const BeamStart& start, double range_m) const;
  // S = H P Hᵀ + R of a set of beams (correlated through the pose and shared features).
  Eigen::MatrixXd InnovationCovariance(std::span<const BeamObservation> beams) const;
  // νᵀ S⁻¹ ν.
  double MahalanobisSquared(std::span<const BeamObservation> beams) const;
  // Joint update with all beams (all must be valid).
  void ApplyUpdate(std::span<const BeamObservation> beams);
  // Update with a dense Jacobian H (m × state_size()), residual ν = z − h(x̂) and noise R
  // (m × m), Joseph form: e.g. a constraint between features (R ≈ 0: two map lines are one).
  // "oc": H is first projected onto N's complement on its non-zero columns (see the top).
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
  // The current mean (compressed: applies the passive part's pending correction first).
  const Eigen::VectorXd& mean() const {
    if (mu_dirty_) FlushPassiveMean();
    return x_;
  }
  // The whole current covariance (compressed: assembled, O(n² n_A) after a change; prefer
  // CovarianceEntry/CovarianceOf/CovarianceBlock for a few entries). The reference stays valid
  // until the next call on this filter.
  const Eigen::MatrixXd& covariance() const;
  // P(i, j), P(I, I) and the block P(offset:offset+dim, same) without a global update.
  double CovarianceEntry(int i, int j) const;
  Eigen::MatrixXd CovarianceOf(const std::vector<int>& indices) const;
  Eigen::MatrixXd CovarianceBlock(int offset, int dim) const;
  // G P Gᵀ for G (k × state_size()) from the entries of G's non-zero columns only.
  Eigen::MatrixXd ProjectedCovariance(const Eigen::MatrixXd& G) const;
  Pose2 pose() const { return {x_(0), x_(1), x_(2)}; }
  // The covariance of the robot's true pose about pose(): the state's P_rr, plus, when
  // OdometryNoise::count_quantisation is set, the bounded error of the counts' floors
  // (CountQuantisationCovariance at the estimated heading). That part is not a state and is
  // not propagated; beams are linearised at the state's pose without it: it moves a range
  // by about 0.5 mm (2 mm at 70° incidence) against the beam's σ of 10 mm and more.
  Eigen::Matrix3d pose_covariance() const;
  // Robot states: the pose (3), then the wheel radius errors (ε_L, ε_R) when estimated.
  int robot_dim() const { return robot_dim_; }
  // x̂_{k|k−1}: the latest propagated pose (FEJ linearisation point of the robot).
  const Eigen::Vector3d& pose_prior() const { return pose_prior_; }
  // The last propagation Jacobian used (Φ for FEJ, F_x for standard).
  const Eigen::Matrix3d& last_propagation_jacobian() const { return last_F_; }
  JacobianMode mode() const { return mode_; }
  // kObservabilityConstrained: the propagated unobservable directions (n × 3).
  const Eigen::MatrixXd& unobservable_directions() const { return N_; }
  const RobotModel& robot() const { return robot_; }

  bool compressed() const { return options_.compressed.enabled; }
  const EkfSlamOptions& options() const { return options_; }
  // Compressed: entries of the active part and global updates performed so far (0 if dense).
  int active_size() const { return static_cast<int>(active_.size()); }
  int global_updates() const { return global_updates_; }
  bool IsActive(int index) const { return !compressed() || where_[index] >= 0; }
  // Compressed: performs a global update now (and re-chooses A); dense: nothing.
  void GlobalUpdate();

 private:
  // The immutable passive part of the last global update, shared between copies.
  struct PassiveBase {
    Eigen::MatrixXd P_BB;  // n_B⁰ × n_B⁰
    Eigen::MatrixXd P_AB;  // n_A⁰ × n_B⁰ (rows: the active slots of that global update)
  };

  // Compressed internals.
  void FlushPassiveMean() const;
  Eigen::MatrixXd AssembleCovariance() const;
  // Global update; the blocks with an entry flagged in `force` (size n, may be empty) are
  // made active whatever their distance.
  void Rebase(const std::vector<char>& force);
  // Global update first if an index flagged in `need` (size n) is passive.
  void EnsureActive(const std::vector<char>& need);
  void MaybeReselect();
  double FeatureDistance(const StateBlock& b, Vec2 p) const;
  void LocalUpdate(const Eigen::MatrixXd& H_A, const Eigen::VectorXd& nu,
                   const Eigen::MatrixXd& R);
  void RebuildWhere();
  void Changed() { cov_valid_ = false; }

  // The block of map feature `feature_id`; throws std::out_of_range naming `caller` when
  // there is none (no block of that id, or it is not a wall or a corner).
  const StateBlock& MapFeatureBlock(int feature_id, const char* caller) const;
  // "oc": H projected onto N's complement on its non-zero columns (see the top).
  Eigen::MatrixXd ObservabilityConstrained(const Eigen::MatrixXd& H) const;
  // The latest-estimate prediction of PredictBeamStart; `ray`: the spot's ray.
  RangePrediction LatestBeamRange(const StateBlock& block, CornerSegment segment, int sensor,
                                  int& ray) const;
  // The update given M = P Hᵀ and S = H P Hᵀ + R: gain, mean, Joseph-form covariance.
  void JosephUpdate(const Eigen::MatrixXd& M, const Eigen::MatrixXd& S, const Eigen::VectorXd& nu);
  void WrapAngles();

  RobotModel robot_;
  OdometryNoise odometry_;
  JacobianMode mode_;
  EkfSlamOptions options_;
  double max_incidence_rad_;
  mutable Eigen::VectorXd x_;  // compressed: x_B lags by P_BA₀ μ while mu_dirty_
  Eigen::MatrixXd P_;          // dense only
  // Compressed only.
  std::vector<int> active_;         // active slot → state index (robot states first)
  std::vector<int> passive_index_;  // passive base index → state index (−1: removed)
  std::vector<int> where_;          // state index → slot (≥ 0) or −1 − passive base index
  Eigen::MatrixXd P_AA_;            // current, n_A × n_A
  Eigen::MatrixXd Phi_;             // n_A × n_A⁰
  Eigen::MatrixXd Psi_;             // n_A⁰ × n_A⁰
  mutable Eigen::VectorXd mu_;      // n_A⁰
  mutable bool mu_dirty_{false};
  std::shared_ptr<const PassiveBase> passive_;  // null: no passive part
  mutable std::shared_ptr<Eigen::MatrixXd> cov_cache_;
  mutable bool cov_valid_{false};
  Vec2 last_check_;
  int global_updates_{0};
  std::vector<StateBlock> blocks_;
  Eigen::Vector3d pose_prior_;
  Eigen::Matrix3d last_F_{Eigen::Matrix3d::Identity()};
  // kObservabilityConstrained: the unobservable directions N (n × 3: translation x, y,
  // rotation), propagated through every Φ and augmentation G_x; every H is projected onto
  // N's orthogonal complement on its non-zero columns.
  Eigen::MatrixXd N_;
  int next_id_{0};
  int robot_dim_{3};
};

}  // namespace irslam::slam
