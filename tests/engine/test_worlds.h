// Small worlds built in code for the engine tests (no JSON involved).
#pragma once

#include <cstdint>

#include "core/angle.h"
#include "engine/simulation.h"
#include "worlds/world.h"

namespace irslam::engine::testing {

// A closed room with free space (0, 0)–(width, height), 0.1 m walls outside it, a uniform
// floor of friction `mu`, and the start at the centre facing +x.
inline worlds::World BoxRoom(double width_m, double height_m, double mu = 1.0) {
  worlds::World w;
  w.name = "box-room";
  worlds::WallDef wall;
  wall.points = {{-0.05, -0.05}, {width_m + 0.05, -0.05}, {width_m + 0.05, height_m + 0.05},
                 {-0.05, height_m + 0.05}};
  wall.closed = true;
  wall.thickness_m = 0.1;
  w.walls.push_back(wall);
  w.floor.friction = mu;
  w.start = {0.5 * width_m, 0.5 * height_m, 0.0};
  w.robot.sensors = worlds::DefaultSensors(w.robot.radius_m);
  return w;
}

inline SimulationDef WithSeed(std::uint64_t seed) {
  SimulationDef def;
  def.seed = seed;
  return def;
}

inline SimulationDef StartingAt(const Pose2& start) {
  SimulationDef def;
  def.start = start;
  return def;
}

}  // namespace irslam::engine::testing
