// Delayed initialisation of walls from beams no mapped feature explains (SPEC §5.4, §5.5):
// each unexplained hit joins the track whose line it fits (or starts one); a track whose
// points fit one line as the sensor noise says, span enough of it and see it at a valid
// incidence becomes a wall; a track that never does was clutter.
#pragma once

#include <cstdint>

#include "slam/delayed_wall_init.h"
#include "slam/scenario/branch.h"
#include "slam/scenario/scenario_options.h"

namespace irslam::slam::scenario {

struct TrackContext {
  const WallInitOptions& wall_init;
  const ScenarioOptions& options;
  double odometer_m{0.0};  // the robot's travel so far (own odometry)
};

// Puts the unexplained beam `sensor` (reading `range_m`) of scan `scan_index` on the track
// whose line it fits within track_line_gate_chi2 (Mahalanobis distance from the line: the
// line's offset variance where the hit lies plus the hit's normal noise), or on an unfitted
// track within track_point_gate_m of its last hit, or on a new track; records the decision.
// A beam adds a sample (a pose clone shared by the scan's beams, `scan_clone_id`) every
// sample_spacing_m of travel.
void AddToTrack(ScenarioBranch& branch, int sensor, double range_m, std::int64_t scan_index,
                int& scan_clone_id, const TrackContext& ctx);

// Initialises the walls of ready tracks, drops stale ones, removes unused clones.
void MaintainTracks(ScenarioBranch& branch, const TrackContext& ctx);

}  // namespace irslam::slam::scenario
