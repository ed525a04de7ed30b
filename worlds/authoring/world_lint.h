// Geometry warnings for a valid world: the places where a robot or its sensors will struggle.
//
// A world that passes validation can still be a poor test: a doorway narrower than the
// robot, a room it cannot reach, a wall stub too short for an IR spot to resolve. LintWorld
// finds these, each with a location, so `irslam validate` can report them.
#pragma once

#include <string>
#include <vector>

#include "core/vec2.h"
#include "worlds/true_map.h"
#include "worlds/world.h"

namespace irslam::worlds {

enum class LintKind {
  kNarrowGap,          // free gap between two solid boundaries narrower than the robot
  kUnreachableRegion,  // free space the robot's body cannot reach from the start
  kShortWall,          // a true-map wall shorter than the sensors resolve
  kClutterGap,         // clutter (a circle) closer to a wall or other clutter than the robot's diameter
  kClutterTrap,        // clutter a robot passes only tightly: within diameter + trap margin of a wall
};

struct LintWarning {
  LintKind kind{LintKind::kNarrowGap};
  Vec2 location;       // m: middle of the gap, a point of the region, middle of the wall
  double value{0.0};   // gap width (m), region area (m²) or wall length (m); clutter: the gap (m)
  std::string message;  // "narrow gap: 0.300 m wide at (1.200, 3.400), the robot needs 0.340 m"
};

struct LintOptions {
  // 0.05 m ≈ the IR spot at its 0.8 m maximum range (4° aperture: 2·0.8·tan 2° = 0.056 m):
  // a shorter wall is smeared into its neighbours by every reading that sees it.
  double min_wall_length_m{0.05};
  // Free regions whose area available to the robot's centre is below this are ignored
  // (numerical slivers of the erosion).
  double min_region_area_m2{1e-4};
  // Clutter traps (issue 11: "legs closer to a wall than the body's diameter plus margin"): a
  // circle (a table or chair leg) whose free gap to a wall is at least the robot's diameter
  // (it can drive in) but less than the diameter plus this margin. 0.3 m: the wall follower
  // at its default 0.25 m set distance runs its body's outer edge 0.59 m from the wall, so a
  // leg whose surface stands up to 0.64 m out (the table 0.6 m from the wall: gap
  // 0.575 m) is met by every pass along that wall and pens the robot between leg and wall.
  // The table at 1.0 m is clean.
  double trap_margin_m{0.3};
};

// Warnings in a deterministic order (kind, then location). `map` is ComputeTrueMap(world).
// Gaps and reachability use the robot radius of world.robot; circles count as solid.
std::vector<LintWarning> LintWorld(const World& world, const TrueMap& map,
                                   const LintOptions& options = {});

// "narrow gap", "unreachable region", "short wall", "clutter gap", "clutter trap".
std::string LintKindName(LintKind kind);

}  // namespace irslam::worlds
