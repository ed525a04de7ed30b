#include "slam/scenario/line_fusion.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>

#include "core/angle.h"
#include "slam/map_lines.h"
#include "slam/wall_model.h"

namespace irslam::slam::scenario {

Eigen::Matrix3d FeatureGaugeRows(const StateBlock& b, const Eigen::Vector3d& params) {
  Eigen::Matrix3d N = Eigen::Matrix3d::Zero();
  if (b.kind == StateKind::kWall) {
    const Vec2 u = UnitVector(params(1)), n = Perp(u);
    N.row(0) << n.x, n.y, Dot(u, b.anchor);
    N.row(1) << 0.0, 0.0, 1.0;
  } else if (b.kind == StateKind::kAxis) {
    N.row(0) << 0.0, 0.0, 1.0;
  } else {
    N.row(0) << 1.0, 0.0, -params(1);
    N.row(1) << 0.0, 1.0, params(0);
    N.row(2) << 0.0, 0.0, 1.0;
  }
  return N;
}

bool MappedLineCovers(const EkfSlam& f, const Eigen::Vector2d& wall, double lo, double hi,
                      double max_angle_rad, const ScenarioOptions& o, int exclude_id) {
  const Vec2 u = UnitVector(wall(1)), n = Perp(u);
  const Vec2 mid = wall(0) * n + 0.5 * (lo + hi) * u;
  // The map's lines in MapLines order; the angle and offset tests need only (r, φ)
  // (LineParams, the values MapLineOf gives), the end points only the lines that pass them.
  for (const StateBlock& b : f.blocks()) {
    if (!IsMapFeature(b) || b.id == exclude_id) continue;
    for (CornerSegment segment : SegmentsOf(b)) {
      const Eigen::Vector2d line = LineParams(f, b, segment);
      if (std::abs(WrapAngle(line(1) - wall(1))) > max_angle_rad) continue;
      if (std::abs(WallSignedDistance(line, mid)) > o.duplicate_offset_m) continue;
      const MapLine piece = MapLineOf(f, b, segment);
      const double ta = Dot(u, piece.a), tb = Dot(u, piece.b);
      if (hi >= std::min(ta, tb) - o.extent_margin_m &&
          lo <= std::max(ta, tb) + o.extent_margin_m) {
        return true;
      }
    }
  }
  return false;
}

namespace {

// Columns dynamic (at most 3): JacobiSVD's thin U needs a dynamic column count.
using GaugeRows = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 3>;
using GaugeBasis = decltype(OrthonormalGaugeBasis(std::declval<const GaugeRows&>()));

// OrthonormalGaugeBasis memoised by N's bits: N depends only on the two blocks' first
// estimates, so a pair that stays a candidate asks for the same N scan after scan, branch
// after branch (the SVD was a fifth of a scenario run in an apartment). A pure function's
// cache: the same Q bit for bit, per thread, cleared when it holds 4096 entries.
const GaugeBasis& CachedGaugeBasis(const GaugeRows& N) {
  struct Key {
    std::array<std::uint64_t, 18> bits{};
    Eigen::Index rows{0};
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull ^ static_cast<std::uint64_t>(k.rows);
      for (std::uint64_t b : k.bits) h = (h ^ b) * 1099511628211ull;
      return static_cast<std::size_t>(h);
    }
  };
  thread_local std::unordered_map<Key, GaugeBasis, Hash> cache;
  Key key;
  key.rows = N.rows();
  for (Eigen::Index i = 0; i < N.size(); ++i) {
    key.bits[static_cast<std::size_t>(i)] = std::bit_cast<std::uint64_t>(N.data()[i]);
  }
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  if (cache.size() >= 4096) cache.clear();
  return cache.emplace(key, OrthonormalGaugeBasis(N)).first->second;
}

}  // namespace

