#include "slam/scenario_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>

#include "slam/chi_square.h"
#include "slam/feature_init.h"
#include "slam/motion_model.h"
#include "slam/wall_model.h"

namespace irslam::slam {

namespace {

void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("scenario options: " + what);
}

void Validate(const ScenarioOptions& o) {
  Require(o.gate_one_beam_chi2 > 0.0, "gate_one_beam_chi2 must be > 0");
  Require(o.gate_two_beams_chi2 > 0.0, "gate_two_beams_chi2 must be > 0");
  Require(o.max_incidence_rad > 0.0 && o.max_incidence_rad < 0.5 * kPi,
          "max_incidence_rad must be in (0, π/2)");
  Require(o.detection_probability > 0.0 && o.detection_probability < 1.0,
          "detection_probability must be in (0, 1)");
  Require(o.p_unexplained > 0.0 && o.p_new_corner > 0.0, "p_unexplained, p_new_corner must be > 0");
  Require(o.health_window >= 1, "health_window must be ≥ 1");
  Require(o.health_chi2 > 0.0, "health_chi2 must be > 0");
  Require(o.prune_log_ratio > 0.0 && o.commit_log_ratio > 0.0, "log ratios must be > 0");
  Require(o.max_branches >= 1, "max_branches must be ≥ 1");
  Require(o.ambiguity_max_beams >= 1 && o.ambiguity_max_travel_m > 0.0,
          "ambiguity limits must be > 0");
  Require(o.track_residual_p > 0.0 && o.track_residual_p < 1.0, "track_residual_p in (0, 1)");
  Require(o.max_tracks >= 1, "max_tracks must be ≥ 1");
  Require(o.track_min_spread_m >= 0.0, "track_min_spread_m must be ≥ 0");
  Require(o.track_line_gate_chi2 > 0.0, "track_line_gate_chi2 must be > 0");
  Require(o.extend_extent_max_nis > 0.0, "extend_extent_max_nis must be > 0");
  Require(o.chain_min_length_m >= 0.0, "chain_min_length_m must be ≥ 0");
}

EkfSlam MakeFilter(const EstimatorDef& def) {
  if (def.robot.sensors.empty()) {
    throw std::invalid_argument("estimator: robot has no IR sensors");
  }
  Validate(def.scenario);
  return EkfSlam(def.robot, def.odometry, ParseJacobianMode(def.jacobians), def.start,
                 def.start_covariance, def.scenario.max_incidence_rad);
}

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

// Normal standard deviation of a hit at range z of a beam along β about a line with normal n.
double NormalSigma(const SensorModel& sensor, double range_m, double beam_rad, Vec2 normal) {
  const double floor_m = 1e-3;  // keeps a grazing beam's weight finite
  return std::max(floor_m, sensor.noise_rel * range_m * std::abs(Dot(normal, UnitVector(beam_rad))));
}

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

BeamDecision::Kind KnownKind(const BeamObservation& obs, const EkfSlam& f) {
  const StateBlock* b = f.Find(obs.feature_id);
  if (b != nullptr && b->kind == StateKind::kWall) return BeamDecision::Kind::kKnownWall;
  return obs.segment == CornerSegment::kA ? BeamDecision::Kind::kCornerA
                                          : BeamDecision::Kind::kCornerB;
}

// A child of one branch: one candidate per beam, scored.
struct Child {
  int parent{0};
  std::vector<int> choice;  // per entry of `beams`
  double score{0.0};
  std::vector<double> nis_window;
};

}  // namespace

ScenarioEstimator::ScenarioEstimator(const EstimatorDef& def)
    : def_(def), options_(def.scenario) {
  def_.wall_init.min_spread_m = std::max(def_.wall_init.min_spread_m, options_.track_min_spread_m);
  branches_.emplace_back(MakeFilter(def));
}

std::string_view ScenarioEstimator::name() const {
  return best().filter.mode() == JacobianMode::kFej ? "fej" : "ekf";
}

