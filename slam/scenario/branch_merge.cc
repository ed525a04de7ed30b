#include "slam/scenario/branch_merge.h"

#include <vector>

#include <Eigen/Cholesky>

#include "core/angle.h"
#include "slam/map_lines.h"
#include "slam/wall_model.h"

namespace irslam::slam::scenario {

namespace {

struct FeatureView {
  StateKind kind;
  int offset, dim;
  Vec2 anchor;  // walls
};

double MahalanobisOfDifference(const Eigen::VectorXd& d, const Eigen::MatrixXd& P) {
  return d.dot(P.ldlt().solve(d));
}

}  // namespace

bool MapsAgree(const ScenarioBranch& a, const ScenarioBranch& b, const ScenarioOptions& o) {
  const EkfSlam& fa = a.filter;
  const EkfSlam& fb = b.filter;
  Eigen::Vector3d dpose = fa.mean().head<3>() - fb.mean().head<3>();
  dpose(2) = WrapAngle(dpose(2));
  if (MahalanobisOfDifference(dpose, fa.pose_covariance()) > o.merge_pose_chi2) return false;
  std::vector<FeatureView> va, vb;
  for (const StateBlock& s : fa.blocks()) {
    if (IsMapFeature(s)) va.push_back({s.kind, s.offset, s.dim, s.anchor});
  }
  for (const StateBlock& s : fb.blocks()) {
    if (IsMapFeature(s)) vb.push_back({s.kind, s.offset, s.dim, s.anchor});
  }
  if (va.size() != vb.size()) return false;
  std::vector<bool> used(vb.size(), false);
  for (const FeatureView& x : va) {
    bool matched = false;
    for (std::size_t j = 0; j < vb.size() && !matched; ++j) {
      if (used[j] || vb[j].kind != x.kind) continue;
      Eigen::VectorXd other = fb.mean().segment(vb[j].offset, x.dim);
      if (x.kind == StateKind::kWall) {  // b's wall about a's anchor
        other.head<2>() = WallAboutAnchor(WallAboutOrigin(other.head<2>(), vb[j].anchor), x.anchor);
      }
      Eigen::VectorXd d = fa.mean().segment(x.offset, x.dim) - other;
      d(x.dim - 1) = WrapAngle(d(x.dim - 1));
      const double gate = x.kind == StateKind::kWall ? o.merge_wall_chi2 : o.merge_corner_chi2;
      const Eigen::MatrixXd P = fa.CovarianceBlock(x.offset, x.dim);
      if (MahalanobisOfDifference(d, P) <= gate) {
        used[j] = true;
        matched = true;
      }
    }
    if (!matched) return false;
  }
  return true;
}

}  // namespace irslam::slam::scenario
