#pragma once

// Boost.Geometry types for the worlds module's polygon work (reachable floor, lint), and the
// conversions from and to its own rings. Internal to worlds/: nothing outside includes it.

#include <boost/geometry.hpp>
#include <boost/geometry/geometries/multi_polygon.hpp>
#include <boost/geometry/geometries/point_xy.hpp>
#include <boost/geometry/geometries/polygon.hpp>

#include "worlds/true_map.h"

namespace irslam::worlds {

namespace bg = boost::geometry;
using BgPoint = bg::model::d2::point_xy<double>;
using BgPolygon = bg::model::polygon<BgPoint>;  // clockwise outer ring, closed
using BgMulti = bg::model::multi_polygon<BgPolygon>;
using BgRing = BgPolygon::ring_type;

inline BgPoint ToBg(Vec2 v) { return {v.x, v.y}; }
inline Vec2 FromBg(const BgPoint& p) { return {p.x(), p.y()}; }

// An open ring as Boost.Geometry's closed one (the first point repeated at the end).
inline BgRing ToRing(const Ring& ring) {
  BgRing out;
  for (Vec2 p : ring) out.push_back(ToBg(p));
  if (!ring.empty()) out.push_back(ToBg(ring.front()));
  return out;
}

// Boost.Geometry's closed ring as an open one.
inline Ring FromRing(const BgRing& ring) {
  Ring out;
  for (const BgPoint& p : ring) out.push_back(FromBg(p));
  if (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

}  // namespace irslam::worlds
