// The EKF / FEJ-EKF SLAM estimator with scenario based data association (SPEC §5.5): it sees
// only encoder ticks and ranges, keeps several hypotheses of what the beams hit, and lets the
// measurements decide.
//
// Per scan, for every live branch: the candidates of each beam (scenario_hypothesis.h); every
// combination (one candidate per beam) is a child scored by
//   Δℓ = ln N(ν_K; 0, S_K) + |K| ln P_D + Σ_new ln(p_new_corner/z_span)
//        + Σ_unexplained ln(p_unexplained/z_span) + Σ_missed ln(1 − P_D)
// (K: the beams on mapped features, gated jointly at χ²_|K|(0.99): 9.21 for two). Children
// failing branch health (Σ NIS of the last 10 beams > 23.2) die; the rest are ranked, those
// 6.9 below the best die, at most 8 live; children whose maps agree merge (the better stays).
// Commit (SPRT): a leader 6.9 ahead of the runner-up takes the map; the decisions of its
// lineage become final. While several branches live, the beams are undecided; when they stay
// so for 30 beams or 0.5 m of travel the first beam the branches disagree on is dropped: the
// filter is replayed from the last committed state without it.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <utility>
#include <variant>
#include <vector>

#include "slam/estimator.h"
#include "slam/scenario_hypothesis.h"
#include "slam/scenario_options.h"

namespace irslam::slam {

// What scenario association did since the start (for reports and tests).
struct ScenarioCounters {
  std::int64_t scans{0};
  std::int64_t children_scored{0};
  std::int64_t branches_materialised{0};
  std::int64_t died_health{0};    // children failing the health window
  std::int64_t died_pruned{0};    // ratio pruning and the N-best cap
  std::int64_t merged{0};         // children merged into a better one with an agreeing map
  std::int64_t commits{0};        // the branch set collapsed to one
  std::int64_t beams_dropped{0};  // ambiguous too long
  std::int64_t replays{0};
  int max_branches{1};
};

class ScenarioEstimator final : public Estimator {
 public:
  // Throws std::invalid_argument for an unknown jacobians name, a robot without sensors or
  // options out of range.
  explicit ScenarioEstimator(const EstimatorDef& def);

  std::string_view name() const override;
  void Predict(std::int32_t ticks_left, std::int32_t ticks_right) override;
  // `oracle` is ignored: scenario association never sees ground truth.
  void Update(const std::vector<RangeReading>& scan,
              const std::vector<OracleLabel>* oracle) override;
  Pose2 pose() const override { return best().filter.pose(); }
  Eigen::Matrix3d pose_covariance() const override { return best().filter.pose_covariance(); }
  std::vector<MapFeature> map() const override;
  EstimatorCounters counters() const override;
  int hypotheses() const override { return static_cast<int>(branches_.size()); }

  // Per scan and valid beam, the committed decision, in scan order; the beams of the scans
  // still undecided are those of the best branch. New-wall points carry the wall's feature
  // id once it was initialised (−1 while pending); a track that never became a wall is
  // reported as clutter; beams on a wall that later became a corner's segment are reported
  // on that segment.
  std::vector<BeamDecision> decisions() const;
  const ScenarioCounters& scenario_counters() const { return scenario_counters_; }
  const std::vector<ScenarioBranch>& branches() const { return branches_; }
  const ScenarioBranch& best() const { return branches_.front(); }  // sorted, best first
  const ScenarioOptions& options() const { return options_; }

 private:
  struct LoggedPredict {
    std::int32_t left, right;
  };
  struct LoggedScan {
    std::vector<RangeReading> scan;
    std::int64_t index;
  };
  using LogEntry = std::variant<LoggedPredict, LoggedScan>;

  void PredictBranches(std::int32_t ticks_left, std::int32_t ticks_right);
  void ProcessScan(const std::vector<RangeReading>& scan, std::int64_t scan_index);
  void HandleUnexplained(ScenarioBranch& branch, int sensor, double range_m,
                         std::int64_t scan_index, int& scan_clone_id);
  void MaintainTracks(ScenarioBranch& branch);
  void Commit(ScenarioBranch& branch);
  void DropAmbiguousBeamAndReplay();

  EstimatorDef def_;
  ScenarioOptions options_;
  std::vector<ScenarioBranch> branches_;  // best first
  double odometer_m_{0.0};

  // Sequential commit bookkeeping: the state of the last commit and what came after it.
  std::vector<ScenarioBranch> root_;  // empty or one branch
  double root_odometer_m_{0.0};
  std::vector<LogEntry> log_;
  int beams_since_root_{0};
  std::set<std::pair<std::int64_t, int>> dropped_;  // (scan, sensor)

  std::int64_t next_scan_index_{0};
  std::vector<BeamDecision> committed_;
  std::map<int, int> track_outcome_;  // committed lineage: track id → wall id (−1 dropped)
  std::map<int, ScenarioBranch::Absorbed> absorbed_;  // committed lineage: wall id → segment
  ScenarioCounters scenario_counters_;
  EstimatorCounters counters_;
};

// `--association scenario`: the EKF ("ekf") or FEJ-EKF ("fej") of def.jacobians with the
// association of def.scenario.
std::unique_ptr<Estimator> MakeScenarioEkf(const EstimatorDef& def);

}  // namespace irslam::slam
