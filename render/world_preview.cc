#include "render/world_preview.h"

#include <algorithm>
#include <limits>

#include "worlds/true_map.h"

namespace irslam::render {

Scene MakeWorldPreview(const worlds::World& world) {
  Scene scene;
  Vec2 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Vec2 hi = -lo;
  auto grow = [&](Vec2 p) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  };
  for (const worlds::SolidPolygon& s : worlds::ComputeSolid(world)) {
    Polygon p;
    p.outer = s.outer;
    p.holes = s.holes;
    for (Vec2 q : p.outer) grow(q);
    scene.solids.push_back(std::move(p));
  }
  scene.default_friction = world.floor.friction;
  for (const worlds::FloorPatch& f : world.floor.patches) {
    scene.patches.push_back({f.polygon, f.friction, f.name});
    for (Vec2 q : f.polygon) grow(q);
  }
  const worlds::TrueMap map = worlds::ComputeTrueMap(world);
  for (const worlds::TrueWall& w : map.walls) scene.true_walls.push_back({w.a, w.b});
  for (const worlds::TrueCorner& c : map.corners) {
    scene.true_corners.push_back({c.p, c.phi_c_rad, c.concave, c.right_angle});
  }
  scene.start_pose = world.start;
  scene.robot_radius_m = world.robot.radius_m;
  grow(world.start.translation());
  scene.grid = true;
  scene.legend = true;
  scene.scale_bar = true;
  scene.overlay.title = world.name;
  scene.overlay.lines.push_back(std::to_string(map.walls.size()) + " walls, " +
                                std::to_string(map.corners.size()) + " corners");
  if (!(hi.x > lo.x && hi.y > lo.y)) return scene;  // bounds from the geometry
  scene.bounds_min = lo;
  scene.bounds_max = hi;
  return scene;
}

}  // namespace irslam::render
