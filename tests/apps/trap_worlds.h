// Constructed worlds that trap a naive wall follower (issue 11): table legs near a wall, a
// small washroom behind a door, narrow pockets beside cabinets. Each is a 5 m × 4 m room
// (free space (0, 0)–(5, 4), walls 0.1 m thick outside it), start (1.0, 0.5) heading 0° with
// the bottom wall on the right, as the worlds/README.md tutorial writes rooms.
#pragma once

#include <cstdio>
#include <string>

#include "worlds/world.h"
#include "worlds/world_loader.h"

namespace irslam::app::testing {

inline constexpr const char* kRoomWalls =
    R"({ "points": [[-0.05, -0.05], [5.05, -0.05], [5.05, 4.05], [-0.05, 4.05]], "closed": true })";

// A 1.2 m × 0.8 m table on four 5 cm legs (r = 2.5 cm) whose near legs stand `distance_m`
// (centre) from the top wall, x ∈ {2.0, 3.2}.
inline worlds::World TableLegsRoom(double distance_m) {
  const double y1 = 4.0 - distance_m, y0 = y1 - 0.8;
  char obstacles[512];
  std::snprintf(obstacles, sizeof obstacles,
                R"({ "circle": { "center": [2.0, %.3f], "radius": 0.025 } },
    { "circle": { "center": [3.2, %.3f], "radius": 0.025 } },
    { "circle": { "center": [2.0, %.3f], "radius": 0.025 } },
    { "circle": { "center": [3.2, %.3f], "radius": 0.025 } })",
                y1, y1, y0, y0);
  char name[64];
  std::snprintf(name, sizeof name, "table-legs-%.0fcm", 100.0 * distance_m);
  const std::string json = std::string(R"({ "name": ")") + name + R"(", "walls": [ )" + kRoomWalls +
                           R"( ], "obstacles": [ )" + obstacles +
                           R"( ], "start": { "x": 1.0, "y": 0.5, "heading_deg": 0 } })";
  return worlds::ParseWorld(json, std::string(name) + ".json");
}

// The washroom: x ∈ [3.8, 5.0], y ∈ [2.5, 4.0] (1.2 m × 1.5 m of floor), behind partitions
// 0.1 m thick with a 0.8 m door, x ∈ [4.0, 4.8], in its bottom wall.
inline constexpr double kWashroomX0 = 3.8, kWashroomY0 = 2.5;
inline worlds::World WashroomRoom() {
  const std::string json = std::string(R"({ "name": "washroom", "walls": [ )") + kRoomWalls + R"(,
    { "points": [[3.75, 4.05], [3.75, 2.45], [4.0, 2.45]] },
    { "points": [[4.8, 2.45], [5.05, 2.45]] } ],
    "start": { "x": 1.0, "y": 0.5, "heading_deg": 0 } })";
  return worlds::ParseWorld(json, "washroom.json");
}

// Narrow pockets: a 0.6 m × 0.9 m cabinet against the left wall leaving a 0.6 m pocket above
// it (the furniture room's), and two 0.6 m × 0.5 m cabinets against the bottom wall with a
// 0.6 m pocket between them.
inline worlds::World PocketRoom() {
  const std::string json = std::string(R"({ "name": "pockets", "walls": [ )") + kRoomWalls + R"( ],
    "obstacles": [
      { "polygon": [[-0.02, 2.5], [0.6, 2.5], [0.6, 3.4], [-0.02, 3.4]] },
      { "polygon": [[2.0, -0.02], [2.6, -0.02], [2.6, 0.5], [2.0, 0.5]] },
      { "polygon": [[3.2, -0.02], [3.8, -0.02], [3.8, 0.5], [3.2, 0.5]] } ],
    "start": { "x": 1.0, "y": 0.5, "heading_deg": 0 } })";
  return worlds::ParseWorld(json, "pockets.json");
}

}  // namespace irslam::app::testing
