// Delayed wall initialisation (SPEC §5.4): hit points of one unmapped wall are collected
// over a short travel window with the robot pose of each sample cloned into the filter
// (stochastic cloning), fitted by total least squares, and the wall is added with its full
// joint covariance once its direction is certain enough.
//
//   p_j = o(x_{c_j}, s_j) + z_j u(β_j)                     (hit point of sample j)
//   (r_w, φ_w) = TLS(p_1..p_m)
//   G_x = Σ_j ∂TLS/∂p_j · ∂p_j/∂x_{c_j}   (clone columns),   G_z R G_zᵀ = Σ_j g_j g_jᵀ R_j
//   with g_j = ∂TLS/∂p_j · u(β_j),  R_j = (σ_rel z_j)².
//   Ready when the direction is known relative to the robot — σ_φ|pose, the φ entry of P_ff
//   conditioned on the robot's current pose (P_ff − P_fp P_pp⁻¹ P_pf), is at most
//   max_direction_sigma_rad — and enough samples are in. The condition asks what SPEC §5.4
//   asks of the fit (that the window's geometry fixes the wall's direction, not a two-beam
//   snapshot's tens of degrees); the robot's own heading uncertainty, which the wall shares
//   with the robot, is no reason to wait: it is carried in the joint covariance either way,
//   and waiting for it to shrink would wait for ever when nothing else can shrink it — with
//   wheel-radius states the absolute heading σ passes 5° on a long run in open floor, and
//   then no wall was ever added again (docs/estimator_extensions.md).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/angle.h"
#include "slam/ekf_slam.h"

namespace irslam::slam {

struct WallInitOptions {
  double max_direction_sigma_rad{DegToRad(5.0)};  // SPEC §5.4 default
  int min_samples{12};            // hit points before a fit is tried: a full window, since FEJ
                                  // linearises at this first estimate for good
  int max_samples{12};            // window length (oldest dropped); caps the clone count
  double sample_spacing_m{0.05};  // robot travel between samples of one wall
  double timeout_m{1.0};          // pending wall forgotten after this travel without a hit
  double min_spread_m{0.08};      // hit points must span at least this along the fit line
};

// The hit points collected so far for one wall not yet in the map (a value type).
struct PendingWall {
  struct Sample {
    int clone_id{-1};  // EkfSlam pose clone of the robot at the scan
    int sensor{0};
    double range_m{0.0};
  };
  std::vector<Sample> samples;
  double last_sample_odometer_m{-1e9};
};

// A fitted wall ready to be augmented (as the line about the origin).
struct WallCandidate {
  Eigen::Vector2d wall;                // (r_w, φ_w)
  Eigen::MatrixXd G_x;                 // 2 × state size
  Eigen::Matrix2d measurement_cov;     // G_z R G_zᵀ
  double direction_sigma_rad{0.0};           // √(P_ff)_{φφ}: absolute, pose included
  double relative_direction_sigma_rad{0.0};  // σ_φ conditioned on the current robot pose
  double extent_min_m{0.0}, extent_max_m{0.0};  // hit points along u(φ_w)
  Vec2 centroid;                       // of the hit points: the anchor of the wall's state
};

// Fits the pending wall; nullopt when it has fewer than two usable points or no direction.
std::optional<WallCandidate> FitPendingWall(const EkfSlam& filter, const PendingWall& pending);

// True when the candidate satisfies the options (samples, spread, direction σ).
bool WallCandidateReady(const WallCandidate& candidate, const PendingWall& pending,
                        const WallInitOptions& options);

// Adds the wall to the filter (full joint covariance, extent set), anchored at the centroid
// of its hit points (ekf_slam.h; there d = 0 and d, φ are uncorrelated); returns its id.
int AddWall(EkfSlam& filter, const WallCandidate& candidate);

// Removes every pose clone no pending wall refers to.
void RemoveUnusedClones(EkfSlam& filter, const std::vector<const PendingWall*>& pending);

}  // namespace irslam::slam
