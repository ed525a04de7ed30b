#include "slam/scenario/scenario_estimator.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

#include "slam/map_conversion.h"
#include "slam/motion_model.h"
#include "slam/scenario/branch_merge.h"
#include "slam/scenario/wall_tracks.h"

namespace irslam::slam::scenario {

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
  Require(o.ambiguity_commit_log_ratio >= 0.0, "ambiguity_commit_log_ratio must be >= 0");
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

std::size_t BranchSetBytes(const std::vector<ScenarioBranch>& branches) {
  std::size_t bytes = 0;
  for (const ScenarioBranch& b : branches) {
    const auto n = static_cast<std::size_t>(b.filter.state_size());
    bytes += 8 * (n * n + n);
  }
  return bytes;
}

}  // namespace

ScenarioEstimator::ScenarioEstimator(const EstimatorDef& def)
    : ScenarioEstimator(def, kDefaultCheckpointBudgetBytes) {}

ScenarioEstimator::ScenarioEstimator(const EstimatorDef& def, std::size_t checkpoint_budget_bytes)
    : def_(def),
      options_(def.scenario),
      slip_(def.odometry.contact_slip_sigma_rel, def.odometry.contact_slip_correlation,
            ContactImpactCountCovariance(def.odometry, def.robot)),
      checkpoint_budget_bytes_(checkpoint_budget_bytes) {
  Validate(options_);
  def_.wall_init.min_spread_m = std::max(def_.wall_init.min_spread_m, options_.track_min_spread_m);
  branches_.emplace_back(MakeFilter(def, options_.max_incidence_rad),
                         RectilinearPrior(def.rectilinear));
}

std::string_view ScenarioEstimator::name() const {
  return EstimatorName(best().filter.mode());
}

void ScenarioEstimator::Predict(std::int32_t ticks_left, std::int32_t ticks_right) {
  PredictBranches(ticks_left, ticks_right, slip_.Next(bumper_, ticks_left, ticks_right));
}

