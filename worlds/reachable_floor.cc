#include "worlds/reachable_floor.h"

#include <algorithm>
#include <limits>

#include "worlds/boost_geometry.h"
#include "worlds/world_error.h"

namespace irslam::worlds {
namespace {

constexpr int kArcSegments = 72;

std::vector<FloorPolygon> FromMulti(const BgMulti& multi) {
  std::vector<FloorPolygon> out;
  for (const BgPolygon& p : multi) {
    FloorPolygon f;
    f.outer = FromRing(p.outer());
    for (const BgRing& hole : p.inners()) f.holes.push_back(FromRing(hole));
    out.push_back(std::move(f));
  }
  return out;
}

BgMulti Buffer(const BgMulti& shape, double distance_m) {
  namespace bs = bg::strategy::buffer;
  const bs::distance_symmetric<double> distance(distance_m);
  const bs::side_straight side;
  const bs::join_round join(kArcSegments);
  const bs::end_flat end;
  const bs::point_circle circle(kArcSegments);
  BgMulti out;
  bg::buffer(shape, out, distance, side, join, end, circle);
  return out;
}

// The piece of `multi` nearest `p` (the one holding it when one does).
BgMulti PieceNearest(const BgMulti& multi, const BgPoint& p) {
  int best = -1;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < multi.size(); ++i) {
    const double d = bg::distance(p, multi[i]);
    if (d < nearest) {
      nearest = d;
      best = static_cast<int>(i);
    }
  }
  return best < 0 ? BgMulti{} : BgMulti{multi[static_cast<std::size_t>(best)]};
}

}  // namespace

ReachableFloor ComputeReachableFloor(const World& world) {
  const double r = world.robot.radius_m;
  BgMulti solid;
  for (const SolidPolygon& piece : ComputeSolid(world)) {
    BgPolygon p;
    p.outer() = ToRing(piece.outer);
    for (const Ring& hole : piece.holes) p.inners().push_back(ToRing(hole));
    bg::correct(p);
    solid.push_back(std::move(p));
  }
  bg::model::box<BgPoint> box;
  bg::envelope(solid, box);
  const double margin = 1.0 + 2.0 * r;
  BgPolygon frame;
  const BgPoint lo(bg::get<0>(box.min_corner()) - margin, bg::get<1>(box.min_corner()) - margin);
  const BgPoint hi(bg::get<0>(box.max_corner()) + margin, bg::get<1>(box.max_corner()) + margin);
  bg::convert(bg::model::box<BgPoint>(lo, hi), frame);
  BgMulti free;
  bg::difference(frame, solid, free);
  const BgPoint start(world.start.x, world.start.y);
  BgMulti piece;
  for (const BgPolygon& p : free) {
    if (bg::within(start, p)) piece = BgMulti{p};
  }
  if (piece.empty()) {
    throw WorldError(world.source_path + ": /start: expected a start in free space");
  }
  ReachableFloor floor;
  floor.free_area_m2 = bg::area(piece);
  const BgMulti centre = PieceNearest(Buffer(piece, -r), start);
  floor.centre = FromMulti(centre);
  floor.centre_area_m2 = bg::area(centre);
  return floor;
}

}  // namespace irslam::worlds

