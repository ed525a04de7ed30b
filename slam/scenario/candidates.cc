#include "slam/scenario/candidates.h"

#include <algorithm>
#include <cmath>

#include "core/angle.h"
#include "slam/corner_init.h"
#include "slam/feature_init.h"
#include "slam/map_lines.h"
#include "slam/range_noise.h"
#include "slam/scenario/line_fusion.h"
#include "slam/wall_model.h"

namespace irslam::slam::scenario {

namespace {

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

}  // namespace

std::vector<LineParamsOf> BranchLineParams(const EkfSlam& f) {
  std::vector<LineParamsOf> out;
  for (const StateBlock& b : f.blocks()) {
    if (!IsMapFeature(b)) continue;
    for (CornerSegment segment : SegmentsOf(b)) out.push_back({&b, segment, LineParams(f, b, segment)});
  }
  return out;
}

std::vector<BeamCandidate> EnumerateCandidates(const ScenarioBranch& branch, int sensor,
                                               double range_m,
                                               const std::vector<PredictedHit>& hits,
                                               const ScenarioOptions& o) {
  return EnumerateCandidates(branch, sensor, range_m, hits, o, BranchLineParams(branch.filter));
}

std::vector<BeamCandidate> EnumerateCandidates(const ScenarioBranch& branch, int sensor,
                                               double range_m,
                                               const std::vector<PredictedHit>& hits,
                                               const ScenarioOptions& o,
                                               const std::vector<LineParamsOf>& map_lines) {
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
      std::max(o.corner_min_offset_m, o.corner_min_offset_sigmas * RangeSigma(model, range_m));
  struct OpenLine {
    Eigen::Vector2d wall;  // the known line W, canonical (free side on the left)
    bool at_max_end;       // the open end lies along +u(φ_w)
    double end_m;          // where it ends: s along u(φ_w)
    int feature_id;
    bool from_corner;
    CornerSegment segment;
  };
  // The offset test needs only the line (r, φ), so the full MapLineOf (end points) is made
  // only for the lines that pass it; the lines are visited in the same order either way.
  std::vector<OpenLine> lines;
  for (const LineParamsOf& l : map_lines) {
    const StateBlock& b = *l.block;
    const double offset_m = WallSignedDistance(l.wall, p);
    if (std::abs(offset_m) < min_offset_m || std::abs(offset_m) > o.corner_max_offset_m) continue;
    if (b.kind == StateKind::kWall) {
      const MapLine m = MapLineOf(f, b, l.segment);
      // The corner ends W where W's direction leads (W comes in) when the robot heads along W.
      const bool at_max_end = std::cos(pose(2) - m.wall(1)) > 0.0;
      const Vec2 u = UnitVector(m.wall(1));
      lines.push_back({m.wall, at_max_end, Dot(u, at_max_end ? m.b : m.a), b.id, false,
                       CornerSegment::kA});
    } else if (o.chain_corners && !branch.closed_segments.contains({b.id, l.segment})) {
      const MapLine m = MapLineOf(f, b, l.segment);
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
    const bool concave = c.corner_type == CornerType::kConcave;
    c.wall_segment = KnownSegmentOf(c.corner_type, /*wall_is_incoming=*/line.at_max_end);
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
    const CornerSegment new_segment = OtherSegment(c.wall_segment);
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
  return PredictHits(branch, sensor, o, BranchLineParams(branch.filter));
}

std::vector<PredictedHit> PredictHits(const ScenarioBranch& branch, int sensor,
                                      const ScenarioOptions& o,
                                      const std::vector<LineParamsOf>& lines) {
  const EkfSlam& f = branch.filter;
  const SensorModel& model = f.robot().sensors[sensor];
  const Vec2 origin = MakeBeamRay(f.mean().head<3>(), model).origin;
  std::vector<PredictedHit> out;
  for (const LineParamsOf& l : lines) {
    const StateBlock& b = *l.block;
    const CornerSegment segment = l.segment;
    // Out of reach: the line is farther from the sensor than its maximum range.
    if (std::abs(WallSignedDistance(l.wall, origin)) > model.max_range_m) continue;
    // Most features in reach are rejected here: test the prediction at the latest estimate
    // before linearising (PredictBeam's valid and along_m are this prediction's).
    const EkfSlam::BeamStart start = f.PredictBeamStart(b.id, segment, sensor);
    const bool closed = branch.closed_segments.contains({b.id, segment});
    if (!start.latest.valid || !WithinExtent(b, segment, start.latest.along_m, closed, o)) continue;
    PredictedHit h;
    h.obs = f.PredictBeam(start, 0.0);
    h.S = f.InnovationCovariance(std::span(&h.obs, 1))(0, 0);
    h.in_range = h.obs.predicted_m >= model.min_range_m &&
                 h.obs.predicted_m <= model.max_range_m - o.missed_range_margin_m;
    h.well_inside = WellInsideExtent(b, segment, h.obs.along_m, o);
    out.push_back(h);
  }
  return out;
}

}  // namespace irslam::slam::scenario
