#include "slam/scenario/wall_tracks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <vector>

#include "slam/chi_square.h"
#include "slam/feature_init.h"
#include "slam/range_noise.h"
#include "slam/scenario/line_fusion.h"
#include "slam/wall_model.h"

namespace irslam::slam::scenario {

namespace {

// The line of a track's hit points by total least squares, the points' spread along it, and
// what the points say about the line's offset at a distance t along it. With each point's
// normal noise σ_i = σ_rel z_i |n·u(β_i)| and weights w_i = 1/σ_i², the offset is known to
//   var(t) = 1/Σw + (t − t̄)² / Σ w_i (t_i − t̄)²,   t̄ = Σ w_i t_i / Σw
// (weighted regression of the offset on t; the clones' relative pose error is neglected).
struct TrackLine {
  Eigen::Vector2d wall;
  double spread_m{0.0};
  double weight_sum{0.0};     // Σw
  double mean_along_m{0.0};   // t̄
  double weight_tt{0.0};      // Σ w_i (t_i − t̄)²

  double OffsetVariance(double along_m) const {
    const double dt = along_m - mean_along_m;
    return 1.0 / weight_sum + (weight_tt > 0.0 ? dt * dt / weight_tt
                                               : std::numeric_limits<double>::infinity());
  }
};

std::optional<TrackLine> FitTrackLine(const EkfSlam& f, const WallTrack& t) {
  if (t.pending.samples.size() < 2) return std::nullopt;
  std::vector<Vec2> points;
  std::vector<double> beams, ranges;
  std::vector<const SensorModel*> sensors;
  Vec2 free_point{};
  for (const PendingWall::Sample& s : t.pending.samples) {
    const StateBlock* clone = f.Find(s.clone_id);
    if (clone == nullptr) return std::nullopt;
    const Eigen::Vector3d pose = f.mean().segment<3>(clone->offset);
    const SensorModel& sensor = f.robot().sensors[s.sensor];
    const BeamRay ray = MakeBeamRay(pose, sensor);
    points.push_back(ComputeHitPoint(pose, sensor, s.range_m).point);
    beams.push_back(ray.beam_rad);
    ranges.push_back(s.range_m);
    sensors.push_back(&sensor);
    free_point += ray.origin;
  }
  free_point = free_point / static_cast<double>(points.size());
  TrackLine line;
  try {
    line.wall = FitWallTls(points, free_point).wall;
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  const Vec2 u = UnitVector(line.wall(1)), n = Perp(u);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  double wt = 0.0;
  std::vector<double> w(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double t_i = Dot(u, points[i]);
    lo = std::min(lo, t_i);
    hi = std::max(hi, t_i);
    const double sigma = NormalSigma(*sensors[i], ranges[i], beams[i], n);
    w[i] = 1.0 / (sigma * sigma);
    line.weight_sum += w[i];
    wt += w[i] * t_i;
  }
  line.spread_m = hi - lo;
  line.mean_along_m = wt / line.weight_sum;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double dt = Dot(u, points[i]) - line.mean_along_m;
    line.weight_tt += w[i] * dt * dt;
  }
  return line;
}

// Σ (d_i / σ_i)² of the hit points about the track's line, σ_i the range noise projected on
// the line's normal (NormalSigma): the samples' range-space residual χ², since a hit d off
// the line at incidence α is d / cos α off in range.
double TrackResidualChi2(const EkfSlam& f, const WallTrack& t, const Eigen::Vector2d& wall) {
  const Vec2 n = Perp(UnitVector(wall(1)));
  double chi2 = 0.0;
  for (const PendingWall::Sample& s : t.pending.samples) {
    const StateBlock* clone = f.Find(s.clone_id);
    const Eigen::Vector3d pose = f.mean().segment<3>(clone->offset);
    const SensorModel& sensor = f.robot().sensors[s.sensor];
    const Vec2 p = ComputeHitPoint(pose, sensor, s.range_m).point;
    const double sigma = NormalSigma(sensor, s.range_m, MakeBeamRay(pose, sensor).beam_rad, n);
    const double d = WallSignedDistance(wall, p);
    chi2 += d * d / (sigma * sigma);
  }
  return chi2;
}

// True when every sample's beam meets `wall` at a valid incidence from its free side.
bool BeamsSeeWall(const EkfSlam& f, const WallTrack& t, const Eigen::Vector2d& wall,
                  const ScenarioOptions& o) {
  for (const PendingWall::Sample& s : t.pending.samples) {
    const StateBlock* clone = f.Find(s.clone_id);
    const Eigen::Vector3d pose = f.mean().segment<3>(clone->offset);
    if (!PredictWallRange(pose, wall, f.robot().sensors[s.sensor], o.max_incidence_rad).valid) {
      return false;
    }
  }
  return true;
}

// True when the track's wall duplicates a mapped line (MappedLineCovers): it is not new.
bool DuplicatesMappedLine(const EkfSlam& f, const WallCandidate& candidate,
                          const ScenarioOptions& o) {
  const double max_angle_rad = std::max(
      o.duplicate_angle_rad, o.duplicate_angle_sigmas * candidate.direction_sigma_rad);
  return MappedLineCovers(f, candidate.wall, candidate.extent_min_m, candidate.extent_max_m,
                          max_angle_rad, o);
}

}  // namespace

void AddToTrack(ScenarioBranch& branch, int sensor, double range_m, std::int64_t scan_index,
                int& scan_clone_id, const TrackContext& ctx) {
  const ScenarioOptions& o = ctx.options;
  const WallInitOptions& wall_init = ctx.wall_init;
  EkfSlam& f = branch.filter;
  const SensorModel& model = f.robot().sensors[sensor];
  const Eigen::Vector3d pose = f.mean().head<3>();
  const Vec2 p = ComputeHitPoint(pose, model, range_m).point;
  const double beam_rad = MakeBeamRay(pose, model).beam_rad;
  WallTrack* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (WallTrack& t : branch.tracks) {
    const std::optional<TrackLine> line = FitTrackLine(f, t);
    double d = 0.0;
    if (line && line->spread_m >= 0.5 * wall_init.min_spread_m) {
      // Mahalanobis distance of the hit from the track's line (the line's offset uncertainty
      // where the hit lies, plus the hit's own range noise along the normal).
      const Vec2 u = UnitVector(line->wall(1));
      const double sigma = NormalSigma(model, range_m, beam_rad, Perp(u));
      const double dist = WallSignedDistance(line->wall, p);
      d = dist * dist / (line->OffsetVariance(Dot(u, p)) + sigma * sigma);
      if (d > o.track_line_gate_chi2) continue;
    } else {
      const double dist = Distance(p, t.last_hit);
      if (dist > o.track_point_gate_m) continue;
      d = 1e6 + dist;  // a line track that takes the hit beats any point track
    }
    if (d < best_d) {
      best_d = d;
      best = &t;
    }
  }
  if (best == nullptr) {
    if (static_cast<int>(branch.tracks.size()) >= o.max_tracks) {
      const auto stalest = std::min_element(
          branch.tracks.begin(), branch.tracks.end(), [](const WallTrack& a, const WallTrack& b) {
            return a.pending.last_sample_odometer_m < b.pending.last_sample_odometer_m;
          });
      branch.track_outcomes.emplace_back(stalest->id, -1);
      branch.tracks.erase(stalest);
    }
    branch.tracks.push_back(WallTrack{branch.next_track_id++, {}, p});
    best = &branch.tracks.back();
  }
  best->last_hit = p;
  branch.decisions.push_back({scan_index, sensor, BeamDecision::Kind::kNewWall, best->id});
  PendingWall& pending = best->pending;
  const bool same_scan = scan_clone_id >= 0 && !pending.samples.empty() &&
                         pending.samples.back().clone_id == scan_clone_id;
  if (!same_scan &&
      ctx.odometer_m - pending.last_sample_odometer_m < wall_init.sample_spacing_m) {
    return;
  }
  if (scan_clone_id < 0) scan_clone_id = f.AddPoseClone();
  pending.samples.push_back({scan_clone_id, sensor, range_m});
  pending.last_sample_odometer_m = ctx.odometer_m;
  while (static_cast<int>(pending.samples.size()) > wall_init.max_samples) {
    pending.samples.erase(pending.samples.begin());
  }
}

void MaintainTracks(ScenarioBranch& branch, const TrackContext& ctx) {
  const ScenarioOptions& o = ctx.options;
  const WallInitOptions& wall_init = ctx.wall_init;
  EkfSlam& f = branch.filter;
  for (auto it = branch.tracks.begin(); it != branch.tracks.end();) {
    PendingWall& p = it->pending;
    if (p.samples.empty() || ctx.odometer_m - p.last_sample_odometer_m > wall_init.timeout_m) {
      branch.track_outcomes.emplace_back(it->id, -1);
      it = branch.tracks.erase(it);
      continue;
    }
    // The full fit (O(n²) for its covariance) only once the cheap line has enough spread.
    const std::optional<TrackLine> line = FitTrackLine(f, *it);
    if (static_cast<int>(p.samples.size()) < wall_init.min_samples || !line ||
        line->spread_m < wall_init.min_spread_m) {
      ++it;
      continue;
    }
    const std::optional<WallCandidate> candidate = FitPendingWall(f, p);
    if (!candidate || !WallCandidateReady(*candidate, p, wall_init)) {
      ++it;
      continue;
    }
    // The points must scatter about the line as the sensor noise says, else the oldest
    // (a previous wall's, or clutter) leaves the window. (Dropping the worst-fitting point
    // instead, or also gating each point alone, was measured worse: furniture room, seeds
    // 1–12, 9 → 6–8 of 12 seeds meeting every bound.)
    const int dof = static_cast<int>(p.samples.size()) - 2;
    if (TrackResidualChi2(f, *it, candidate->wall) > ChiSquareQuantile(o.track_residual_p, dof)) {
      p.samples.erase(p.samples.begin());
      ++it;
      continue;
    }
    // Every beam of the track must see the fitted wall at a valid incidence: points of one
    // beam scattered by range noise lie along the beam and fit a line no beam could hit.
    if (!BeamsSeeWall(f, *it, candidate->wall, o)) {
      p.samples.erase(p.samples.begin());
      ++it;
      continue;
    }
    if (DuplicatesMappedLine(f, *candidate, o)) {
      branch.track_outcomes.emplace_back(it->id, -1);
      it = branch.tracks.erase(it);
      continue;
    }
    const int id = AddWall(f, *candidate);
    ++branch.walls_initialised;
    branch.track_outcomes.emplace_back(it->id, id);
    it = branch.tracks.erase(it);
  }
  std::vector<const PendingWall*> live;
  for (const WallTrack& t : branch.tracks) live.push_back(&t.pending);
  RemoveUnusedClones(f, live);
}

}  // namespace irslam::slam::scenario
