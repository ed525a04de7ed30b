// Projecting a Jacobian off the map's unobservable directions. Used by the line fusion under
// FEJ (scenario/line_fusion.h) and by EkfSlam's "oc" linear updates (ekf_slam.h).
#pragma once

#include <algorithm>

#include <Eigen/Core>
#include <Eigen/SVD>

namespace irslam::slam {

// The observability-constrained Jacobian (Huang, Mourikis & Roumeliotis, "Observability-based
// rules for designing consistent EKF SLAM estimators", IJRR 2010): the H' closest to H in
// the Frobenius norm with H'·N = 0, i.e. H (I − Q Qᵀ) for an orthonormal basis Q of N's
// columns (rank-deficient N allowed: a direction no column spans is kept).
// Any Eigen matrix types (the fusion's are fixed-capacity: two blocks' ≤ 6 columns, no heap).
// Q: N's left singular vectors whose singular value exceeds 1e-9 · max(1, σ₁), in order.
template <class NMatrix>
Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, NMatrix::MaxRowsAtCompileTime,
              NMatrix::MaxColsAtCompileTime>
OrthonormalGaugeBasis(const NMatrix& N) {
  static_assert(NMatrix::ColsAtCompileTime == Eigen::Dynamic,
                "JacobiSVD's thin U needs a dynamic number of columns");
  const Eigen::JacobiSVD<NMatrix> svd(N, Eigen::ComputeThinU);
  const auto& sv = svd.singularValues();
  Eigen::Index rank = 0;
  while (rank < sv.size() && sv(rank) > 1e-9 * std::max(1.0, sv(0))) ++rank;
  return svd.matrixU().leftCols(rank);
}
// H (I − Q Qᵀ), one column of Q after the other.
template <class HMatrix, class QMatrix>
HMatrix ProjectOutGauge(const HMatrix& H, const QMatrix& Q) {
  HMatrix out = H;
  for (Eigen::Index k = 0; k < Q.cols(); ++k) {
    const auto q = Q.col(k);
    out -= (out * q) * q.transpose();
  }
  return out;
}
template <class HMatrix, class NMatrix>
HMatrix ObservabilityConstrained(const HMatrix& H, const NMatrix& N) {
  return ProjectOutGauge(H, OrthonormalGaugeBasis(N));
}

}  // namespace irslam::slam
