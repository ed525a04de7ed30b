// One hypothesis (branch) of scenario based data association (SPEC §5.5): a copy of the
// filter with its log-likelihood, its health window, its delayed-init tracks and the
// decisions it has taken since the last commit.
#pragma once

#include <set>
#include <utility>
#include <vector>

#include "core/vec2.h"
#include "slam/beam_decision.h"
#include "slam/corner_model.h"
#include "slam/delayed_wall_init.h"
#include "slam/ekf_slam.h"
#include "slam/rectilinear.h"

namespace irslam::slam::scenario {

// A delayed wall initialisation of unexplained beams: the hit points that may be one wall.
struct WallTrack {
  int id{-1};
  PendingWall pending;
  Vec2 last_hit;  // world point of the latest beam that joined
};

// A line of the map named by its feature and segment (kA for a wall).
using LineKey = std::pair<int, CornerSegment>;

struct ScenarioBranch {
  explicit ScenarioBranch(EkfSlam f, RectilinearPrior prior = RectilinearPrior{})
      : filter(std::move(f)), rectilinear(std::move(prior)) {}

  EkfSlam filter;
  RectilinearPrior rectilinear;  // its axis families and decisions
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
  // chain from corner to corner). A closed segment's extent is the distance between its two
  // corners and a hit may pass it only by the tip margin.
  std::set<LineKey> closed_segments;
  // Pairs of map lines constrained to be one (line_fusion.h).
  std::set<std::pair<LineKey, LineKey>> fused_lines;
  int walls_initialised{0};
  int corners_initialised{0};
  // Σ ν²/S and count of the known-feature beams this branch used (time-averaged NIS).
  double nis_sum{0.0};
  int nis_beams{0};

  double health_nis() const;  // Σ of nis_window
};

}  // namespace irslam::slam::scenario
