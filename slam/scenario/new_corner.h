// Initialises the corner a kNewCorner candidate names, in its branch: the shared corner
// augmentation (slam/corner_init.h) plus the branch's bookkeeping of absorbed walls and
// closed segments.
#pragma once

#include "slam/scenario/branch.h"
#include "slam/scenario/candidates.h"

namespace irslam::slam::scenario {

// Returns the corner's id, or −1 when the candidate's known line is no longer in the map.
int InitCorner(ScenarioBranch& branch, const BeamCandidate& c, int sensor, double range_m);

}  // namespace irslam::slam::scenario
