// The scenarios one beam can have in a branch (SPEC §5.5): which mapped features predict a
// hit of the beam, and what its reading can be.
//
// Candidates of one beam with reading z in a branch:
//   known wall W         valid prediction, hit within W's extent ± margin, ν²/S ≤ 6.63
//   corner segment A / B valid prediction, hit within the segment's extent + margin, gated
//   new corner from W    hit point p off W by |n·p − r_w| ≥ corner_min_offset, its foot
//                        c = p − (n·p − r_w) n near an end of W's extent; type from the side:
//                        n·p − r_w > 0 ⇒ concave (the next wall stands in W's free space),
//                        < 0 ⇒ convex (it turns away behind W's line)
//   unexplained          always: clutter, or a point of a wall not yet mapped (it joins a
//                        delayed-init track; a track that never fits a line was clutter)
#pragma once

#include <vector>

#include "slam/corner_model.h"
#include "slam/ekf_slam.h"
#include "slam/scenario/branch.h"
#include "slam/scenario/scenario_options.h"

namespace irslam::slam::scenario {

struct BeamCandidate {
  enum class Kind { kKnown, kNewCorner, kUnexplained } kind{Kind::kUnexplained};
  BeamObservation obs;  // kKnown: the linearised beam (feature, segment)
  double nis{0.0};      // kKnown: ν²/S alone
  int wall_id{-1};      // kNewCorner: the feature holding the known line W
  bool from_corner{false};  // W is segment `source_segment` of corner `wall_id`, not a wall
  CornerSegment source_segment{CornerSegment::kA};
  CornerType corner_type{CornerType::kConcave};
  CornerSegment wall_segment{CornerSegment::kA};  // which segment of the new corner W becomes
};

// A mapped feature's predicted hit of one beam: valid geometry and within the feature's
// extent plus margin (features out of the beam's reach are skipped before predicting).
struct PredictedHit {
  BeamObservation obs;     // linearised at range 0: set range_m / nu for a reading
  double S{0.0};           // H P Hᵀ + R of the prediction
  bool in_range{false};    // predicted range within [min range, max range − margin]
  bool well_inside{false};  // inside the extent by missed_inner_margin_m
};

// The map's lines (r, φ) of one filter state in MapLines order (LineParams): computed once
// per branch and scan, shared by its beams' PredictHits and EnumerateCandidates.
struct LineParamsOf {
  const StateBlock* block;
  CornerSegment segment;
  Eigen::Vector2d wall;
};
std::vector<LineParamsOf> BranchLineParams(const EkfSlam& f);

// Every feature that predicts a hit of beam `sensor` (for candidates, and for missed
// detections: a reading beyond an in-range predicted hit by more than missed_sigmas σ, or no
// return although a hit well inside an extent was predicted, means a mapped feature should
// have been seen and was not).
std::vector<PredictedHit> PredictHits(const ScenarioBranch& branch, int sensor,
                                      const ScenarioOptions& options);
// … with the branch's lines of BranchLineParams(branch.filter).
std::vector<PredictedHit> PredictHits(const ScenarioBranch& branch, int sensor,
                                      const ScenarioOptions& options,
                                      const std::vector<LineParamsOf>& lines);

// The candidates of beam `sensor` with reading `range_m` in `branch` (its predicted `hits`),
// unexplained last.
std::vector<BeamCandidate> EnumerateCandidates(const ScenarioBranch& branch, int sensor,
                                               double range_m,
                                               const std::vector<PredictedHit>& hits,
                                               const ScenarioOptions& options);
// … with the branch's lines of BranchLineParams(branch.filter).
std::vector<BeamCandidate> EnumerateCandidates(const ScenarioBranch& branch, int sensor,
                                               double range_m,
                                               const std::vector<PredictedHit>& hits,
                                               const ScenarioOptions& options,
                                               const std::vector<LineParamsOf>& lines);

}  // namespace irslam::slam::scenario
