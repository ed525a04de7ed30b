// Every threshold of scenario based data association (SPEC §5.5), with SPEC's defaults.
//
// Score of a branch (log-likelihood, summed over its scans):
//   known feature, beams j ∈ K jointly:  ln N(ν_K; 0, S_K) + |K| ln P_D
//   new corner (the beam initialises it): ln(p_new_corner / z_span)
//   unexplained (clutter or a new wall's point, kept in a delayed-init track):
//                                          ln(p_unexplained / z_span)
//   missed detection (a mapped feature predicts a hit nearer than the reading by 3σ, or
//   well inside its extent while the beam had no return): ln(1 − P_D)
//   z_span = max range − min range: a reading the map does not explain is uniform over it.
#pragma once

#include "core/angle.h"

namespace irslam::slam::scenario {

struct ScenarioOptions {
  // Gates (SPEC §5.5).
  double gate_one_beam_chi2{6.63};   // 6.63 = χ²₁(0.99): νᵀS⁻¹ν of one beam
  double gate_two_beams_chi2{9.21};  // 9.21 = χ²₂(0.99): both beams jointly (pose-correlated)

  // Geometric validity of a candidate.
  double max_incidence_rad{DegToRad(70.0)};  // beam vs feature normal
  double extent_margin_m{0.50};   // hit may lie this far beyond a feature's observed extent
                                  // (the front beam reaches ~0.4 m ahead of the side beam)
  double corner_tip_margin_m{0.05};  // ... and this far past a corner point (spot width)
                                     // or past a closed segment's far corner
  double extend_extent_max_nis{2.71};  // only beams with ν²/S under χ²₁(0.90) widen the
                                       // observed extent (beams past a wall's end that fit it
                                       // loosely are mostly the next wall's)

  // Score terms.
  double detection_probability{0.95};  // P_D of a mapped feature in the beam's valid range
  double p_unexplained{0.05};  // prior weight of "clutter / new wall" per beam
  double p_new_corner{0.05};   // prior weight of "a new corner of this known wall" per beam
  double missed_sigmas{3.0};  // reading this many σ beyond a predicted hit: it was missed
  double missed_inner_margin_m{0.10};  // no return: missed only this far inside the extent
  double missed_range_margin_m{0.05};  // ... and for predictions under max range − this

  // Branch health: Σ NIS over the last `health_window` beams ≤ health_chi2 or the branch dies.
  int health_window{10};
  double health_chi2{23.2};  // 23.2 = χ²₁₀(0.99)

  // Pruning, N-best cap, commit.
  double prune_log_ratio{6.9};  // ln(10³): a branch this far below the best dies
  int max_branches{8};          // N-best cap
  double commit_log_ratio{6.9};  // SPRT: leader ahead of the runner-up by this ⇒ commit
  int ambiguity_max_beams{30};   // undecided for this many beams ⇒ the beams are dropped
  double ambiguity_max_travel_m{0.5};  // ... or for this much travel
  // ... but first the earliest disputed beam is decided for the leader when it is this far
  // (ln 100) ahead of every branch that decided that beam otherwise; they die (multiple
  // hypothesis tracking's N-scan pruning). 0: never drop; ≥ the largest gap: always drop.
  double ambiguity_commit_log_ratio{4.6};

  // Merging: two branches agree when their maps have the same features (kind by kind) and
  // every feature and the pose differ by a Mahalanobis distance under these (χ²(0.99)).
  double merge_pose_chi2{11.34};     // 11.34 = χ²₃(0.99)
  double merge_wall_chi2{9.21};      // 9.21 = χ²₂(0.99)
  double merge_corner_chi2{11.34};   // 11.34 = χ²₃(0.99)

  // New corner from a known wall W (thesis §2.4: concave — the front beam meets the next wall
  // early; convex — the side beam loses W and finds the wall turning away).
  double corner_min_offset_m{0.04};  // |n·p − r_w| of the hit point p: clearly off W, and
  double corner_min_offset_sigmas{2.0};  // at least this many range σ (σ = noise_rel · z)
  double corner_max_offset_m{0.80};  // ... and within a beam's reach of W (max range)
  double corner_max_distance_m{1.00};  // the corner point this close to the sensor
  // Chaining (SPEC §5.3: a corner's segment is a known wall for the next corner). Off by
  // default: it finds every corner of a room (rectangle 4 of 4, L-room 6 of 6) and lowers
  // the ATE there (medians over seeds 1–12: 1.20 → 0.93 cm, 1.92 → 1.34 cm), but the pose
  // becomes overconfident (median ANEES 1.7 → 7.2 and 1.9 → 10.4, 3 expected), and at the
  // furniture room's 135° corners right-angle corners step along the slanted wall.
  bool chain_corners{false};
  double chain_min_length_m{0.30};  // a chained corner at least this far from the corner it
                                    // chains from (shorter walls: a staircase on a slant)
  double corner_inside_m{0.10};      // corner point may lie this far inside W's extent end
  double corner_ahead_m{0.80};       // ... and up to this far beyond it, at the end of W the
                                     // robot heads to (a corner behind it was passed, not found)

  // Delayed-init tracks of unexplained beams.
  double track_line_gate_chi2{6.63};  // a hit joins a fitted track when its squared distance
                                      // from the line, over the line's offset variance there
                                      // plus the hit's normal noise, is under χ²₁(0.99)
  double track_point_gate_m{0.20};   // ... or an unfitted track within this of its last hit
  double track_min_spread_m{0.25};  // a track's points must span this along its line before
                                    // it becomes a wall (raises the delayed-init 0.08 m; an
                                    // unlabelled sweep round a convex tip spans ~0.1–0.2 m
                                    // and fits a diagonal wall no beam sees). Measured over
                                    // furniture_room seeds 1–12: median ATE 6.2 → 5.0 cm.
  double track_residual_p{0.99};     // TLS residual χ² test before a track becomes a wall
  int max_tracks{4};  // live tracks per branch; a new one retires the stalest (its pose
                      // clones make every update of the branch dearer)
  double duplicate_angle_rad{DegToRad(10.0)};  // a track's wall matching a mapped line
  double duplicate_angle_sigmas{3.0};          // (or within this many of its direction σ)
  double duplicate_offset_m{0.08};             // this closely is not a new wall
  // Loop closure by line fusion (line_fusion.h: two map lines that are one wall made one by a
  // constraint). Measured in FuseCoincidentLines' comment.
  bool fuse_lines{true};
  // FEJ: the fusion constraint's Jacobian projected so that it sees none of the map's
  // unobservable motions (line_fusion.h).
  bool fuse_observability_constrained{true};
  // The constraint's tolerance (σ of Δ's offset and angle); 0 makes it perfect (kept
  // regular at 1e-5). The default since 2026-12-25, 5 mm and 0.25°: with the default
  // estimator models it is more accurate and more consistent in the apartments ("oc": pose
  // ANEES median 5.32 → 4.17, line precision 0.80 → 0.86), at a small cost in the rectangle
  // under the vacuum (docs/estimator_extensions.md, "Line fusion under FEJ").
  double fuse_sigma_m{0.005};
  double fuse_sigma_rad{DegToRad(0.25)};
};

}  // namespace irslam::slam::scenario
