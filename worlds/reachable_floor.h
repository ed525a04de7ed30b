// Where a round robot's centre can go from its start pose: what coverage is measured against.
//
// Free space = everything that is not solid (thick walls, polygon obstacles and circles,
// ComputeSolid). The robot's centre can be wherever the body fits: the free space eroded by
// the body radius R (a Minkowski difference with a disc, Boost.Geometry buffer with round
// joins of 72 segments per circle: under 0.2 mm off the true arcs); of that, only the
// connected piece nearest the start is reachable. The floor the body can sweep is that
// piece dilated by R again (a morphological opening of the free space: room corners the
// round body cannot reach and gaps narrower than the body are left out) — every point within
// R of the centre region. apps/coverage.h rasterises it exactly that way (the region's
// cells plus every cell within R of its outline), because Boost's positive buffer of such a
// region is not robust on apartments with many collinear edges.
#pragma once

#include <vector>

#include "core/vec2.h"
#include "worlds/true_map.h"
#include "worlds/world.h"

namespace irslam::worlds {

// One connected piece of floor: an outer ring and its holes (no closing duplicate point).
struct FloorPolygon {
  Ring outer;
  std::vector<Ring> holes;
};

struct ReachableFloor {
  std::vector<FloorPolygon> centre;  // where the robot's centre can go (the eroded piece)
  double centre_area_m2{0.0};
  double free_area_m2{0.0};          // the whole free piece holding the start
};

// Throws WorldError when the start is not in free space.
ReachableFloor ComputeReachableFloor(const World& world);

}  // namespace irslam::worlds
