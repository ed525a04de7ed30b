#include "slam/scenario/branch_merge.h"

#include <array>
#include <optional>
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

// The merge test is a yes/no on d ᵀP⁻¹d against a gate, so its arithmetic is kept bit for bit
// that of Eigen's LDLT on MatrixXd (the test before this file was made cheaper): 3 × 3 blocks
// (pose, corners) in a dynamic-size type with a fixed maximum (no heap; Eigen's fixed-size
// 3 × 3 LDLT rounds differently in about 1 case in 7), 2 × 2 blocks (walls) in Matrix2d, which
// rounds as MatrixXd does (tests/slam/scenario/branch_merge_test.cc compares both on random
// matrices).
using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;

// d ᵀP⁻¹d of a 2 or 3 entry difference with one factorisation of P used for many d.
class Mahalanobis {
 public:
  explicit Mahalanobis(const Small& P) : dim_(static_cast<int>(P.rows())) {
    if (dim_ == 2) {
      ldlt2_.compute(Eigen::Matrix2d(P));
    } else {
      ldlt_.compute(P);
    }
  }
  double operator()(const SmallVector& d) const {
    if (dim_ == 2) {
      const Eigen::Vector2d d2 = d;
      return d2.dot(ldlt2_.solve(d2));
    }
    return d.dot(ldlt_.solve(d));
  }

 private:
  int dim_;
  Eigen::LDLT<Eigen::Matrix2d> ldlt2_;
  Eigen::LDLT<Small> ldlt_;
};

// P(offset:offset+dim, same) of `f` (dense: the block itself, the values CovarianceBlock gives).
Small CovarianceBlockOf(const EkfSlam& f, int offset, int dim) {
  if (f.compressed()) return f.CovarianceBlock(offset, dim);
  return f.covariance().block(offset, offset, dim, dim);
}

}  // namespace

bool MapsAgree(const ScenarioBranch& a, const ScenarioBranch& b, const ScenarioOptions& o) {
  const EkfSlam& fa = a.filter;
  const EkfSlam& fb = b.filter;
  std::vector<FeatureView> va, vb;
  std::array<int, 5> count_a{}, count_b{};  // map features of each kind
  for (const StateBlock& s : fa.blocks()) {
    if (!IsMapFeature(s)) continue;
    va.push_back({s.kind, s.offset, s.dim, s.anchor});
    ++count_a[static_cast<int>(s.kind)];
  }
  for (const StateBlock& s : fb.blocks()) {
    if (!IsMapFeature(s)) continue;
    vb.push_back({s.kind, s.offset, s.dim, s.anchor});
    ++count_b[static_cast<int>(s.kind)];
  }
  // Cheap keys first: the same number of map features of each kind (the test below needs a
  // one-to-one match of kinds).
  if (count_a != count_b) return false;
  Eigen::Vector3d dpose = fa.mean().head<3>() - fb.mean().head<3>();
  dpose(2) = WrapAngle(dpose(2));
  if (Mahalanobis(Small(fa.pose_covariance()))(SmallVector(dpose)) > o.merge_pose_chi2) {
    return false;
  }
  std::vector<bool> used(vb.size(), false);
  const Eigen::VectorXd& mean_a = fa.mean();
  const Eigen::VectorXd& mean_b = fb.mean();
  for (const FeatureView& x : va) {
    bool matched = false;
    std::optional<Mahalanobis> test;  // P of a's feature, factorised once for every j
    const double gate = x.kind == StateKind::kWall ? o.merge_wall_chi2 : o.merge_corner_chi2;
    for (std::size_t j = 0; j < vb.size() && !matched; ++j) {
      if (used[j] || vb[j].kind != x.kind) continue;
      SmallVector other = mean_b.segment(vb[j].offset, x.dim);
      if (x.kind == StateKind::kWall) {  // b's wall about a's anchor
        other.head<2>() = WallAboutAnchor(WallAboutOrigin(other.head<2>(), vb[j].anchor), x.anchor);
      }
      SmallVector d = mean_a.segment(x.offset, x.dim) - other;
      d(x.dim - 1) = WrapAngle(d(x.dim - 1));
      if (!test) test.emplace(CovarianceBlockOf(fa, x.offset, x.dim));
      if ((*test)(d) <= gate) {
        used[j] = true;
        matched = true;
      }
    }
    if (!matched) return false;
  }
  return true;
}

}  // namespace irslam::slam::scenario
