// When two branches hold the same map: the merge test of SPEC §5.5 ("branches whose maps
// agree are merged").
#pragma once

#include "slam/scenario/branch.h"
#include "slam/scenario/scenario_options.h"

namespace irslam::slam::scenario {

// Maps agree: same feature kinds and counts, and pose and features pairwise within the
// merge gates (Mahalanobis, covariances of `a`).
bool MapsAgree(const ScenarioBranch& a, const ScenarioBranch& b, const ScenarioOptions& options);

}  // namespace irslam::slam::scenario
