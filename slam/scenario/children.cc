#include "slam/scenario/children.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Cholesky>

#include "core/angle.h"
#include "slam/chi_square.h"
#include "slam/scenario/line_fusion.h"
#include "slam/scenario/new_corner.h"

namespace irslam::slam::scenario {

namespace {

BeamDecision::Kind KnownKind(const BeamObservation& obs, const EkfSlam& f) {
  const StateBlock* b = f.Find(obs.feature_id);
  if (b != nullptr && b->kind == StateKind::kWall) return BeamDecision::Kind::kKnownWall;
  return obs.segment == CornerSegment::kA ? BeamDecision::Kind::kCornerA
                                          : BeamDecision::Kind::kCornerB;
}

}  // namespace

namespace {

// The prior terms of a child's score (scenario_options.h).
struct ScoreTerms {
  double log_unexplained, log_new_corner, log_detect, log_missed;
};

// ln N(ν; 0, S) of the known beams jointly, or nullopt when they fail the joint gate
// χ²_|K|(0.99) (6.63 for one beam, 9.21 for two).
std::optional<double> JointLogLikelihood(const EkfSlam& filter,
                                         const std::vector<BeamObservation>& known,
                                         const ScenarioOptions& o) {
  const Eigen::MatrixXd S = filter.InnovationCovariance(known);
  Eigen::VectorXd nu(static_cast<int>(known.size()));
  for (std::size_t j = 0; j < known.size(); ++j) nu(static_cast<int>(j)) = known[j].nu;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(S);
  const double d2 = nu.dot(ldlt.solve(nu));
  const int k = static_cast<int>(known.size());
  const double joint_gate = k == 1   ? o.gate_one_beam_chi2
                            : k == 2 ? o.gate_two_beams_chi2
                                     : ChiSquareQuantile(0.99, k);
  if (d2 > joint_gate) return std::nullopt;
  const double log_det = ldlt.vectorD().array().log().sum();
  return -0.5 * (d2 + log_det + k * std::log(2.0 * kPi));
}

// Every child of parent `bi`: the candidates of its beams into `cands`, the healthy children
// into `children`, the best unhealthy one into `fallback`.
void ScoreBranchChildren(const ScenarioBranch& branch, int bi,
                         const std::vector<RangeReading>& scan, const std::vector<int>& beams,
                         const ScoreTerms& t, const ScenarioOptions& o,
                         ScenarioCounters& counters,
                         std::vector<std::vector<BeamCandidate>>& cands,
                         std::vector<Child>& children, std::optional<Child>& fallback) {
  const int sensors = static_cast<int>(scan.size());
  double base = branch.log_likelihood;
  std::vector<std::vector<PredictedHit>> hits(sensors);
  const std::vector<LineParamsOf> lines = BranchLineParams(branch.filter);
  for (int i = 0; i < sensors; ++i) {
    if (scan[i].status == RangeReading::Status::kInvalid) continue;
    hits[i] = PredictHits(branch, i, o, lines);
    if (scan[i].status != RangeReading::Status::kNoReturn) continue;
    for (const PredictedHit& h : hits[i]) {
      if (h.in_range && h.well_inside) {
        base += t.log_missed;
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
  for (int i : beams) cands.push_back(EnumerateCandidates(branch, i, scan[i].range_m, hits[i], o, lines));
  // missed() of every candidate, once (each combination below adds its candidates' terms).
  std::vector<std::vector<char>> misses(beams.size());
  for (std::size_t k = 0; k < beams.size(); ++k) {
    for (const BeamCandidate& c : cands[k]) misses[k].push_back(missed(beams[k], c) ? 1 : 0);
  }

  std::vector<int> choice(beams.size(), 0);
  std::vector<BeamObservation> known;  // per combination, kept to reuse their storage
  std::vector<double> nis;
  std::vector<int> corner_walls;
  while (true) {
    ++counters.children_scored;
    double score = base;
    known.clear();
    nis.clear();
    corner_walls.clear();
    bool conflict = false;
    for (std::size_t k = 0; k < beams.size(); ++k) {
      const BeamCandidate& c = cands[k][choice[k]];
      if (misses[k][choice[k]] != 0) score += t.log_missed;
      switch (c.kind) {
        case BeamCandidate::Kind::kKnown:
          known.push_back(c.obs);
          nis.push_back(c.nis);
          score += t.log_detect;
          break;
        case BeamCandidate::Kind::kNewCorner:
          // Two beams cannot make two corners of one wall in one scan.
          if (std::find(corner_walls.begin(), corner_walls.end(), c.wall_id) !=
              corner_walls.end()) {
            conflict = true;
          }
          corner_walls.push_back(c.wall_id);
          score += t.log_new_corner;
          break;
        case BeamCandidate::Kind::kUnexplained:
          score += t.log_unexplained;
          break;
      }
    }
    if (!known.empty() && !conflict) {
      const std::optional<double> joint = JointLogLikelihood(branch.filter, known, o);
      if (joint) {
        score += *joint;
      } else {
        conflict = true;
      }
    }
    if (!conflict) {
      Child child{bi, choice, score, branch.nis_window};
      for (double v : nis) child.nis_window.push_back(v);
      const int excess = static_cast<int>(child.nis_window.size()) - o.health_window;
      if (excess > 0) {
        child.nis_window.erase(child.nis_window.begin(), child.nis_window.begin() + excess);
      }
      double health = 0.0;
      for (double v : child.nis_window) health += v;
      if (health <= o.health_chi2) {
        children.push_back(std::move(child));
      } else {
        ++counters.died_health;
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

}  // namespace

ScoredScan ScoreChildren(const std::vector<ScenarioBranch>& parents,
                         const std::vector<RangeReading>& scan, const ScanBeams& scan_beams,
                         const SensorModel& range_model, const ScenarioOptions& o,
                         ScenarioCounters& counters) {
  const double z_span = range_model.max_range_m - range_model.min_range_m;
  const ScoreTerms terms{std::log(o.p_unexplained / z_span), std::log(o.p_new_corner / z_span),
                         std::log(o.detection_probability),
                         std::log(1.0 - o.detection_probability)};
  ScoredScan out;
  out.candidates.resize(parents.size());
  std::vector<Child>& children = out.children;
  std::optional<Child> fallback;  // the best child ignoring health, if all fail it
  for (int bi = 0; bi < static_cast<int>(parents.size()); ++bi) {
    ScoreBranchChildren(parents[bi], bi, scan, scan_beams.used, terms, o, counters,
                        out.candidates[bi], children, fallback);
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
  counters.died_pruned += static_cast<std::int64_t>(children.size() - keep);
  children.resize(keep);
  return out;
}

bool MergesUnseen(const Child& child, const std::vector<const Child*>& made,
                  const ScoredScan& scored, const ScanBeams& scan_beams,
                  const ScenarioOptions& o) {
  const std::vector<int>& beams = scan_beams.used;
  const auto& candidates = scored.candidates;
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
    if (subset && lacking_nis <= o.merge_pose_chi2) return true;
  }
  return false;
}

void MaterialiseChild(ScenarioBranch& nb, const Child& child, const ScoredScan& scored,
                      const std::vector<RangeReading>& scan, const ScanBeams& scan_beams,
                      std::int64_t scan_index, const TrackContext& tracks) {
  const ScenarioOptions& o = tracks.options;
  const std::vector<int>& beams = scan_beams.used;
  const int sensors = static_cast<int>(scan.size());
  const auto& cands = scored.candidates[child.parent];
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
    for (const double v : known_nis) nb.nis_sum += v;
    nb.nis_beams += static_cast<int>(known_nis.size());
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
    if (std::find(scan_beams.dropped.begin(), scan_beams.dropped.end(), i) != scan_beams.dropped.end()) {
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
      AddToTrack(nb, i, scan[i].range_m, scan_index, scan_clone_id, tracks);
    }
  }
  MaintainTracks(nb, tracks);
  if (o.fuse_lines) FuseCoincidentLines(nb, o);
  nb.rectilinear.Apply(nb.filter);
}

}  // namespace irslam::slam::scenario