void ScenarioEstimator::Predict(std::int32_t ticks_left, std::int32_t ticks_right) {
  PredictBranches(ticks_left, ticks_right);
}

void ScenarioEstimator::PredictBranches(std::int32_t ticks_left, std::int32_t ticks_right) {
  log_.push_back(LoggedPredict{ticks_left, ticks_right});
  odometer_m_ += std::abs(IncrementFromCounts(ticks_left, ticks_right, def_.robot).ds_m);
  for (ScenarioBranch& b : branches_) b.filter.Predict(ticks_left, ticks_right);
}

void ScenarioEstimator::Update(const std::vector<RangeReading>& scan,
                               const std::vector<OracleLabel>* /*oracle*/) {
  const int sensors = static_cast<int>(def_.robot.sensors.size());
  if (static_cast<int>(scan.size()) != sensors) {
    throw std::invalid_argument("scenario association: expected " + std::to_string(sensors) +
                                " readings per scan, got " + std::to_string(scan.size()));
  }
  ProcessScan(scan, next_scan_index_++);
  const bool over_limit = beams_since_root_ >= options_.ambiguity_max_beams ||
                          odometer_m_ - root_odometer_m_ >= options_.ambiguity_max_travel_m;
  if (branches_.size() > 1 && over_limit) DropAmbiguousBeamAndReplay();
}