int FuseCoincidentLines(ScenarioBranch& branch, const ScenarioOptions& o) {
  EkfSlam& f = branch.filter;
  // The map's lines in MapLines order, first only their (r, φ) (LineParams: the same values
  // MapLineOf gives). Only pairs within duplicate_offset_m in r can fuse, so the pairs are
  // found by a sweep over the lines sorted by r (|r_x − r_y| computed as the test below
  // computes it: rounding is monotone, so the sweep stops exactly where the test would start
  // to fail) and then tried in the (i, j) order of the full double loop: the same pair fuses.
  struct Line {
    const StateBlock* block;
    CornerSegment segment;
    Eigen::Vector2d wall;
  };
  std::vector<Line> lines;
  bool finite = true;
  for (const StateBlock& b : f.blocks()) {
    if (!IsMapFeature(b)) continue;
    for (CornerSegment segment : SegmentsOf(b)) {
      lines.push_back({&b, segment, LineParams(f, b, segment)});
      finite = finite && std::isfinite(lines.back().wall(0));
    }
  }
  const int count = static_cast<int>(lines.size());
  std::vector<std::pair<int, int>> pairs;  // (i, j), i < j
  if (finite) {
    std::vector<int> by_r(count);
    for (int i = 0; i < count; ++i) by_r[i] = i;
    std::sort(by_r.begin(), by_r.end(),
              [&](int a, int b) { return lines[a].wall(0) < lines[b].wall(0); });
    for (int a = 0; a < count; ++a) {
      const double r_a = lines[by_r[a]].wall(0);
      for (int b = a + 1; b < count && lines[by_r[b]].wall(0) - r_a <= o.duplicate_offset_m; ++b) {
        pairs.emplace_back(std::min(by_r[a], by_r[b]), std::max(by_r[a], by_r[b]));
      }
    }
    std::sort(pairs.begin(), pairs.end());
  } else {  // not comparable: every pair, as the test below decides them
    for (int i = 0; i < count; ++i) {
      for (int j = i + 1; j < count; ++j) pairs.emplace_back(i, j);
    }
  }
  for (const auto& [i, j] : pairs) {
    const Line& x = lines[i];
    const Line& y = lines[j];
    if (x.block->id == y.block->id) continue;
    Eigen::Vector2d delta = x.wall - y.wall;
    delta(1) = WrapAngle(delta(1));
    if (delta.norm() < 1e-9) continue;  // one by construction (a chained corner's segment)
    if (std::abs(delta(1)) > o.duplicate_angle_rad) continue;
    if (std::abs(delta(0)) > o.duplicate_offset_m) continue;
    const auto key = std::make_pair(std::make_pair(x.block->id, x.segment),
                                    std::make_pair(y.block->id, y.segment));
    if (branch.fused_lines.contains(key)) continue;
    const MapLine mx = MapLineOf(f, *x.block, x.segment);
    const MapLine my = MapLineOf(f, *y.block, y.segment);
    // H = J_x on x's columns, −J_y on y's (disjoint blocks), zero elsewhere. Its projected
    // covariance H P Hᵀ as EkfSlam::ProjectedCovariance computes it (the same non-zero
    // columns in ascending order, the same products), without the 2 × n matrix.
    const StateBlock* first = x.block->offset < y.block->offset ? x.block : y.block;
    const StateBlock* second = first == x.block ? y.block : x.block;
    // With each non-zero column, its entry's row of the nullspace N at the first estimate.
    std::vector<int> cols;
    std::vector<Eigen::Vector2d> entries;
    std::vector<Eigen::RowVector3d> gauge;
    for (const StateBlock* b : {first, second}) {
      const bool is_x = b == x.block;
      const Eigen::Matrix<double, 2, 3>& J = is_x ? mx.J : my.J;
      Eigen::Matrix3d N_b = Eigen::Matrix3d::Zero();
      if (f.mode() == JacobianMode::kObservabilityConstrained) {
        N_b.topRows(b->dim) = f.unobservable_directions().middleRows(b->offset, b->dim);
      } else {
        N_b = FeatureGaugeRows(*b, b->first_estimate);
      }
      for (int k = 0; k < b->dim; ++k) {
        const Eigen::Vector2d h = is_x ? Eigen::Vector2d(0.0 + J(0, k), 0.0 + J(1, k))
                                       : Eigen::Vector2d(0.0 - J(0, k), 0.0 - J(1, k));
        if ((h.array() != 0.0).any()) {
          cols.push_back(b->offset + k);
          entries.push_back(h);
          gauge.push_back(N_b.row(k));
        }
      }
    }
    const auto used = static_cast<Eigen::Index>(cols.size());
    // At most two blocks of ≤ 3 entries: fixed capacity, no heap.
    Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, 6> G_c(2, used);
    GaugeRows N_c(used, 3);
    for (Eigen::Index c = 0; c < used; ++c) {
      G_c.col(c) = entries[static_cast<std::size_t>(c)];
      N_c.row(c) = gauge[static_cast<std::size_t>(c)];
    }
    if ((o.fuse_observability_constrained && f.mode() == JacobianMode::kFej) ||
        f.mode() == JacobianMode::kObservabilityConstrained) {
      // Δ linearised where the two lines differ sees the map's global translation through
      // n(φ_X) − n(φ_Y); with R ≈ 0 that is near-infinite information along a direction no
      // measurement can observe (FEJ's rule H·N = 0 broken). N at the first estimates, as
      // for every other FEJ Jacobian.
      G_c = ProjectOutGauge(G_c, CachedGaugeBasis(N_c));
    }
    const Eigen::MatrixXd GPG = G_c * f.CovarianceOf(cols) * G_c.transpose();
    const Eigen::MatrixXd projected = 0.5 * (GPG + GPG.transpose());
    // R: the constraint's tolerance (fuse_sigma_m, fuse_sigma_rad). 0 makes it perfect, kept
    // regular: a chained corner's direction is the one it came from exactly, so that part of
    // Δ can have no variance at all.
    const double sigma_r = std::max(1e-5, o.fuse_sigma_m), sigma_phi = std::max(1e-5, o.fuse_sigma_rad);
    const Eigen::Matrix2d R = Eigen::Vector2d(sigma_r * sigma_r, sigma_phi * sigma_phi).asDiagonal();
    const Eigen::Matrix2d S = projected + R;
    const Eigen::LDLT<Eigen::Matrix2d> ldlt(S);
    if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0.0).any()) continue;
    if (delta.dot(ldlt.solve(delta)) > o.merge_wall_chi2) continue;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, f.state_size());
    for (std::size_t c = 0; c < cols.size(); ++c) H.col(cols[c]) = G_c.col(static_cast<Eigen::Index>(c));
    f.ApplyLinearUpdate(H, -delta, R);  // the blocks (and `lines`) are stale after this
    branch.fused_lines.insert(key);
    return 1;  // the lines moved: look again next scan
  }
  return 0;
}

}  // namespace irslam::slam::scenario
