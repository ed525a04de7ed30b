// Map lines that are one wall (SPEC §5.5 loop closure on lines): whether a piece of line is
// already in the map, and the fusion of two map lines that lie on one line.
#pragma once

#include <Eigen/Core>

#include "slam/ekf_slam.h"
#include "slam/gauge_projection.h"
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
// covariance J P Jᵀ + R — are made one by the constraint Δ = 0, an EKF update with R ≈ 0
// or a tolerance (fuse_sigma_m, fuse_sigma_rad; 5 mm and 0.25° by default). So a wall mapped
// twice (the robot came back with drift before the first copy's extent reached it) becomes
// consistent, and collinear pieces (the room wall on both sides of a cabinet) share their
// line. Wherever the pieces lie: measured over seeds 1–12, fusing only pieces within the
// 0.5 m association margin of each other was worse in the furniture room (median ATE 6.7 cm)
// than not fusing (5.1 cm) or fusing all (4.1 cm). At most one pair per call (the lines
// move); returns the number fused (0 or 1).
//
// With FEJ (fuse_observability_constrained, the default) the constraint's Jacobian sees none
// of the map's unobservable motions (ObservabilityConstrained at the blocks' first
// estimates; with "oc" at the directions the filter carries, EkfSlam::unobservable_directions). Δ linearised where the lines differ sees the global translation through
// n(φ_X) − n(φ_Y), and with R ≈ 0 that is near-infinite information along a direction
// nothing observes: one wall fused from two corners' segments turned the robot and the map
// 4.5° in 7 s (r2v_0794535b_l, seed 3, --model-spot --estimate-wheels --model-quantisation
// --contact-slip-correlation 0.96: ATE 51.7 → 5.4 cm with the constrained Jacobian).
// Measured on 2026-12-25 (FEJ, scenario association, the vacuum; README "SLAM in real
// apartments"), the 15 apartments × seeds 1–5, medians of ATE / pose ANEES, default
// options | those four flags (C+q+ρ):
//   perfect, unconstrained (before)      22.7 cm / 96   | 12.0 cm / 64
//   perfect, constrained (the default)   20.6 / 52      |  9.8 / 36
//   5 mm and 0.25°, unconstrained        19.6 / 19.0    |  9.6 / 8.2
//   5 mm and 0.25°, constrained          17.7 / 15.4    |  8.8 / 7.0
//   no fusion (fuse_lines false)         17.6 / 14.7    |  9.4 / 6.2
// (tolerances of 2 mm–3 cm and 0.1°–1.5° gave 8.7–9.0 cm / 5.8–7.7 with C+q+ρ; 2 mm–1 cm
// gave 17.7–19.4 cm / 15.4–16.0 with the default options). Where the perfect constraint is
// right, the furniture room under the wall follower (seeds 1–12, median ATE, seeds meeting
// every issue-5 bound): before 3.5 cm, 10; the default 2.9 cm, 9; 5 mm and 0.25° 4.0 cm, 9
// (seed 1, which the loop test checks: 5.2 cm, above its 5 cm bound; the default 1.4 cm);
// no fusion 4.6 cm, 7. So the tolerance was not the default then. With the default models
// of 2026-12-25 and "oc" it is (docs/estimator_extensions.md, "Line fusion under FEJ": the
// apartments' pose ANEES median 5.32 → 4.17, ATE 6.94 → 6.23 cm).
int FuseCoincidentLines(ScenarioBranch& branch, const ScenarioOptions& options);

// How a feature block's entries move under the map's unobservable motions — a global
// translation t and a rotation δψ about the origin — at `params` (wall_model.h, SPEC §5.4):
// the rows of the nullspace N for the block's entries, columns (t_x, t_y, δψ).
//   wall (d, φ) about anchor a:  δd = n(φ)·t + (u(φ)·a) δψ,  δφ = δψ
//   corner or pose clone (x, y, φ): δx = t_x − y δψ,  δy = t_y + x δψ,  δφ = δψ
//   axis α:                      δα = δψ
// (rows beyond the block's dim are zero).
Eigen::Matrix3d FeatureGaugeRows(const StateBlock& block, const Eigen::Vector3d& params);

// The observability-constrained Jacobian of a constraint: slam/gauge_projection.h
// (ObservabilityConstrained, OrthonormalGaugeBasis, ProjectOutGauge).

}  // namespace irslam::slam::scenario
