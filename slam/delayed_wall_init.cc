#include "slam/delayed_wall_init.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <Eigen/Cholesky>

#include "slam/feature_init.h"
#include "slam/range_noise.h"
#include "slam/range_prediction.h"
#include "slam/wall_model.h"

namespace irslam::slam {

std::optional<WallCandidate> FitPendingWall(const EkfSlam& filter, const PendingWall& pending) {
  const int m = static_cast<int>(pending.samples.size());
  if (m < 2) return std::nullopt;
  std::vector<Vec2> points;
  std::vector<HitPoint> hits;
  std::vector<int> offsets;
  Vec2 free_point{};
  for (const PendingWall::Sample& s : pending.samples) {
    const StateBlock* clone = filter.Find(s.clone_id);
    if (clone == nullptr) return std::nullopt;
    const Eigen::Vector3d pose = filter.mean().segment<3>(clone->offset);
    const SensorModel& sensor = filter.robot().sensors[s.sensor];
    hits.push_back(ComputeHitPoint(pose, sensor, s.range_m));
    points.push_back(hits.back().point);
    offsets.push_back(clone->offset);
    free_point += MakeBeamRay(pose, sensor).origin;
  }
  free_point = free_point / static_cast<double>(m);
  Vec2 centroid{};
  for (const Vec2& p : points) centroid += p;
  centroid = centroid / static_cast<double>(m);
  WallFit fit;
  try {
    fit = FitWallTls(points, free_point);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  WallCandidate c;
  c.wall = fit.wall;
  c.centroid = centroid;
  c.G_x = Eigen::MatrixXd::Zero(2, filter.state_size());
  c.measurement_cov.setZero();
  for (int j = 0; j < m; ++j) {
    const Eigen::Matrix2d J = fit.J_points.middleCols<2>(2 * j);
    c.G_x.middleCols<3>(offsets[j]) += J * hits[j].J_pose;
    const Eigen::Vector2d g = J * hits[j].J_range;
    c.measurement_cov += g * g.transpose() *
                         RangeVariance(filter.robot().sensors[pending.samples[j].sensor],
                                       pending.samples[j].range_m);
  }
  // The joint covariance of the fit (without its measurement part) and the current pose:
  // G = [G_x; E_pose], G P Gᵀ = [[G_x P G_xᵀ, P_fp], [P_pf, P_pp]].
  Eigen::MatrixXd G(5, filter.state_size());
  G.topRows<2>() = c.G_x;
  G.bottomRows<3>().setZero();
  G.bottomRows<3>().leftCols<3>().setIdentity();
  const Eigen::MatrixXd joint = filter.ProjectedCovariance(G);
  const Eigen::Matrix2d P_ff = joint.topLeftCorner<2, 2>() + c.measurement_cov;
  c.direction_sigma_rad = std::sqrt(std::max(0.0, P_ff(1, 1)));
  // σ_φ given the robot's current pose: P_φφ − P_φp P_pp⁻¹ P_pφ.
  const Eigen::Matrix3d P_pp = joint.bottomRightCorner<3, 3>();
  const Eigen::RowVector3d P_phi_p = joint.block<1, 3>(1, 2);
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(P_pp + 1e-15 * Eigen::Matrix3d::Identity());
  double relative_var = P_ff(1, 1);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && P_pp.trace() > 1e-18) {
    const Eigen::Vector3d gain = ldlt.solve(P_phi_p.transpose());
    if (gain.allFinite()) relative_var -= P_phi_p.dot(gain);
  }
  c.relative_direction_sigma_rad = std::sqrt(std::clamp(relative_var, 0.0, P_ff(1, 1)));
  const Vec2 u = UnitVector(c.wall(1));
  c.extent_min_m = std::numeric_limits<double>::infinity();
  c.extent_max_m = -std::numeric_limits<double>::infinity();
  for (const Vec2& p : points) {
    c.extent_min_m = std::min(c.extent_min_m, Dot(u, p));
    c.extent_max_m = std::max(c.extent_max_m, Dot(u, p));
  }
  return c;
}

bool WallCandidateReady(const WallCandidate& candidate, const PendingWall& pending,
                        const WallInitOptions& options) {
  return static_cast<int>(pending.samples.size()) >= options.min_samples &&
         candidate.extent_max_m - candidate.extent_min_m >= options.min_spread_m &&
         candidate.relative_direction_sigma_rad <= options.max_direction_sigma_rad;
}

int AddWall(EkfSlam& filter, const WallCandidate& candidate) {
  const Vec2 anchor = candidate.centroid;
  const Eigen::Matrix2d J = WallAboutAnchorJacobian(candidate.wall(1), anchor);
  const int id = filter.AddFeature(StateKind::kWall, WallAboutAnchor(candidate.wall, anchor),
                                   J * candidate.G_x,
                                   J * candidate.measurement_cov * J.transpose(), anchor);
  const double shift = Dot(UnitVector(candidate.wall(1)), anchor);
  filter.SetExtent(id, candidate.extent_min_m - shift, candidate.extent_max_m - shift);
  return id;
}

void RemoveUnusedClones(EkfSlam& filter, const std::vector<const PendingWall*>& pending) {
  std::set<int> used;
  for (const PendingWall* p : pending) {
    for (const PendingWall::Sample& s : p->samples) used.insert(s.clone_id);
  }
  std::vector<int> unused;
  for (const StateBlock& b : filter.blocks()) {
    if (b.kind == StateKind::kPoseClone && !used.contains(b.id)) unused.push_back(b.id);
  }
  for (int id : unused) filter.RemoveState(id);
}

}  // namespace irslam::slam