void ScenarioEstimator::ProcessScan(const std::vector<RangeReading>& scan,
                                    std::int64_t scan_index) {
  const ScenarioOptions& o = options_;
  ++scenario_counters_.scans;
  // The branches this scan's children descend from. With one branch it is the committed
  // state: it becomes the root that replays start from (moved, not copied).
  const bool from_root = branches_.size() == 1;
  if (from_root) {
    root_ = std::move(branches_);
    branches_.clear();
    root_odometer_m_ = odometer_m_;
    log_.clear();
    beams_since_root_ = 0;
    std::erase_if(dropped_, [&](const auto& d) { return d.first < scan_index; });
  }
  log_.push_back(LoggedScan{scan, scan_index});

  const int sensors = static_cast<int>(scan.size());
  std::vector<int> beams;  // valid beams that take part
  std::vector<int> dropped_beams;
  for (int i = 0; i < sensors; ++i) {
    if (!scan[i].valid()) continue;
    ++beams_since_root_;
    if (dropped_.contains({scan_index, i})) {
      dropped_beams.push_back(i);
    } else {
      beams.push_back(i);
    }
  }
  const double z_span = def_.robot.sensors.front().max_range_m -
                        def_.robot.sensors.front().min_range_m;
  const double log_unexplained = std::log(o.p_unexplained / z_span);
  const double log_new_corner = std::log(o.p_new_corner / z_span);
  const double log_detect = std::log(o.detection_probability);
  const double log_missed = std::log(1.0 - o.detection_probability);

  // Score every child of every branch.
  std::vector<ScenarioBranch>& parents = from_root ? root_ : branches_;
  std::vector<std::vector<std::vector<BeamCandidate>>> candidates(parents.size());
  std::vector<Child> children;
  std::optional<Child> fallback;  // the best child ignoring health, if all fail it
  for (int bi = 0; bi < static_cast<int>(parents.size()); ++bi) {
    const ScenarioBranch& branch = parents[bi];
    auto& cands = candidates[bi];
    double base = branch.log_likelihood;
    std::vector<std::vector<PredictedHit>> hits(sensors);
    for (int i = 0; i < sensors; ++i) {
      if (scan[i].status == RangeReading::Status::kInvalid) continue;
      hits[i] = PredictHits(branch, i, o);
      if (scan[i].status != RangeReading::Status::kNoReturn) continue;
      for (const PredictedHit& h : hits[i]) {
        if (h.in_range && h.well_inside) {
          base += log_missed;
          break;
        }
      }
    }
    // Does candidate c of beam i pass through a feature it should have hit?
    const auto missed = [&](int i, const BeamCandidate& c) {
      for (const PredictedHit& h : hits[i]) {
        if (!h.in_range) continue;
        if (c.kind == BeamCandidate::Kind::kKnown && h.obs.feature_id == c.obs.feature_id &&
            h.obs.segment == c.obs.segment) {
          continue;
        }
        if (h.obs.predicted_m + o.missed_sigmas * std::sqrt(h.S) < scan[i].range_m) return true;
      }
      return false;
    };
    for (int i : beams) {
      cands.push_back(EnumerateCandidates(branch, i, scan[i].range_m, hits[i], o));
    }

    std::vector<int> choice(beams.size(), 0);
    while (true) {
      ++scenario_counters_.children_scored;
      double score = base;
      std::vector<BeamObservation> known;
      std::vector<double> nis;
      std::vector<int> corner_walls;
      bool conflict = false;
      for (std::size_t k = 0; k < beams.size(); ++k) {
        const BeamCandidate& c = cands[k][choice[k]];
        if (missed(beams[k], c)) score += log_missed;
        switch (c.kind) {
          case BeamCandidate::Kind::kKnown:
            known.push_back(c.obs);
            nis.push_back(c.nis);
            score += log_detect;
            break;
          case BeamCandidate::Kind::kNewCorner:
            if (std::find(corner_walls.begin(), corner_walls.end(), c.wall_id) !=
                corner_walls.end()) {
              conflict = true;
            }
            corner_walls.push_back(c.wall_id);
            score += log_new_corner;
            break;
          case BeamCandidate::Kind::kUnexplained:
            score += log_unexplained;
            break;
        }
      }
      if (!known.empty() && !conflict) {
        const Eigen::MatrixXd S = branch.filter.InnovationCovariance(known);
        Eigen::VectorXd nu(static_cast<int>(known.size()));
        for (std::size_t j = 0; j < known.size(); ++j) nu(static_cast<int>(j)) = known[j].nu;
        const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
        const double d2 = nu.dot(ldlt.solve(nu));
        const int k = static_cast<int>(known.size());
        const double joint_gate = k == 1   ? o.gate_one_beam_chi2
                                  : k == 2 ? o.gate_two_beams_chi2
                                           : ChiSquareQuantile(0.99, k);
        if (d2 > joint_gate) {
          conflict = true;
        } else {
          const double log_det = ldlt.vectorD().array().log().sum();
          score += -0.5 * (d2 + log_det + k * std::log(2.0 * kPi));
        }
      }
      if (!conflict) {
        Child child{bi, choice, score, branch.nis_window};
        for (double v : nis) child.nis_window.push_back(v);
        const int excess = static_cast<int>(child.nis_window.size()) - o.health_window;
        if (excess > 0) child.nis_window.erase(child.nis_window.begin(),
                                               child.nis_window.begin() + excess);
        double health = 0.0;
        for (double v : child.nis_window) health += v;
        if (health <= o.health_chi2) {
          children.push_back(std::move(child));
        } else {
          ++scenario_counters_.died_health;
          if (!fallback || child.score > fallback->score) fallback = std::move(child);
        }
      }
      // Next combination.
      std::size_t k = 0;
      for (; k < beams.size(); ++k) {
        if (++choice[k] < static_cast<int>(cands[k].size())) break;
        choice[k] = 0;
      }
      if (k == beams.size()) break;
    }
  }
  if (children.empty()) {  // every child failed its health: keep the best, window reset
    children.push_back(std::move(*fallback));
    children.back().nis_window.clear();
  }

  // Rank, prune by ratio, cap.
  std::stable_sort(children.begin(), children.end(),
                   [](const Child& a, const Child& b) { return a.score > b.score; });
  const double best_score = children.front().score;
  std::size_t keep = 0;
  while (keep < children.size() && keep < static_cast<std::size_t>(o.max_branches) &&
         children[keep].score >= best_score - o.prune_log_ratio) {
    ++keep;
  }
  scenario_counters_.died_pruned += static_cast<std::int64_t>(children.size() - keep);
  children.resize(keep);

  // Materialise the survivors, merging those whose maps agree with a better one.
  std::vector<int> uses(parents.size(), 0);
  for (const Child& child : children) ++uses[child.parent];
  std::vector<ScenarioBranch> next;
  std::vector<const Child*> made;  // the children behind `next`
  for (const Child& child : children) {
    // A child that only leaves some beams unexplained which a better sibling used has the
    // sibling's features, and the update it lacks moves the state by at most those beams'
    // νᵀS⁻¹ν (under the prior): when that is within the pose merge gate it merges unseen.
    bool merges_unseen = false;
    for (const Child* m : made) {
      if (m->parent != child.parent) continue;
      double lacking_nis = 0.0;
      bool subset = true;
      for (std::size_t k = 0; k < beams.size() && subset; ++k) {
        if (m->choice[k] == child.choice[k]) continue;
        const BeamCandidate& mine = candidates[child.parent][k][child.choice[k]];
        const BeamCandidate& theirs = candidates[child.parent][k][m->choice[k]];
        subset = mine.kind == BeamCandidate::Kind::kUnexplained &&
                 theirs.kind == BeamCandidate::Kind::kKnown;
        lacking_nis += theirs.nis;
      }
      if (subset && lacking_nis <= o.merge_pose_chi2) {
        merges_unseen = true;
        break;
      }
    }
    if (merges_unseen) {
      ++scenario_counters_.merged;
      --uses[child.parent];
      continue;
    }
    // The last child of a non-root parent takes it over; the others copy.
    ScenarioBranch nb = (--uses[child.parent] == 0 && !from_root)
                            ? std::move(parents[child.parent])
                            : parents[child.parent];
    const auto& cands = candidates[child.parent];
    nb.log_likelihood = child.score;
    nb.nis_window = child.nis_window;
    std::vector<BeamObservation> known;
    std::vector<double> known_nis;
    for (std::size_t k = 0; k < beams.size(); ++k) {
      const BeamCandidate& c = cands[k][child.choice[k]];
      if (c.kind == BeamCandidate::Kind::kKnown) {
        known.push_back(c.obs);
        known_nis.push_back(c.nis);
      }
    }
    if (!known.empty()) {
      nb.filter.ApplyUpdate(known);
      for (std::size_t j = 0; j < known.size(); ++j) {
        // The extent records where a feature surely was seen: a beam that fits it only
        // loosely (often the next wall's, past the end) updates the state but does not
        // widen it, nor does any beam a closed segment.
        if (known_nis[j] > o.extend_extent_max_nis) continue;
        if (nb.closed_segments.contains({known[j].feature_id, known[j].segment})) continue;
        nb.filter.ExtendExtent(known[j].feature_id, known[j].segment, known[j].along_m);
      }
    }
    int scan_clone_id = -1;
    for (int i = 0; i < sensors; ++i) {
      if (!scan[i].valid()) continue;
      if (std::find(dropped_beams.begin(), dropped_beams.end(), i) != dropped_beams.end()) {
        nb.decisions.push_back({scan_index, i, BeamDecision::Kind::kDropped, -1});
        continue;
      }
      const std::size_t k = std::find(beams.begin(), beams.end(), i) - beams.begin();
      const BeamCandidate& c = cands[k][child.choice[k]];
      if (c.kind == BeamCandidate::Kind::kKnown) {
        nb.decisions.push_back({scan_index, i, KnownKind(c.obs, nb.filter), c.obs.feature_id});
      } else if (c.kind == BeamCandidate::Kind::kNewCorner) {
        const int id = InitCorner(nb, c, i, scan[i].range_m);
        nb.decisions.push_back({scan_index, i, BeamDecision::Kind::kNewCorner, id});
      } else {
        HandleUnexplained(nb, i, scan[i].range_m, scan_index, scan_clone_id);
      }
    }
    MaintainTracks(nb);
    FuseCoincidentLines(nb, o);
    ++scenario_counters_.branches_materialised;
    bool merged = false;
    for (const ScenarioBranch& better : next) {
      if (MapsAgree(better, nb, o)) {
        merged = true;
        break;
      }
    }
    if (merged) {
      ++scenario_counters_.merged;
      continue;
    }
    next.push_back(std::move(nb));
    made.push_back(&child);
  }
  const double top = next.front().log_likelihood;
  for (ScenarioBranch& b : next) b.log_likelihood -= top;
  // Sequential commit: a leader far enough ahead of the runner-up takes the map.
  if (next.size() > 1 && next[0].log_likelihood - next[1].log_likelihood >= o.commit_log_ratio) {
    next.erase(next.begin() + 1, next.end());
  }
  branches_ = std::move(next);
  scenario_counters_.max_branches =
      std::max(scenario_counters_.max_branches, static_cast<int>(branches_.size()));
  if (branches_.size() == 1) Commit(branches_.front());
}

