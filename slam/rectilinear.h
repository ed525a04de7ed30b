// The rectilinear prior of indoor maps: most walls of a building lie on a few axis families,
// each wall parallel or perpendicular to its family's axis α. Knowing that a newly mapped
// wall is on an axis turns the wall into an absolute heading measurement, so the heading
// stops drifting between rooms — the prior that cut the particles sparse-sensing SLAM needs
// by 5–15× (Beevers & Huang, "SLAM with sparse sensing", ICRA 2006; "Inferring and enforcing
// relative constraints in SLAM", WAFR 2006). Walls that are not on an axis stay free: the
// prior is a hypothesis test per feature, never a forced snap.
//
// State: each family's α is a filter state (StateKind::kAxis) created as a copy of the
// direction of the wall that founds it (a perfectly correlated copy: G = [1 at φ_w], no
// noise), so α is as uncertain as that wall and moves with every update; under a global
// rotation δψ it turns with the map (FEJ nullspace row [0, 0, 1]).
//
// Test of one wall or corner with direction φ (a corner's φ_c) against family α:
//   δ = φ − α − k·π/2 wrapped to (−π/4, π/4],   H = [+1 at φ, −1 at α],   S = H P Hᵀ
//   on axis:  L_on  = p_on · N(δ; 0, S + σ_t²)        free: L_free = (1 − p_on) · 2/π
// (a free wall's deviation is uniform over the quadrant). The test is made once √S is under
// decide_sigma_rad — before that a wall's direction cannot tell an off-axis wall from heading
// drift. On axis when ln L_on − ln L_free ≥ decide_log_ratio: the constraint δ = 0 is applied
// as an EKF update with R = σ_t² (the building's tolerance), linear in the state, so
// H·N = 0 holds and FEJ's observability is kept. Free when ln L_free − ln L_on ≥
// decide_log_ratio for every family: then the wall may found a new family (up to
// max_families; a first diagonal wall founds its own family and the rectilinear ones the
// next). Undecided features are tested again at the next scan. A feature whose deviation is
// already known to within the tolerance (√S ≤ 1.5 σ_t: a corner made from an axis wall) is
// on the axis without a second update, so no information is counted twice.
#pragma once

#include <set>
#include <vector>

#include "core/angle.h"
#include "slam/ekf_slam.h"

namespace irslam::slam {

struct RectilinearOptions {
  bool enabled{true};
  double on_axis_prior{0.9};                  // p_on: share of walls built on an axis
  double tolerance_rad{DegToRad(0.25)};       // σ_t: how exactly they are built
  double decide_sigma_rad{DegToRad(1.5)};     // test once √S is under this
  double decide_log_ratio{4.6};               // ln 100: a decision is 100:1
  double found_sigma_rad{DegToRad(2.0)};      // a wall founds a family once σ_φ is under this
  int max_families{2};
};

// The families of one filter and what was decided for its features (a value type: a scenario
// branch owns one with its filter).
class RectilinearPrior {
 public:
  explicit RectilinearPrior(RectilinearOptions options = {}) : options_(options) {}

  // Tests the filter's undecided walls and corners; applies the constraint of those on an
  // axis, founds families. Returns the number of constraint updates applied.
  int Apply(EkfSlam& filter);

  const std::vector<int>& families() const { return families_; }  // kAxis block ids
  bool on_axis(int feature_id) const { return on_axis_.contains(feature_id); }
  bool free(int feature_id) const { return free_.contains(feature_id); }
  const RectilinearOptions& options() const { return options_; }

 private:
  void FoundFamily(EkfSlam& filter, int wall_id);

  RectilinearOptions options_;
  std::vector<int> families_;
  std::set<int> on_axis_;  // feature ids constrained to a family
  std::set<int> free_;     // feature ids decided free of every family
};

}  // namespace irslam::slam
