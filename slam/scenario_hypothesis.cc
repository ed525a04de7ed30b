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
bool WithinExtent(const StateBlock& b, CornerSegment segment, double along_m,
                  const ScenarioOptions& o) {
  if (b.kind == StateKind::kWall) {
    return along_m >= b.extent_min_m - o.extent_margin_m &&
           along_m <= b.extent_max_m + o.extent_margin_m;
  }
  const double extent = segment == CornerSegment::kA ? b.extent_min_m : b.extent_max_m;
  return along_m >= -o.corner_tip_margin_m && along_m <= extent + o.extent_margin_m;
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
  // New corners from stand-alone walls.
  const SensorModel& model = f.robot().sensors[sensor];
  const Eigen::Vector3d pose = f.mean().head<3>();
  const Vec2 p = ComputeHitPoint(pose, model, range_m).point;
  for (const StateBlock& b : f.blocks()) {
    if (b.kind != StateKind::kWall) continue;
    const Eigen::Vector2d wall = f.mean().segment<2>(b.offset);
    const double offset_m = WallSignedDistance(wall, p);
    const double min_offset_m =
        std::max(o.corner_min_offset_m, o.corner_min_offset_sigmas * model.noise_rel * range_m);
    if (std::abs(offset_m) < min_offset_m || std::abs(offset_m) > o.corner_max_offset_m) continue;
    const double s_c = Dot(UnitVector(wall(1)), p);
    // The corner ends W where W's direction leads (W comes in) when the robot heads along W.
    const bool at_max_end = std::cos(pose(2) - wall(1)) > 0.0;
    if (at_max_end) {
      if (s_c < b.extent_max_m - o.corner_inside_m || s_c > b.extent_max_m + o.corner_ahead_m) {
        continue;
      }
    } else if (s_c > b.extent_min_m + o.corner_inside_m ||
               s_c < b.extent_min_m - o.corner_ahead_m) {
      continue;
    }
    BeamCandidate c;
    c.kind = BeamCandidate::Kind::kNewCorner;
    c.wall_id = b.id;
    c.corner_type = offset_m > 0.0 ? CornerType::kConcave : CornerType::kConvex;
    // Concave: incoming wall = B, outgoing = A; convex: incoming = A, outgoing = B.
    const bool concave = c.corner_type == CornerType::kConcave;
    c.wall_segment = (at_max_end == concave) ? CornerSegment::kB : CornerSegment::kA;
    // The robot must be on the corner's free side: a concave corner's free quadrant holds
    // the sensor, a convex corner's solid quadrant does not.
    const CornerInit init = InitCornerFromWall(wall, p, c.corner_type, c.wall_segment);
    const BeamRay ray = MakeBeamRay(pose, model);
    const Vec2 rel = ray.origin - Vec2{init.corner(0), init.corner(1)};
    const double a = Dot(UnitVector(init.corner(2)), rel);
    const double bq = Dot(Perp(UnitVector(init.corner(2))), rel);
    if (Norm(rel) > o.corner_max_distance_m) continue;
    const bool inside = a > 0.0 && bq > 0.0;
    if (inside != concave) continue;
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
              : CornerSegmentWall(f.mean().segment<3>(b.offset),
                                  b.kind == StateKind::kConcaveCorner ? CornerType::kConcave
                                                                      : CornerType::kConvex,
                                  segment);
      if (std::abs(WallSignedDistance(line, origin)) > model.max_range_m) continue;
      PredictedHit h;
      h.obs = f.PredictBeam(b.id, segment, sensor, 0.0);
      if (!h.obs.valid || !WithinExtent(b, segment, h.obs.along_m, o)) continue;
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
  const StateBlock* wall_block_ptr = f.Find(c.wall_id);
  if (wall_block_ptr == nullptr) return -1;
  const StateBlock wall_block = *wall_block_ptr;
  const Eigen::Vector2d wall = f.value(c.wall_id);
  const Eigen::Vector3d pose = f.mean().head<3>();
  const SensorModel& model = f.robot().sensors[sensor];
  const HitPoint hit = ComputeHitPoint(pose, model, range_m);
  const CornerInit init = InitCornerFromWall(wall, hit.point, c.corner_type, c.wall_segment);

  // g(x_r, W, z): G_x over the pose and the wall, G_z R G_zᵀ from the range (SPEC §5.3).
  Eigen::MatrixXd G_x = Eigen::MatrixXd::Zero(3, f.state_size());
  G_x.leftCols<3>() = init.J_point * hit.J_pose;
  G_x.middleCols<2>(wall_block.offset) = init.J_wall;
  const Eigen::Vector3d g_z = init.J_point * hit.J_range;
  const double sigma = model.noise_rel * range_m;
  const Eigen::Matrix3d measurement_cov = g_z * g_z.transpose() * sigma * sigma;
  const StateKind kind = c.corner_type == CornerType::kConcave ? StateKind::kConcaveCorner
                                                               : StateKind::kConvexCorner;
  const CornerSegment new_segment =
      c.wall_segment == CornerSegment::kA ? CornerSegment::kB : CornerSegment::kA;
  const int corner_id = f.AddFeature(kind, init.corner, G_x, measurement_cov);

  // W's observed extent, measured from the corner point along the segment it becomes.
  const double s_c = Dot(UnitVector(wall(1)), Vec2{init.corner(0), init.corner(1)});
  const bool segment_runs_along_wall =
      (c.corner_type == CornerType::kConcave) == (c.wall_segment == CornerSegment::kA);
  const double known_extent = segment_runs_along_wall ? wall_block.extent_max_m - s_c
                                                      : s_c - wall_block.extent_min_m;
  f.ExtendExtent(corner_id, c.wall_segment, std::max(0.0, known_extent));
  const BeamObservation obs = f.PredictBeam(corner_id, new_segment, sensor, range_m);
  f.ExtendExtent(corner_id, new_segment, std::max(0.0, obs.along_m));
  f.RemoveState(c.wall_id);
  branch.walls_absorbed.push_back({c.wall_id, corner_id, c.wall_segment});
  ++branch.corners_initialised;
  return corner_id;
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
