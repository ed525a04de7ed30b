#include "slam/scenario/line_fusion.h"

#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "core/angle.h"
#include "slam/map_lines.h"
#include "slam/wall_model.h"

namespace irslam::slam::scenario {

bool MappedLineCovers(const EkfSlam& f, const Eigen::Vector2d& wall, double lo, double hi,
                      double max_angle_rad, const ScenarioOptions& o, int exclude_id) {
  const Vec2 u = UnitVector(wall(1)), n = Perp(u);
  const Vec2 mid = wall(0) * n + 0.5 * (lo + hi) * u;
  for (const MapLine& piece : MapLines(f)) {
    if (piece.block->id == exclude_id) continue;
    if (std::abs(WrapAngle(piece.wall(1) - wall(1))) > max_angle_rad) continue;
    if (std::abs(WallSignedDistance(piece.wall, mid)) > o.duplicate_offset_m) continue;
    const double ta = Dot(u, piece.a), tb = Dot(u, piece.b);
    if (hi >= std::min(ta, tb) - o.extent_margin_m && lo <= std::max(ta, tb) + o.extent_margin_m) {
      return true;
    }
  }
  return false;
}

int FuseCoincidentLines(ScenarioBranch& branch, const ScenarioOptions& o) {
  EkfSlam& f = branch.filter;
  const std::vector<MapLine> lines = MapLines(f);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    for (std::size_t j = i + 1; j < lines.size(); ++j) {
      const MapLine& x = lines[i];
      const MapLine& y = lines[j];
      if (x.block->id == y.block->id) continue;
      const auto key = std::make_pair(std::make_pair(x.block->id, x.segment),
                                      std::make_pair(y.block->id, y.segment));
      if (branch.fused_lines.contains(key)) continue;
      Eigen::Vector2d delta = x.wall - y.wall;
      delta(1) = WrapAngle(delta(1));
      if (delta.norm() < 1e-9) continue;  // one by construction (a chained corner's segment)
      if (std::abs(delta(1)) > o.duplicate_angle_rad) continue;
      if (std::abs(delta(0)) > o.duplicate_offset_m) continue;
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, f.state_size());
      H.middleCols(x.block->offset, x.block->dim) += x.J.leftCols(x.block->dim);
      H.middleCols(y.block->offset, y.block->dim) -= y.J.leftCols(y.block->dim);
      // A perfect constraint, kept regular: a chained corner's direction is the one it
      // came from exactly, so that part of Δ can have no variance at all.
      const double sigma = 1e-5;
      const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sigma * sigma;
      const Eigen::Matrix2d S = f.ProjectedCovariance(H) + R;
      const Eigen::LDLT<Eigen::Matrix2d> ldlt(S);
      if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0.0).any()) continue;
      if (delta.dot(ldlt.solve(delta)) > o.merge_wall_chi2) continue;
      f.ApplyLinearUpdate(H, -delta, R);  // the blocks (and `lines`) are stale after this
      branch.fused_lines.insert(key);
      return 1;  // the lines moved: look again next scan
    }
  }
  return 0;
}

}  // namespace irslam::slam::scenario