void ScenarioEstimator::PredictBranches(std::int32_t ticks_left, std::int32_t ticks_right,
                                        const Eigen::Matrix2d& slip) {
  log_.push_back(LoggedPredict{ticks_left, ticks_right, slip});
  odometer_m_ += std::abs(IncrementFromCounts(ticks_left, ticks_right, def_.robot).ds_m);
  for (ScenarioBranch& b : branches_) b.filter.Predict(ticks_left, ticks_right, slip);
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

void ScenarioEstimator::StartFromRoot(std::int64_t scan_index) {
  root_ = std::move(branches_);
  branches_.clear();
  root_odometer_m_ = odometer_m_;
  log_.clear();
  checkpoints_.clear();
  checkpoint_bytes_ = 0;
  beams_since_root_ = 0;
  std::erase_if(dropped_, [&](const auto& d) { return d.first < scan_index; });
}

ScanBeams ScenarioEstimator::SelectBeams(const std::vector<RangeReading>& scan,
                                         std::int64_t scan_index) {
  ScanBeams beams;
  for (int i = 0; i < static_cast<int>(scan.size()); ++i) {
    if (!scan[i].valid()) continue;
    ++beams_since_root_;
    if (dropped_.contains({scan_index, i})) {
      beams.dropped.push_back(i);
    } else {
      beams.used.push_back(i);
    }
  }
  return beams;
}

void ScenarioEstimator::ProcessScan(const std::vector<RangeReading>& scan,
                                    std::int64_t scan_index) {
  ++scenario_counters_.scans;
  // The branches this scan's children descend from. With one branch it is the committed
  // state: it becomes the root that replays start from.
  const bool from_root = branches_.size() == 1;
  if (from_root) StartFromRoot(scan_index);
  // A later replay may start here: the parents are kept, within the budget.
  std::optional<Checkpoint> checkpoint;
  if (!from_root) {
    const std::size_t bytes = BranchSetBytes(branches_);
    if (checkpoint_bytes_ + bytes <= checkpoint_budget_bytes_) {
      checkpoint = Checkpoint{log_.size(), scan_index, odometer_m_, beams_since_root_, bytes, {}};
    }
  }
  log_.push_back(LoggedScan{scan, scan_index});
  const ScanBeams beams = SelectBeams(scan, scan_index);
  std::vector<ScenarioBranch>& parents = from_root ? root_ : branches_;
  const ScoredScan scored = ScoreChildren(parents, scan, beams, def_.robot.sensors.front(),
                                          options_, scenario_counters_);
  // The root is kept for replays, unless this scan has one child: it then ends with one
  // branch, which the next scan makes the root (no replay can start before that), so the
  // child takes the root over instead of copying it.
  const bool root_needed = from_root && scored.children.size() > 1;
  std::vector<ScenarioBranch> next =
      MakeBranches(parents, root_needed || checkpoint.has_value(), scored, scan, beams, scan_index);
  if (from_root && !root_needed) root_.clear();
  if (checkpoint) {
    checkpoint->branches = std::move(branches_);
    checkpoint_bytes_ += checkpoint->bytes;
    checkpoints_.push_back(std::move(*checkpoint));
    ++scenario_counters_.checkpoints_kept;
    scenario_counters_.checkpoint_bytes_max =
        std::max(scenario_counters_.checkpoint_bytes_max,
                 static_cast<std::int64_t>(checkpoint_bytes_));
  }
  const double top = next.front().log_likelihood;
  for (ScenarioBranch& b : next) b.log_likelihood -= top;
  // Sequential commit: a leader far enough ahead of the runner-up takes the map.
  if (next.size() > 1 &&
      next[0].log_likelihood - next[1].log_likelihood >= options_.commit_log_ratio) {
    next.erase(next.begin() + 1, next.end());
  }
  branches_ = std::move(next);
  scenario_counters_.max_branches =
      std::max(scenario_counters_.max_branches, static_cast<int>(branches_.size()));
  if (branches_.size() == 1) Commit(branches_.front());
}

std::vector<ScenarioBranch> ScenarioEstimator::MakeBranches(
    std::vector<ScenarioBranch>& parents, bool keep_parents, const ScoredScan& scored,
    const std::vector<RangeReading>& scan, const ScanBeams& beams, std::int64_t scan_index) {
  const TrackContext tracks{def_.wall_init, options_, odometer_m_};
  std::vector<int> uses(parents.size(), 0);
  for (const Child& child : scored.children) ++uses[child.parent];
  std::vector<ScenarioBranch> next;
  std::vector<const Child*> made;  // the children behind `next`
  for (const Child& child : scored.children) {
    if (MergesUnseen(child, made, scored, beams, options_)) {
      ++scenario_counters_.merged;
      --uses[child.parent];
      continue;
    }
    // The last child of a parent not kept takes it over; the others copy.
    ScenarioBranch nb = (--uses[child.parent] == 0 && !keep_parents)
                            ? std::move(parents[child.parent])
                            : parents[child.parent];
    MaterialiseChild(nb, child, scored, scan, beams, scan_index, tracks);
    ++scenario_counters_.branches_materialised;
    const bool merged = std::any_of(next.begin(), next.end(), [&](const ScenarioBranch& better) {
      return MapsAgree(better, nb, options_);
    });
    if (merged) {
      ++scenario_counters_.merged;
      continue;
    }
    next.push_back(std::move(nb));
    made.push_back(&child);
  }
  return next;
}

void ScenarioEstimator::Commit(ScenarioBranch& branch) {
  ++scenario_counters_.commits;
  committed_.insert(committed_.end(), branch.decisions.begin(), branch.decisions.end());
  branch.decisions.clear();
  for (const auto& [track, wall] : branch.track_outcomes) track_outcome_[track] = wall;
  branch.track_outcomes.clear();
  for (const ScenarioBranch::Absorbed& a : branch.walls_absorbed) absorbed_[a.wall_id] = a;
  branch.walls_absorbed.clear();
  committed_nis_sum_ += branch.nis_sum;
  committed_nis_beams_ += branch.nis_beams;
  branch.nis_sum = 0.0;
  branch.nis_beams = 0;
}

void ScenarioEstimator::DropAmbiguousBeamAndReplay() {
  while (branches_.size() > 1) {
    const bool over_limit = beams_since_root_ >= options_.ambiguity_max_beams ||
                            odometer_m_ - root_odometer_m_ >= options_.ambiguity_max_travel_m;
    if (!over_limit || root_.empty()) return;
    // The first beam the branches disagree on.
    const std::vector<BeamDecision>& ref = branches_.front().decisions;
    const auto differs = [&ref](const ScenarioBranch& b, std::size_t k) {
      return k >= b.decisions.size() || b.decisions[k].kind != ref[k].kind ||
             b.decisions[k].feature_id != ref[k].feature_id;
    };
    std::optional<std::size_t> disputed_at;
    for (std::size_t k = 0; k < ref.size() && !disputed_at; ++k) {
      if (std::any_of(branches_.begin(), branches_.end(),
                      [&](const ScenarioBranch& b) { return differs(b, k); })) {
        disputed_at = k;
      }
    }
    if (!disputed_at) {  // nothing to drop: they agree on every beam
      branches_.erase(branches_.begin() + 1, branches_.end());
      Commit(branches_.front());
      return;
    }
    // N-scan decision (multiple hypothesis tracking's N-scan-back pruning): when the leader
    // is far enough ahead of every branch that decided the disputed beam otherwise, those
    // branches die and the leader's decision stands; the survivors go on to the next
    // disputed beam. Otherwise the beam is dropped and the scans since are replayed.
    const std::size_t k = *disputed_at;
    double rival = -std::numeric_limits<double>::infinity();
    for (const ScenarioBranch& b : branches_) {
      if (differs(b, k)) rival = std::max(rival, b.log_likelihood);
    }
    if (branches_.front().log_likelihood - rival >= options_.ambiguity_commit_log_ratio) {
      ++scenario_counters_.deadline_decisions;
      // The leader never differs from itself and stays first, so `ref` stays valid.
      std::erase_if(branches_, [&](const ScenarioBranch& b) { return differs(b, k); });
      if (branches_.size() == 1) Commit(branches_.front());
      continue;
    }
    const BeamDecision disputed = ref[k];
    dropped_.insert({disputed.scan, disputed.sensor});
    ++scenario_counters_.beams_dropped;
    ++scenario_counters_.replays;
    // The latest kept state before the disputed scan; none: the last committed state.
    std::size_t from = checkpoints_.size();
    while (from > 0 && checkpoints_[from - 1].scan_index > disputed.scan) --from;
    std::vector<LogEntry> log;
    if (from == 0) {
      log = std::move(log_);
      log_.clear();
      checkpoints_.clear();
      checkpoint_bytes_ = 0;
      branches_ = root_;
      odometer_m_ = root_odometer_m_;
    } else {
      Checkpoint& c = checkpoints_[from - 1];
      ++scenario_counters_.replays_from_checkpoint;
      log.assign(std::make_move_iterator(log_.begin() + static_cast<std::ptrdiff_t>(c.log_size)),
                 std::make_move_iterator(log_.end()));
      log_.erase(log_.begin() + static_cast<std::ptrdiff_t>(c.log_size), log_.end());
      branches_ = std::move(c.branches);
      odometer_m_ = c.odometer_m;
      beams_since_root_ = c.beams_since_root;
      for (std::size_t k = from - 1; k < checkpoints_.size(); ++k) {
        checkpoint_bytes_ -= checkpoints_[k].bytes;
      }
      checkpoints_.resize(from - 1);
    }
    for (const LogEntry& e : log) {
      if (const auto* p = std::get_if<LoggedPredict>(&e)) {
        PredictBranches(p->left, p->right, p->slip);
      } else {
        const auto& s = std::get<LoggedScan>(e);
        ++scenario_counters_.scans_replayed;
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

std::vector<MapFeature> ScenarioEstimator::map() const { return MapOfFilter(best().filter); }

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
  c.nis_sum = committed_nis_sum_ + best().nis_sum;
  c.nis_beams = committed_nis_beams_ + best().nis_beams;
  c.walls_initialised = best().walls_initialised;
  c.corners_initialised = best().corners_initialised;
  return c;
}

}  // namespace irslam::slam::scenario

namespace irslam::slam {

std::unique_ptr<Estimator> MakeScenarioEkf(const EstimatorDef& def) {
  return std::make_unique<scenario::ScenarioEstimator>(def);
}

}  // namespace irslam::slam
