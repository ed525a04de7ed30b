// Map lines that are one wall (SPEC §5.5 loop closure on lines): whether a piece of line is
// already in the map, and the fusion of two map lines that lie on one line.
#pragma once

#include <Eigen/Core>

#include "slam/ekf_slam.h"
#include "slam/scenario/branch.h"
#include "slam/scenario/scenario_options.h"

namespace irslam::slam::scenario {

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

}  // namespace irslam::slam::scenario