void ScenarioEstimator::HandleUnexplained(ScenarioBranch& branch, int sensor, double range_m,
                                          std::int64_t scan_index, int& scan_clone_id) {
  const ScenarioOptions& o = options_;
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
    if (line && line->spread_m >= 0.5 * def_.wall_init.min_spread_m) {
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
      odometer_m_ - pending.last_sample_odometer_m < def_.wall_init.sample_spacing_m) {
    return;
  }
  if (scan_clone_id < 0) scan_clone_id = f.AddPoseClone();
  pending.samples.push_back({scan_clone_id, sensor, range_m});
  pending.last_sample_odometer_m = odometer_m_;
  while (static_cast<int>(pending.samples.size()) > def_.wall_init.max_samples) {
    pending.samples.erase(pending.samples.begin());
  }
}

void ScenarioEstimator::MaintainTracks(ScenarioBranch& branch) {
  const ScenarioOptions& o = options_;
  EkfSlam& f = branch.filter;
  for (auto it = branch.tracks.begin(); it != branch.tracks.end();) {
    PendingWall& p = it->pending;
    if (p.samples.empty() || odometer_m_ - p.last_sample_odometer_m > def_.wall_init.timeout_m) {
      branch.track_outcomes.emplace_back(it->id, -1);
      it = branch.tracks.erase(it);
      continue;
    }
    // The full fit (O(n²) for its covariance) only once the cheap line has enough spread.
    const std::optional<TrackLine> line = FitTrackLine(f, *it);
    if (static_cast<int>(p.samples.size()) < def_.wall_init.min_samples || !line ||
        line->spread_m < def_.wall_init.min_spread_m) {
      ++it;
      continue;
    }
    const std::optional<WallCandidate> candidate = FitPendingWall(f, p);
    if (!candidate || !WallCandidateReady(*candidate, p, def_.wall_init)) {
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

void ScenarioEstimator::Commit(ScenarioBranch& branch) {
  ++scenario_counters_.commits;
  committed_.insert(committed_.end(), branch.decisions.begin(), branch.decisions.end());
  branch.decisions.clear();
  for (const auto& [track, wall] : branch.track_outcomes) track_outcome_[track] = wall;
  branch.track_outcomes.clear();
  for (const ScenarioBranch::Absorbed& a : branch.walls_absorbed) absorbed_[a.wall_id] = a;
  branch.walls_absorbed.clear();
}

void ScenarioEstimator::DropAmbiguousBeamAndReplay() {
  while (branches_.size() > 1) {
    const bool over_limit = beams_since_root_ >= options_.ambiguity_max_beams ||
                            odometer_m_ - root_odometer_m_ >= options_.ambiguity_max_travel_m;
    if (!over_limit || root_.empty()) return;
    // The first beam the branches disagree on.
    const std::vector<BeamDecision>& ref = branches_.front().decisions;
    std::optional<BeamDecision> disputed;
    for (std::size_t k = 0; k < ref.size() && !disputed; ++k) {
      for (const ScenarioBranch& b : branches_) {
        if (k >= b.decisions.size() || b.decisions[k].kind != ref[k].kind ||
            b.decisions[k].feature_id != ref[k].feature_id) {
          disputed = ref[k];
          break;
        }
      }
    }
    if (!disputed) {  // nothing to drop: they agree on every beam
      branches_.erase(branches_.begin() + 1, branches_.end());
      Commit(branches_.front());
      return;
    }
    dropped_.insert({disputed->scan, disputed->sensor});
    ++scenario_counters_.beams_dropped;
    ++scenario_counters_.replays;
    std::vector<LogEntry> log = std::move(log_);
    log_.clear();
    branches_ = root_;
    odometer_m_ = root_odometer_m_;
    for (const LogEntry& e : log) {
      if (const auto* p = std::get_if<LoggedPredict>(&e)) {
        PredictBranches(p->left, p->right);
      } else {
        const auto& s = std::get<LoggedScan>(e);
        ProcessScan(s.scan, s.index);
      }
    }
  }
}

std::vector<BeamDecision> ScenarioEstimator::decisions() const {
  std::vector<BeamDecision> out = committed_;
  out.insert(out.end(), best().decisions.begin(), best().decisions.end());
  std::map<int, int> outcome = track_outcome_;
  for (const auto& [track, wall] : best().track_outcomes) outcome[track] = wall;
  std::map<int, ScenarioBranch::Absorbed> absorbed = absorbed_;
  for (const ScenarioBranch::Absorbed& a : best().walls_absorbed) absorbed[a.wall_id] = a;
  for (BeamDecision& d : out) {
    if (d.kind == BeamDecision::Kind::kNewWall) {
      const auto it = outcome.find(d.feature_id);
      if (it == outcome.end()) {
        d.feature_id = -1;  // still pending
      } else if (it->second < 0) {
        d.kind = BeamDecision::Kind::kClutter;
        d.feature_id = -1;
      } else {
        d.feature_id = it->second;
      }
    } else if (d.kind == BeamDecision::Kind::kKnownWall) {
      const auto it = absorbed.find(d.feature_id);
      if (it != absorbed.end()) {
        d.kind = it->second.segment == CornerSegment::kA ? BeamDecision::Kind::kCornerA
                                                         : BeamDecision::Kind::kCornerB;
        d.feature_id = it->second.corner_id;
      }
    }
  }
  return out;
}

std::vector<MapFeature> ScenarioEstimator::map() const {
  const EkfSlam& f = best().filter;
  std::vector<MapFeature> out;
  for (const StateBlock& b : f.blocks()) {
    if (b.kind == StateKind::kPoseClone) continue;
    MapFeature m;
    m.id = b.id;
    m.type = b.kind == StateKind::kWall            ? MapFeature::Type::kWall
             : b.kind == StateKind::kConcaveCorner ? MapFeature::Type::kConcaveCorner
                                                   : MapFeature::Type::kConvexCorner;
    m.params.head(b.dim) = f.mean().segment(b.offset, b.dim);
    m.covariance.topLeftCorner(b.dim, b.dim) = f.covariance().block(b.offset, b.offset, b.dim, b.dim);
    m.extent_min = b.extent_min_m;
    m.extent_max = b.extent_max_m;
    out.push_back(m);
  }
  return out;
}

EstimatorCounters ScenarioEstimator::counters() const {
  EstimatorCounters c;
  for (const BeamDecision& d : decisions()) {
    switch (d.kind) {
      case BeamDecision::Kind::kKnownWall:
      case BeamDecision::Kind::kCornerA:
      case BeamDecision::Kind::kCornerB: ++c.beams_used; break;
      case BeamDecision::Kind::kNewWall:
      case BeamDecision::Kind::kNewCorner: ++c.beams_for_init; break;
      case BeamDecision::Kind::kClutter: ++c.beams_unlabelled; break;
      case BeamDecision::Kind::kDropped: ++c.beams_gated_out; break;
    }
  }
  c.walls_initialised = best().walls_initialised;
  c.corners_initialised = best().corners_initialised;
  return c;
}

std::unique_ptr<Estimator> MakeScenarioEkf(const EstimatorDef& def) {
  return std::make_unique<ScenarioEstimator>(def);
}

}  // namespace irslam::slam
