// One hypothesis (branch) of scenario based data association (SPEC §5.5): a filter copy with
// its log-likelihood, health window, delayed-init tracks and the decisions it has taken since
// the last commit; plus the candidate scenarios one beam can have in it.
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

#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include "slam/delayed_wall_init.h"
#include "slam/ekf_slam.h"
#include "slam/scenario_options.h"

namespace irslam::slam {

// What one beam was taken to be, as finally committed (or dropped).
struct BeamDecision {
  enum class Kind {
    kKnownWall,  // a mapped stand-alone wall (feature_id)
    kCornerA,    // segment A of a mapped corner (feature_id)
    kCornerB,    // segment B of a mapped corner
    kNewWall,    // a point of a wall being initialised (feature_id: the wall, −1 still pending)
    kNewCorner,  // initialised a corner from a known wall (feature_id: the corner)
    kClutter,    // explained by nothing in the map (its track never became a wall)
    kDropped,    // stayed ambiguous too long: not used
  };
  std::int64_t scan{0};  // index of the scan since the start
  int sensor{0};
  Kind kind{Kind::kClutter};
  int feature_id{-1};  // kNewWall before resolution: the branch's track id
};

// A delayed wall initialisation of unexplained beams.
struct WallTrack {
  int id{-1};
  PendingWall pending;
  Vec2 last_hit;  // world point of the latest beam that joined
};

struct ScenarioBranch {
  explicit ScenarioBranch(EkfSlam f) : filter(std::move(f)) {}

  EkfSlam filter;
  double log_likelihood{0.0};
  std::vector<double> nis_window;  // NIS of its latest known-feature beams, oldest first
  std::vector<WallTrack> tracks;
  int next_track_id{0};
  std::vector<BeamDecision> decisions;  // since the last commit
  // Outcomes of tracks since the last commit: (track id, wall feature id or −1 if dropped).
  std::vector<std::pair<int, int>> track_outcomes;
  // Walls that became a segment of a new corner since the last commit (the wall left the
  // state; beams decided on it are now beams on that segment).
  struct Absorbed {
    int wall_id;
    int corner_id;
    CornerSegment segment;
  };
  std::vector<Absorbed> walls_absorbed;
  // Corner segments closed by a chained corner at their far end (SPEC §5.3: a room's walls
  // chain from corner to corner): (feature id, segment). A closed segment's extent is the
  // distance between its two corners and a hit may pass it only by the tip margin.
  std::set<std::pair<int, CornerSegment>> closed_segments;
  // Pairs of map lines constrained to be one (FuseCoincidentLines), as (id, segment) pairs.
  std::set<std::pair<std::pair<int, CornerSegment>, std::pair<int, CornerSegment>>> fused_lines;
  int walls_initialised{0};
  int corners_initialised{0};

  double health_nis() const;  // Σ of nis_window
};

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

// Every feature that predicts a hit of beam `sensor` (for candidates, and for missed
// detections: a reading beyond an in-range predicted hit by more than missed_sigmas σ, or no
// return although a hit well inside an extent was predicted, means a mapped feature should
// have been seen and was not).
std::vector<PredictedHit> PredictHits(const ScenarioBranch& branch, int sensor,
                                      const ScenarioOptions& options);

// The candidates of beam `sensor` with reading `range_m` in `branch` (its predicted `hits`),
// unexplained last.
std::vector<BeamCandidate> EnumerateCandidates(const ScenarioBranch& branch, int sensor,
                                               double range_m,
                                               const std::vector<PredictedHit>& hits,
                                               const ScenarioOptions& options);

// Initialises the corner of candidate `c` (kNewCorner) in the branch's filter from its wall
// and the beam: full joint covariance (SPEC §5.3), the wall leaves the state. Returns the
// corner's id, or −1 when the corner would not be geometrically valid.
int InitCorner(ScenarioBranch& branch, const BeamCandidate& c, int sensor, double range_m);

// True when the piece [lo, hi] (along u(φ)) of line `wall` lies on a line the map already
// has — a wall or a corner segment within `max_angle_rad` and duplicate_offset_m — and within
// that feature's observed extent plus the association margin. A collinear piece beyond it
// (the wall behind a cabinet, on the far side of a door) is a line of its own. Feature
// `exclude_id` is not considered.
bool MappedLineCovers(const EkfSlam& f, const Eigen::Vector2d& wall, double lo, double hi,
                      double max_angle_rad, const ScenarioOptions& options, int exclude_id = -1);

// Loop closure on lines: two map lines (walls or corner segments of different features)
// that lie on one line — same free side, within duplicate_angle_rad and duplicate_offset_m,
// and their difference Δ = line_X − line_Y within χ²₂(0.99) = merge_wall_chi2 of its
// covariance J P Jᵀ — are made one by the perfect constraint Δ = 0 (an EKF update with
// R ≈ 0). So a wall mapped twice (the robot came back with drift before the first copy's
// extent reached it) becomes consistent, and collinear pieces (the room wall on both sides
// of a cabinet) share their line. Wherever the pieces lie: measured over seeds 1–12, fusing
// only pieces within the 0.5 m association margin of each other was worse in the furniture
// room (median ATE 6.7 cm) than not fusing (5.1 cm) or fusing all (4.1 cm). At most one
// pair per call (the lines move); returns the number fused (0 or 1).
int FuseCoincidentLines(ScenarioBranch& branch, const ScenarioOptions& options);

// Maps agree: same feature kinds and counts, and pose and features pairwise within the
// merge gates (Mahalanobis, covariances of `a`).
bool MapsAgree(const ScenarioBranch& a, const ScenarioBranch& b, const ScenarioOptions& options);

}  // namespace irslam::slam
