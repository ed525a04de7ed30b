// Specifies the merge test (slam/scenario/branch_merge.h) against the plain formulation it
// replaced: a yes/no on dᵀP⁻¹d, so its cheaper arithmetic must round exactly as Eigen's LDLT
// on MatrixXd does, or a merge decision (and the estimate) could change.
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "core/angle.h"
#include "slam/estimator_def.h"
#include "slam/map_lines.h"
#include "slam/scenario/branch_merge.h"
#include "slam/wall_model.h"

namespace irslam::slam::scenario {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

double ReferenceMahalanobis(const Eigen::VectorXd& d, const Eigen::MatrixXd& P) {
  return d.dot(P.ldlt().solve(d));
}

// MapsAgree as it was written before it was made cheaper (MatrixXd throughout, one
// factorisation per pair).
bool ReferenceMapsAgree(const ScenarioBranch& a, const ScenarioBranch& b,
                        const ScenarioOptions& o) {
  struct View {
    StateKind kind;
    int offset, dim;
    Vec2 anchor;
  };
  const EkfSlam& fa = a.filter;
  const EkfSlam& fb = b.filter;
  Eigen::Vector3d dpose = fa.mean().head<3>() - fb.mean().head<3>();
  dpose(2) = WrapAngle(dpose(2));
  if (ReferenceMahalanobis(dpose, fa.pose_covariance()) > o.merge_pose_chi2) return false;
  std::vector<View> va, vb;
  for (const StateBlock& s : fa.blocks()) {
    if (IsMapFeature(s)) va.push_back({s.kind, s.offset, s.dim, s.anchor});
  }
  for (const StateBlock& s : fb.blocks()) {
    if (IsMapFeature(s)) vb.push_back({s.kind, s.offset, s.dim, s.anchor});
  }
  if (va.size() != vb.size()) return false;
  std::vector<bool> used(vb.size(), false);
  for (const View& x : va) {
    bool matched = false;
    for (std::size_t j = 0; j < vb.size() && !matched; ++j) {
      if (used[j] || vb[j].kind != x.kind) continue;
      Eigen::VectorXd other = fb.mean().segment(vb[j].offset, x.dim);
      if (x.kind == StateKind::kWall) {
        other.head<2>() = WallAboutAnchor(WallAboutOrigin(other.head<2>(), vb[j].anchor), x.anchor);
      }
      Eigen::VectorXd d = fa.mean().segment(x.offset, x.dim) - other;
      d(x.dim - 1) = WrapAngle(d(x.dim - 1));
      const double gate = x.kind == StateKind::kWall ? o.merge_wall_chi2 : o.merge_corner_chi2;
      if (ReferenceMahalanobis(d, fa.CovarianceBlock(x.offset, x.dim)) <= gate) {
        used[j] = true;
        matched = true;
      }
    }
    if (!matched) return false;
  }
  return true;
}

// A random covariance of `n` entries: scales from 1e-12 to 1e2, and every third one with
// two entries correlated to within 1e-6 of singular.
Eigen::MatrixXd RandomCovariance(int n, std::mt19937_64& rng, int t) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> exponent(-6.0, 1.0);
  Eigen::MatrixXd A(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = g(rng) * std::pow(10.0, exponent(rng));
  }
  Eigen::MatrixXd P = A * A.transpose();
  if (t % 3 == 0) P(n - 1, 0) = P(0, n - 1) = (1.0 - 1e-6) * std::sqrt(P(0, 0) * P(n - 1, n - 1));
  return P;
}

