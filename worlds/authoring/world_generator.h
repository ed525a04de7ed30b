// Generates random rectilinear apartments for stress tests and Monte Carlo runs.
//
// A rectangle of about `rooms` × U(10, 18) m² is split recursively (always the largest
// splittable room, across its longer side) until it holds `rooms` rooms, each side ≥ 1.6 m.
// Adjacent rooms sharing a wall long enough for a door are joined by doorways (0.8–0.95 m)
// along a random spanning tree, so every room is reachable and there are no loops. Furniture
// (boxes, free-standing or flush against a wall, and tables standing on four thin legs) keeps
// ≥ 0.5 m of free space to walls, doors, other furniture and the start, so the world is
// valid and lint-clean by construction. The start is in the largest room beside a wall, at a
// wall follower's distance, facing along it with the wall on the right. All draws come from
// RandomStream(seed, "apartment generator"): the same (rooms, seed) gives the same world
// everywhere.
#pragma once

#include <cstdint>

#include "worlds/world.h"

namespace irslam::worlds {

struct ApartmentOptions {
  double room_area_min_m2{10.0};   // each room's share of the outline, drawn uniformly
  double room_area_max_m2{18.0};
  double min_room_side_m{1.6};     // no room narrower than this (centre lines)
  double door_width_min_m{0.80};   // doorway opening (> 0.7 m, twice the robot's 0.34 m)
  double door_width_max_m{0.95};
  double door_jamb_m{0.30};        // wall left between a doorway and a corner (centre lines)
  double wall_thickness_m{0.10};
  int max_furniture_per_room{2};   // 0 … this many items per room, drawn uniformly
  double clearance_m{0.5};         // free space around every piece of furniture
  double leg_radius_m{0.025};      // table legs: clutter the map does not model
};

// Throws WorldError when rooms is outside [1, 64] or the options are inconsistent.
World GenerateApartment(int rooms, std::uint64_t seed, const ApartmentOptions& options = {});

}  // namespace irslam::worlds
