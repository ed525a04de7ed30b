// The children of the live branches for one scan (SPEC §5.5): every combination of one
// candidate per beam, scored, gated, checked for branch health, ranked, pruned and capped;
// and the making of a child into a branch.
//
// Score of a child (added to its parent's log-likelihood):
//   Δℓ = ln N(ν_K; 0, S_K) + |K| ln P_D + Σ_new ln(p_new_corner/z_span)
//        + Σ_unexplained ln(p_unexplained/z_span) + Σ_missed ln(1 − P_D)
// K: the beams on mapped features, gated jointly at χ²_|K|(0.99) (9.21 for two). A child
// whose health window (Σ NIS of its last 10 known beams) exceeds 23.2 dies; if all die, the
// best keeps living with its window reset. Children 6.9 below the best die, at most 8 live.
#pragma once

#include <cstdint>
#include <vector>

#include "core/sensor_frame.h"
#include "slam/robot_model.h"
#include "slam/scenario/branch.h"
#include "slam/scenario/candidates.h"
#include "slam/scenario/scenario_counters.h"
#include "slam/scenario/scenario_options.h"
#include "slam/scenario/wall_tracks.h"

namespace irslam::slam::scenario {

// The beams of one scan that take part: valid readings not dropped as ambiguous earlier.
struct ScanBeams {
  std::vector<int> used;     // sensor indices
  std::vector<int> dropped;  // valid readings dropped by an earlier replay
};

// A child of one branch: one candidate per used beam, scored.
struct Child {
  int parent{0};
  std::vector<int> choice;  // per entry of ScanBeams::used: index into its candidates
  double score{0.0};
  std::vector<double> nis_window;
};

struct ScoredScan {
  std::vector<std::vector<std::vector<BeamCandidate>>> candidates;  // [parent][beam][k]
  std::vector<Child> children;  // ranked best first, pruned and capped (never empty)
};

// `range_model` gives the span z_span = max range − min range of a reading no feature explains.
ScoredScan ScoreChildren(const std::vector<ScenarioBranch>& parents,
                         const std::vector<RangeReading>& scan, const ScanBeams& beams,
                         const SensorModel& range_model, const ScenarioOptions& options,
                         ScenarioCounters& counters);

// True when `child` only leaves some beams unexplained that an already made sibling `made`
// (same parent) used, and the update it lacks moves the state by at most those beams'
// νᵀS⁻¹ν (under the prior) within the pose merge gate: it would merge, so it is not made.
bool MergesUnseen(const Child& child, const std::vector<const Child*>& made,
                  const ScoredScan& scored, const ScanBeams& beams, const ScenarioOptions& options);

// Makes `child` of `branch` (a copy of its parent, or the parent itself): the joint update of
// its known beams, extents, decisions, new corners, tracks and line fusion.
void MaterialiseChild(ScenarioBranch& branch, const Child& child, const ScoredScan& scored,
                      const std::vector<RangeReading>& scan, const ScanBeams& beams,
                      std::int64_t scan_index, const TrackContext& tracks);

}  // namespace irslam::slam::scenario
