// Scores an association's final beam decisions against the simulator's ground-truth hit labels
// (SPEC §6, issue 10) by *identity*. Evaluation only: the metrics of a run and the
// association_audit diagnostic call it after the run; no estimator does. Plain data in
// (decisions, labels, TrueMapRef), plain numbers out.
//
// Identity. The true walls fall into line classes: walls on one line (same direction within
// 2°, same offset within 3 cm) are one class, so that a map line spanning a doorway's two
// collinear wall pieces stands for one thing. Every map line — a stand-alone wall, or segment
// A / B of a corner — stands for the class most of its beams hit: the beams committed to it
// (known-wall and corner-segment decisions) plus, for a wall, the beams that initialised it
// (its kNewWall decisions). Ties go to the lowest class (the lowest true wall index). A beam
// on a true wall committed to a line of another identity is wrong; which one it hit is
// classified as adjacent (its class and the line's meet at a true vertex), parallel (within
// 10°) or other.
//
// Unlike a comparison with the final map's geometry, this counts what the association did: a
// map that has turned or moved since leaves every identity unchanged. The geometric count is
// kept beside it, clearly named (feature_off_final_map): beams whose feature's line in the
// final map is not their true wall's line within the map gates (15°, 20 cm) — the association
// errors *plus* every beam of a line the map has since carried away (or fused into another).
#pragma once

#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "slam/beam_decision.h"
#include "slam/map_evaluation.h"
#include "slam/map_feature.h"

namespace irslam::slam {

// Ground-truth label of a beam: the true wall index it hit, or one of these.
inline constexpr int kLabelClutter = -1;  // a valid reading off every true wall (furniture, legs)
inline constexpr int kLabelInvalid = -2;  // not a valid reading

// One map line a beam can be committed to: a wall (segment 0) or a corner's segment A (0) / B (1).
struct MapLineKey {
  int feature_id{-1};
  int segment{0};
  auto operator<=>(const MapLineKey&) const = default;
};

bool IsKnownDecision(BeamDecision::Kind kind);  // kKnownWall, kCornerA, kCornerB
MapLineKey LineKeyOf(const BeamDecision& d);

// Per scan, per sensor labels (true wall index, kLabelClutter or kLabelInvalid); a decision
// whose scan or sensor has no label is kLabelInvalid.
using ScanLabels = std::vector<std::vector<int>>;
int LabelOf(const BeamDecision& d, const ScanLabels& labels);

// Line classes of the true walls: class_of[i] is the lowest index of the walls collinear with
// wall i (same direction a → b within 2°, |Δr| ≤ 3 cm), directly or through others.
std::vector<int> TrueLineClasses(const TrueMapRef& truth);

// Whether line classes a and b meet at a true vertex (any, or right-angle vertices only).
bool ClassesAdjacent(const TrueMapRef& truth, const std::vector<int>& class_of, int a, int b,
                     bool right_angle_only = false);

struct AssociationIdentity {
  std::vector<int> class_of;                    // per true wall (TrueLineClasses)
  std::map<MapLineKey, int> identity;           // map line → its class; absent: no labelled beam
  std::map<int, std::map<int, int>> init_votes; // wall id → class → its kNewWall beams on walls
  // The class a line stands for, or −1.
  int IdentityOf(const MapLineKey& key) const;
  // Whether a committed beam with this label is right (on a true wall of the line's class).
  bool Right(const MapLineKey& key, int label) const;
};

AssociationIdentity ComputeAssociationIdentity(const std::vector<BeamDecision>& decisions,
                                               const ScanLabels& labels, const TrueMapRef& truth);

struct AssociationScore {
  int beams{0};                   // valid beams with a decision
  int feature_correct{0};         // on a true wall, committed to a line of that wall's identity
  int feature_wrong{0};           // on a true wall, committed to a line of another identity …
  int feature_wrong_adjacent{0};  // … of a class meeting the beam's at a true vertex
  int feature_wrong_parallel{0};  // … parallel to the beam's wall (within 10°), not adjacent
  int feature_wrong_other{0};     // … neither
  int clutter_as_feature{0};      // on clutter, committed to a line
  int wall_as_clutter{0};         // on a true wall, explained as clutter
  int clutter_as_clutter{0};
  int new_feature{0};             // used to initialise a feature (wall points, new corners)
  int new_feature_on_clutter{0};  // … of which the beam was on clutter
  int dropped{0};                 // ambiguous too long
  int lines{0};                   // map lines with committed beams
  int lines_impure{0};            // … more than 20 % of whose committed beams are wrong
  int wall_inits{0};              // walls whose initialising beams include a true-wall hit
  int wall_inits_mixed{0};        // … whose initialising beams hit more than one line class
  // Geometric, not an association error: committed beams on a true wall whose feature's line in
  // `final_map` is not that wall's line within the map matching gates, or is absent from it.
  // −1 when no final map was given.
  int feature_off_final_map{-1};
};

// Scores the decisions. With a final map, also feature_off_final_map (gates as MapMatchOptions).
AssociationScore ScoreAssociation(const std::vector<BeamDecision>& decisions,
                                  const ScanLabels& labels, const TrueMapRef& truth,
                                  const std::vector<MapFeature>* final_map = nullptr,
                                  const MapMatchOptions& gates = {});

}  // namespace irslam::slam
