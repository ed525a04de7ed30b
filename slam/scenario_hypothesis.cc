#include "slam/scenario_hypothesis.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Eigen/Cholesky>

#include "core/angle.h"
#include "slam/feature_init.h"
#include "slam/wall_model.h"

namespace irslam::slam {

double ScenarioBranch::health_nis() const {
  return std::accumulate(nis_window.begin(), nis_window.end(), 0.0);
}

namespace {

bool IsMapFeature(const StateBlock& b) { return b.kind != StateKind::kPoseClone; }

// Hit `along_m` inside the observed extent of `b` (segment for corners) widened by margins.
bool WithinExtent(const StateBlock& b, CornerSegment segment, double along_m, bool closed,
                  const ScenarioOptions& o) {
  if (b.kind == StateKind::kWall) {
    return along_m >= b.extent_min_m - o.extent_margin_m &&
           along_m <= b.extent_max_m + o.extent_margin_m;
  }
  const double extent = segment == CornerSegment::kA ? b.extent_min_m : b.extent_max_m;
  return along_m >= -o.corner_tip_margin_m &&
         along_m <= extent + (closed ? o.corner_tip_margin_m : o.extent_margin_m);
}

bool WellInsideExtent(const StateBlock& b, CornerSegment segment, double along_m,
                      const ScenarioOptions& o) {
  if (b.kind == StateKind::kWall) {
    return along_m >= b.extent_min_m + o.missed_inner_margin_m &&
           along_m <= b.extent_max_m - o.missed_inner_margin_m;
  }
  const double extent = segment == CornerSegment::kA ? b.extent_min_m : b.extent_max_m;
  return along_m >= o.missed_inner_margin_m && along_m <= extent - o.missed_inner_margin_m;
}

std::vector<CornerSegment> SegmentsOf(const StateBlock& b) {
  if (b.kind == StateKind::kWall) return {CornerSegment::kA};
  return {CornerSegment::kA, CornerSegment::kB};
}

// One line of the map: a stand-alone wall, or one segment of a corner.
struct MapLine {
  const StateBlock* block;
  CornerSegment segment;           // kA for a wall
  Eigen::Vector2d wall;            // the canonical line (r, φ), free side on the left
  Eigen::Matrix<double, 2, 3> J;   // ∂wall/∂(the block's parameters), block->dim columns used
  Vec2 a, b;                       // observed end points (a corner's: a = the corner point)
  double direction_rad{0.0};       // a corner segment's direction from its corner point
};

// The line of segment `seg` of map feature `b` (kA for a wall). For a corner segment on the
// line of direction δ = φ_c + const through c, r = n(δ)·c:
//   ∂r/∂(x_c, y_c) = n(δ),  ∂r/∂φ_c = −u(δ)·c,  ∂δ/∂φ_c = 1.
MapLine MapLineOf(const EkfSlam& f, const StateBlock& b, CornerSegment seg) {
  if (b.kind == StateKind::kWall) {
    const Eigen::Vector2d l = f.mean().segment<2>(b.offset);
    const Vec2 u = UnitVector(l(1)), foot = l(0) * Perp(u);
    MapLine line{&b, CornerSegment::kA, l, Eigen::Matrix<double, 2, 3>::Zero(),
                 foot + b.extent_min_m * u, foot + b.extent_max_m * u};
    line.J.leftCols<2>().setIdentity();
    return line;
  }
  const Eigen::Vector3d c = f.mean().segment<3>(b.offset);
  const Vec2 cp{c(0), c(1)};
  const Eigen::Vector2d l = CornerSegmentWall(c, CornerTypeOf(b.kind), seg);
  const Vec2 u = UnitVector(l(1)), n = Perp(u);
  const double d_rad = seg == CornerSegment::kA ? c(2) : c(2) + 0.5 * kPi;
  const double extent = seg == CornerSegment::kA ? b.extent_min_m : b.extent_max_m;
  MapLine line{&b, seg, l, Eigen::Matrix<double, 2, 3>::Zero(), cp,
               cp + extent * UnitVector(d_rad), d_rad};
  line.J << n.x, n.y, -Dot(u, cp), 0.0, 0.0, 1.0;
  return line;
}

// Every line of the map in block order (a corner's A before its B).
std::vector<MapLine> MapLines(const EkfSlam& f) {
  std::vector<MapLine> out;
  for (const StateBlock& b : f.blocks()) {
    if (!IsMapFeature(b)) continue;
    for (CornerSegment seg : SegmentsOf(b)) out.push_back(MapLineOf(f, b, seg));
  }
  return out;
}

}  // namespace

std::vector<BeamCandidate> EnumerateCandidates(const ScenarioBranch& branch, int sensor,
                                               double range_m,
                                               const std::vector<PredictedHit>& hits,
                                               const ScenarioOptions& o) {
  const EkfSlam& f = branch.filter;
  std::vector<BeamCandidate> out;
  for (const PredictedHit& h : hits) {
    BeamCandidate c;
    c.kind = BeamCandidate::Kind::kKnown;
    c.obs = h.obs;
    c.obs.range_m = range_m;
    c.obs.nu = range_m - h.obs.predicted_m;
    c.nis = c.obs.nu * c.obs.nu / h.S;
    if (c.nis > o.gate_one_beam_chi2) continue;
    out.push_back(c);
  }
  // New corners at the open end of a known line: a stand-alone wall (either end, the one the
  // robot heads to) or a corner segment not yet closed (its far end from the corner point).
  const SensorModel& model = f.robot().sensors[sensor];
  const Eigen::Vector3d pose = f.mean().head<3>();
  const Vec2 p = ComputeHitPoint(pose, model, range_m).point;
  const double min_offset_m =
      std::max(o.corner_min_offset_m, o.corner_min_offset_sigmas * model.noise_rel * range_m);
  struct OpenLine {
    Eigen::Vector2d wall;  // the known line W, canonical (free side on the left)
    bool at_max_end;       // the open end lies along +u(φ_w)
    double end_m;          // where it ends: s along u(φ_w)
    int feature_id;
    bool from_corner;
    CornerSegment segment;
  };
  std::vector<OpenLine> lines;
  for (const MapLine& m : MapLines(f)) {
    const StateBlock& b = *m.block;
    if (b.kind == StateKind::kWall) {
      // The corner ends W where W's direction leads (W comes in) when the robot heads along W.
      const bool at_max_end = std::cos(pose(2) - m.wall(1)) > 0.0;
      lines.push_back({m.wall, at_max_end, at_max_end ? b.extent_max_m : b.extent_min_m, b.id,
                       false, CornerSegment::kA});
    } else if (o.chain_corners && !branch.closed_segments.contains({b.id, m.segment})) {
      // The segment runs from c along d; the robot must head along d, to its open end.
      if (std::cos(pose(2) - m.direction_rad) <= 0.0) continue;
      const Vec2 u = UnitVector(m.wall(1));
      lines.push_back({m.wall, Dot(u, UnitVector(m.direction_rad)) > 0.0, Dot(u, m.b), b.id,
                       true, m.segment});
    }
  }
  for (const OpenLine& line : lines) {
    const double offset_m = WallSignedDistance(line.wall, p);
    if (std::abs(offset_m) < min_offset_m || std::abs(offset_m) > o.corner_max_offset_m) continue;
    const double s_c = Dot(UnitVector(line.wall(1)), p);
    if (line.at_max_end) {
      if (s_c < line.end_m - o.corner_inside_m || s_c > line.end_m + o.corner_ahead_m) continue;
    } else if (s_c > line.end_m + o.corner_inside_m || s_c < line.end_m - o.corner_ahead_m) {
      continue;
    }
    BeamCandidate c;
    c.kind = BeamCandidate::Kind::kNewCorner;
    c.wall_id = line.feature_id;
    c.from_corner = line.from_corner;
    c.source_segment = line.segment;
    c.corner_type = offset_m > 0.0 ? CornerType::kConcave : CornerType::kConvex;
    // Concave: incoming wall = B, outgoing = A; convex: incoming = A, outgoing = B.
    const bool concave = c.corner_type == CornerType::kConcave;
    c.wall_segment = (line.at_max_end == concave) ? CornerSegment::kB : CornerSegment::kA;
    // The robot must be on the corner's free side: a concave corner's free quadrant holds
    // the sensor, a convex corner's solid quadrant does not.
    const CornerInit init = InitCornerFromWall(line.wall, p, c.corner_type, c.wall_segment);
    const BeamRay ray = MakeBeamRay(pose, model);
    const Vec2 rel = ray.origin - Vec2{init.corner(0), init.corner(1)};
    const double a = Dot(UnitVector(init.corner(2)), rel);
    const double bq = Dot(Perp(UnitVector(init.corner(2))), rel);
    if (Norm(rel) > o.corner_max_distance_m) continue;
    const bool inside = a > 0.0 && bq > 0.0;
    if (inside != concave) continue;
    // A chained corner this close to the corner it chains from would make a wall shorter
    // than any the robot can follow: right-angle corners stepping along a slanted wall.
    if (line.from_corner) {
      const Eigen::Vector3d source = f.value(line.feature_id);
      if (Distance(Vec2{source(0), source(1)}, Vec2{init.corner(0), init.corner(1)}) <
          o.chain_min_length_m) {
        continue;
      }
    }
    // A corner whose new segment lies on a line the map already has near it (the chain came
    // round the room to where it began) is not new: that line's feature explains the beam
    // once its extent reaches it, and the loop closes on it rather than on a duplicate.
    const CornerSegment new_segment =
        c.wall_segment == CornerSegment::kA ? CornerSegment::kB : CornerSegment::kA;
    const Eigen::Vector2d new_line = CornerSegmentWall(init.corner, c.corner_type, new_segment);
    const Vec2 corner_point{init.corner(0), init.corner(1)};
    const double t_c = Dot(UnitVector(new_line(1)), corner_point);
    const double t_p = Dot(UnitVector(new_line(1)), p);
    if (MappedLineCovers(f, new_line, std::min(t_c, t_p), std::max(t_c, t_p),
                         o.duplicate_angle_rad, o, c.wall_id)) {
      continue;
    }
    out.push_back(c);
  }
  out.push_back(BeamCandidate{});  // unexplained
  return out;
}

std::vector<PredictedHit> PredictHits(const ScenarioBranch& branch, int sensor,
                                      const ScenarioOptions& o) {
  const EkfSlam& f = branch.filter;
  const SensorModel& model = f.robot().sensors[sensor];
  const Vec2 origin = MakeBeamRay(f.mean().head<3>(), model).origin;
  std::vector<PredictedHit> out;
  for (const StateBlock& b : f.blocks()) {
    if (!IsMapFeature(b)) continue;
    for (CornerSegment segment : SegmentsOf(b)) {
      // Out of reach: the line is farther from the sensor than its maximum range.
      const Eigen::Vector2d line =
          b.kind == StateKind::kWall
              ? Eigen::Vector2d(f.mean().segment<2>(b.offset))
              : CornerSegmentWall(f.mean().segment<3>(b.offset), CornerTypeOf(b.kind), segment);
      if (std::abs(WallSignedDistance(line, origin)) > model.max_range_m) continue;
      PredictedHit h;
      h.obs = f.PredictBeam(b.id, segment, sensor, 0.0);
      const bool closed = branch.closed_segments.contains({b.id, segment});
      if (!h.obs.valid || !WithinExtent(b, segment, h.obs.along_m, closed, o)) continue;
      h.S = f.InnovationCovariance(std::span(&h.obs, 1))(0, 0);
      h.in_range = h.obs.predicted_m >= model.min_range_m &&
                   h.obs.predicted_m <= model.max_range_m - o.missed_range_margin_m;
      h.well_inside = WellInsideExtent(b, segment, h.obs.along_m, o);
      out.push_back(h);
    }
  }
  return out;
}

int InitCorner(ScenarioBranch& branch, const BeamCandidate& c, int sensor, double range_m) {
  EkfSlam& f = branch.filter;
  const StateBlock* source_ptr = f.Find(c.wall_id);
  if (source_ptr == nullptr) return -1;
  const StateBlock source = *source_ptr;
  // The known line W and ∂W/∂(source feature).
  const MapLine line =
      MapLineOf(f, source, c.from_corner ? c.source_segment : CornerSegment::kA);
  const Eigen::Vector2d wall = line.wall;
  const Eigen::MatrixXd J_source = line.J.leftCols(source.dim);
  const Vec2 source_corner = line.a;
  const Eigen::Vector3d pose = f.mean().head<3>();
  const SensorModel& model = f.robot().sensors[sensor];
  const HitPoint hit = ComputeHitPoint(pose, model, range_m);
  const CornerInit init = InitCornerFromWall(wall, hit.point, c.corner_type, c.wall_segment);

  // g(x_r, W, z): G_x over the pose and W's feature, G_z R G_zᵀ from the range (SPEC §5.3).
  Eigen::MatrixXd G_x = Eigen::MatrixXd::Zero(3, f.state_size());
  G_x.leftCols<3>() = init.J_point * hit.J_pose;
  G_x.middleCols(source.offset, source.dim) = init.J_wall * J_source;
  const Eigen::Vector3d g_z = init.J_point * hit.J_range;
  const double sigma = model.noise_rel * range_m;
  const Eigen::Matrix3d measurement_cov = g_z * g_z.transpose() * sigma * sigma;
  const StateKind kind = c.corner_type == CornerType::kConcave ? StateKind::kConcaveCorner
                                                               : StateKind::kConvexCorner;
  const CornerSegment new_segment =
      c.wall_segment == CornerSegment::kA ? CornerSegment::kB : CornerSegment::kA;
  const int corner_id = f.AddFeature(kind, init.corner, G_x, measurement_cov);

  const Vec2 corner_point{init.corner(0), init.corner(1)};
  if (c.from_corner) {
    // The shared segment runs between the two corner points and is closed at both.
    const double length_m = Distance(corner_point, source_corner);
    f.ExtendExtent(corner_id, c.wall_segment, length_m);
    const StateBlock* s = f.Find(c.wall_id);
    f.SetExtent(c.wall_id,
                c.source_segment == CornerSegment::kA ? length_m : s->extent_min_m,
                c.source_segment == CornerSegment::kB ? length_m : s->extent_max_m);
    branch.closed_segments.insert({c.wall_id, c.source_segment});
    branch.closed_segments.insert({corner_id, c.wall_segment});
  } else {
    // W's observed extent, measured from the corner point along the segment it becomes.
    const double s_c = Dot(UnitVector(wall(1)), corner_point);
    const bool segment_runs_along_wall =
        (c.corner_type == CornerType::kConcave) == (c.wall_segment == CornerSegment::kA);
    const double known_extent = segment_runs_along_wall ? source.extent_max_m - s_c
                                                        : s_c - source.extent_min_m;
    f.ExtendExtent(corner_id, c.wall_segment, std::max(0.0, known_extent));
  }
  const BeamObservation obs = f.PredictBeam(corner_id, new_segment, sensor, range_m);
  f.ExtendExtent(corner_id, new_segment, std::max(0.0, obs.along_m));
  if (!c.from_corner) {
    f.RemoveState(c.wall_id);
    branch.walls_absorbed.push_back({c.wall_id, corner_id, c.wall_segment});
  }
  ++branch.corners_initialised;
  return corner_id;
}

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
      const Eigen::Matrix2d S = H * f.covariance() * H.transpose() + R;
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

namespace {

struct FeatureView {
  StateKind kind;
  int offset, dim;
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
    if (IsMapFeature(s)) va.push_back({s.kind, s.offset, s.dim});
  }
  for (const StateBlock& s : fb.blocks()) {
    if (IsMapFeature(s)) vb.push_back({s.kind, s.offset, s.dim});
  }
  if (va.size() != vb.size()) return false;
  std::vector<bool> used(vb.size(), false);
  for (const FeatureView& x : va) {
    bool matched = false;
    for (std::size_t j = 0; j < vb.size() && !matched; ++j) {
      if (used[j] || vb[j].kind != x.kind) continue;
      Eigen::VectorXd d = fa.mean().segment(x.offset, x.dim) - fb.mean().segment(vb[j].offset, x.dim);
      d(x.dim - 1) = WrapAngle(d(x.dim - 1));
      const double gate = x.kind == StateKind::kWall ? o.merge_wall_chi2 : o.merge_corner_chi2;
      const Eigen::MatrixXd P = fa.covariance().block(x.offset, x.offset, x.dim, x.dim);
      if (MahalanobisOfDifference(d, P) <= gate) {
        used[j] = true;
        matched = true;
      }
    }
    if (!matched) return false;
  }
  return true;
}

}  // namespace irslam::slam