TEST(BranchMergeTest, SmallFactorisationsRoundAsMatrixXd) {
  // The premise of branch_merge.cc: Matrix2d's LDLT and a dynamic-size type with a fixed
  // maximum of 3 give the bits of MatrixXd's dᵀP⁻¹d.
  using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
  using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
  std::mt19937_64 rng(14);
  std::normal_distribution<double> g;
  int differ2 = 0, differ3 = 0;
  for (int t = 0; t < 200000; ++t) {
    const int n = 2 + t % 2;
    const Eigen::MatrixXd P = RandomCovariance(n, rng, t / 2);
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i) d(i) = g(rng) * std::sqrt(P(i, i)) * 3.0;
    const double reference = ReferenceMahalanobis(d, P);
    if (n == 2) {
      const Eigen::Matrix2d P2 = P;
      const Eigen::Vector2d d2 = d;
      differ2 += !SameBits(d2.dot(P2.ldlt().solve(d2)), reference);
    } else {
      const Eigen::LDLT<Small> ldlt{Small(P)};
      const SmallVector ds = d;
      differ3 += !SameBits(ds.dot(ldlt.solve(ds)), reference);
    }
  }
  EXPECT_EQ(differ2, 0);
  EXPECT_EQ(differ3, 0);
}

TEST(BranchMergeTest, DecidesAsThePlainFormulation) {
  // Random pairs of maps (walls and corners, the second map the first moved by about the
  // merge gates, sometimes with a feature missing or of another kind): the same decision.
  EstimatorDef def;
  def.jacobians = JacobianMode::kFej;
  def.robot.sensors = DefaultIrSensors();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::uniform_int_distribution<int> kinds(0, 2);
  int agree = 0, differ = 0, trials = 0;
  for (; trials < 3000; ++trials) {
    EkfSlam base(def.robot, def.odometry, JacobianMode::kFej, {0.1, 0.2, 0.3},
                 Eigen::Vector3d(1e-4, 2e-4, 1e-3).asDiagonal());
    const int features = 1 + trials % 5;
    std::vector<StateKind> kind;
    for (int k = 0; k < features; ++k) {
      const int c = kinds(rng);
      kind.push_back(c == 0 ? StateKind::kWall
                            : c == 1 ? StateKind::kConcaveCorner : StateKind::kConvexCorner);
    }
    ScenarioBranch a(base), b(base);
    const double spread = std::pow(10.0, -1.0 + 0.5 * (trials % 4));  // 0.1σ … 3σ
    for (int k = 0; k < features; ++k) {
      const int dim = DimOf(kind[k]);
      Eigen::VectorXd value(dim);
      for (int i = 0; i < dim; ++i) value(i) = g(rng);
      const Eigen::MatrixXd cov = RandomCovariance(dim, rng, trials + k) + 1e-8 * Eigen::MatrixXd::Identity(dim, dim);
      Eigen::MatrixXd G = Eigen::MatrixXd::Zero(dim, a.filter.state_size());
      G(0, 0) = 0.1;  // correlated with the pose
      const Vec2 anchor{g(rng), g(rng)};
      a.filter.AddFeature(kind[k], value, G, cov, anchor);
      Eigen::VectorXd moved = value;
      const Eigen::MatrixXd L = cov.llt().matrixL();
      Eigen::VectorXd z(dim);
      for (int i = 0; i < dim; ++i) z(i) = g(rng) * spread;
      moved += L * z;
      const bool swap_kind = trials % 17 == 0 && k == 0;
      const StateKind kb = swap_kind && kind[k] != StateKind::kWall
                               ? (kind[k] == StateKind::kConcaveCorner ? StateKind::kConvexCorner
                                                                       : StateKind::kConcaveCorner)
                               : kind[k];
      if (trials % 23 == 0 && k == features - 1) continue;  // one feature fewer
      Eigen::MatrixXd Gb = Eigen::MatrixXd::Zero(dim, b.filter.state_size());
      Gb(0, 0) = 0.1;
      b.filter.AddFeature(kb, moved, Gb, cov, anchor);
    }
    const bool expected = ReferenceMapsAgree(a, b, def.scenario);
    EXPECT_EQ(MapsAgree(a, b, def.scenario), expected) << "trial " << trials;
    EXPECT_EQ(MapsAgree(b, a, def.scenario), ReferenceMapsAgree(b, a, def.scenario))
        << "trial " << trials;
    (expected ? agree : differ) += 1;
  }
  // Both answers are exercised.
  EXPECT_GT(agree, trials / 10);
  EXPECT_GT(differ, trials / 10);
}

}  // namespace
}  // namespace irslam::slam::scenario
