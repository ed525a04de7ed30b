#include "worlds/authoring/world_generator.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/angle.h"
#include "core/random.h"
#include "worlds/authoring/world_lint.h"
#include "worlds/world_error.h"

namespace irslam::worlds {
namespace {

// Grids the generator snaps to, so the JSON reads well: room walls on 5 cm, the rest on 1 cm.
constexpr double kWallGrid_m = 0.05;
constexpr double kGrid_m = 0.01;

double Snap(double v, double grid) {
  const double r = std::round(v / grid) * grid;
  return std::round(r * 1000.0) / 1000.0 + 0.0;  // exact decimals, no "-0"
}

struct Rect {
  double x0, y0, x1, y1;  // m
  double w() const { return x1 - x0; }
  double h() const { return y1 - y0; }
  double area() const { return w() * h(); }
};

// Distance between two axis-aligned rectangles (0 when they overlap or touch).
double RectDistance(const Rect& a, const Rect& b) {
  const double dx = std::max({0.0, b.x0 - a.x1, a.x0 - b.x1});
  const double dy = std::max({0.0, b.y0 - a.y1, a.y0 - b.y1});
  return std::hypot(dx, dy);
}

double RectPointDistance(const Rect& a, Vec2 p) {
  const double dx = std::max({0.0, a.x0 - p.x, p.x - a.x1});
  const double dy = std::max({0.0, a.y0 - p.y, p.y - a.y1});
  return std::hypot(dx, dy);
}

// A straight interior wall on a split line, with the doorways cut into it.
struct SplitWall {
  bool vertical{false};  // x = at, from lo to hi in y; else y = at, lo…hi in x
  double at{0.0}, lo{0.0}, hi{0.0};
  std::vector<std::pair<double, double>> doors;  // opening intervals along the wall
};

struct Door {
  Vec2 a, b;  // opening on the wall centre line
};

// Draws an integer in [lo, hi] uniformly.
int UniformInt(RandomStream& rng, int lo, int hi) {
  const int n = hi - lo + 1;
  return lo + std::min(n - 1, static_cast<int>(rng.Uniform() * n));
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int i) { return parent[i] == i ? i : parent[i] = Find(parent[i]); }
  bool Join(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a == b) return false;
    parent[b] = a;
    return true;
  }
};

}  // namespace

World GenerateApartment(int rooms, std::uint64_t seed, const ApartmentOptions& o) {
  if (rooms < 1 || rooms > 64) {
    throw WorldError("GenerateApartment: rooms: expected 1 … 64, got " + std::to_string(rooms));
  }
  if (!(o.door_width_min_m > 0.7 - 1e-12 && o.door_width_max_m >= o.door_width_min_m &&
        o.min_room_side_m >= o.door_width_max_m + 2.0 * o.door_jamb_m &&
        o.room_area_min_m2 > 0.0 && o.room_area_max_m2 >= o.room_area_min_m2 &&
        o.wall_thickness_m > 0.0 && o.clearance_m >= 0.0 && o.max_furniture_per_room >= 0)) {
    throw WorldError("GenerateApartment: options: expected door widths ≥ 0.7 m, rooms at "
                     "least a door plus two jambs wide, positive areas and thickness");
  }
  RandomStream rng(seed, "apartment generator");
  const double half_t = 0.5 * o.wall_thickness_m;

  // --- Outline and recursive splitting. ----------------------------------------------------
  double total_area = 0.0;
  for (int i = 0; i < rooms; ++i) total_area += rng.Uniform(o.room_area_min_m2, o.room_area_max_m2);
  const double aspect = rng.Uniform(1.0, 1.6);
  std::vector<Rect> rects;
  std::vector<SplitWall> splits;
  for (int attempt = 0;; ++attempt) {
    const double width = std::max(o.min_room_side_m, Snap(std::sqrt(total_area * aspect), kWallGrid_m));
    const double height = std::max(o.min_room_side_m, Snap(total_area / width, kWallGrid_m));
    rects = {{0.0, 0.0, width, height}};
    splits.clear();
    while (static_cast<int>(rects.size()) < rooms) {
      // The largest room that can be split into two ≥ min_room_side parts.
      int pick = -1;
      bool across_x = false;
      for (std::size_t i = 0; i < rects.size(); ++i) {
        const Rect& r = rects[i];
        const bool can_x = r.w() >= 2.0 * o.min_room_side_m;
        const bool can_y = r.h() >= 2.0 * o.min_room_side_m;
        if (!can_x && !can_y) continue;
        if (pick < 0 || r.area() > rects[pick].area()) {
          pick = static_cast<int>(i);
          across_x = can_x && (!can_y || r.w() >= r.h());
        }
      }
      if (pick < 0) break;
      const Rect r = rects[pick];
      const double lo = across_x ? r.x0 : r.y0, hi = across_x ? r.x1 : r.y1;
      const int k_lo = static_cast<int>(std::ceil((lo + o.min_room_side_m) / kWallGrid_m - 1e-9));
      const int k_hi = static_cast<int>(std::floor((hi - o.min_room_side_m) / kWallGrid_m + 1e-9));
      if (k_hi < k_lo) break;  // cannot happen: the side is ≥ 2 · min_room_side
      // Middle-heavy split position: mean of two uniform grid draws.
      const int k = (UniformInt(rng, k_lo, k_hi) + UniformInt(rng, k_lo, k_hi) + 1) / 2;
      const double at = Snap(k * kWallGrid_m, kWallGrid_m);
      Rect a = r, b = r;
      SplitWall wall;
      wall.vertical = across_x;
      wall.at = at;
      if (across_x) {
        a.x1 = at;
        b.x0 = at;
        wall.lo = r.y0;
        wall.hi = r.y1;
      } else {
        a.y1 = at;
        b.y0 = at;
        wall.lo = r.x0;
        wall.hi = r.x1;
      }
      rects[pick] = a;
      rects.push_back(b);
      splits.push_back(wall);
    }
    if (static_cast<int>(rects.size()) == rooms) break;
    if (attempt > 20) throw std::logic_error("GenerateApartment: could not split the outline");
    total_area *= 1.2;  // too small to split that often: grow and retry (deterministic)
  }

  // --- Doorways along a random spanning tree of the adjacency graph. ----------------------
  struct Adjacency {
    int i, j;
    bool vertical;    // shared wall x = at
    double at, lo, hi;  // overlap along the wall
  };
  std::vector<Adjacency> candidates;
  const double min_overlap = o.door_width_max_m + 2.0 * o.door_jamb_m;
  for (int i = 0; i < rooms; ++i) {
    for (int j = i + 1; j < rooms; ++j) {
      const Rect& a = rects[i];
      const Rect& b = rects[j];
      auto consider = [&](bool vertical, double at, double lo, double hi) {
        if (hi - lo >= min_overlap - 1e-9) candidates.push_back({i, j, vertical, at, lo, hi});
      };
      if (std::abs(a.x1 - b.x0) < 1e-9 || std::abs(b.x1 - a.x0) < 1e-9) {
        consider(true, std::abs(a.x1 - b.x0) < 1e-9 ? a.x1 : a.x0, std::max(a.y0, b.y0),
                 std::min(a.y1, b.y1));
      }
      if (std::abs(a.y1 - b.y0) < 1e-9 || std::abs(b.y1 - a.y0) < 1e-9) {
        consider(false, std::abs(a.y1 - b.y0) < 1e-9 ? a.y1 : a.y0, std::max(a.x0, b.x0),
                 std::min(a.x1, b.x1));
      }
    }
  }
  // Fisher–Yates shuffle, then Kruskal.
  for (int k = static_cast<int>(candidates.size()) - 1; k > 0; --k) {
    std::swap(candidates[k], candidates[UniformInt(rng, 0, k)]);
  }
  UnionFind components(rooms);
  std::vector<Door> doors;
  int joined = 0;
  for (const Adjacency& adj : candidates) {
    if (!components.Join(adj.i, adj.j)) continue;
    ++joined;
    const double width = Snap(rng.Uniform(o.door_width_min_m, o.door_width_max_m), kGrid_m);
    const double c_lo = adj.lo + o.door_jamb_m + 0.5 * width;
    const double c_hi = adj.hi - o.door_jamb_m - 0.5 * width;
    const double centre = std::clamp(Snap(rng.Uniform(c_lo, c_hi), kGrid_m), c_lo, c_hi);
    const double d0 = centre - 0.5 * width, d1 = centre + 0.5 * width;
    // The split wall holding this shared boundary.
    bool placed = false;
    for (SplitWall& wall : splits) {
      if (wall.vertical == adj.vertical && std::abs(wall.at - adj.at) < 1e-9 &&
          wall.lo <= adj.lo + 1e-9 && wall.hi >= adj.hi - 1e-9) {
        wall.doors.push_back({d0, d1});
        placed = true;
        break;
      }
    }
    if (!placed) throw std::logic_error("GenerateApartment: shared wall not on a split line");
    doors.push_back(adj.vertical ? Door{{adj.at, d0}, {adj.at, d1}} : Door{{d0, adj.at}, {d1, adj.at}});
  }
  if (joined != rooms - 1) throw std::logic_error("GenerateApartment: rooms not connected");

  // --- Walls. -------------------------------------------------------------------------------
  World world;
  {
    std::ostringstream name;
    name << "apartment-" << rooms << "r-s" << seed;
    world.name = name.str();
    std::ostringstream d;
    d << "Generated rectilinear apartment: " << rooms << " rooms, seed " << seed;
    world.description = d.str();
  }
  double width = 0.0, height = 0.0;
  for (const Rect& r : rects) {
    width = std::max(width, r.x1);
    height = std::max(height, r.y1);
  }
  WallDef outer;
  outer.points = {{0.0, 0.0}, {width, 0.0}, {width, height}, {0.0, height}};
  outer.closed = true;
  outer.thickness_m = o.wall_thickness_m;
  world.walls.push_back(outer);
  for (SplitWall& wall : splits) {
    std::sort(wall.doors.begin(), wall.doors.end());
    double cursor = wall.lo;
    auto emit = [&](double from, double to) {
      if (to - from < 1e-9) return;
      WallDef def;
      def.thickness_m = o.wall_thickness_m;
      def.points = wall.vertical ? std::vector<Vec2>{{wall.at, from}, {wall.at, to}}
                                 : std::vector<Vec2>{{from, wall.at}, {to, wall.at}};
      world.walls.push_back(def);
    };
    for (const auto& [d0, d1] : wall.doors) {
      emit(cursor, d0);
      cursor = d1;
    }
    emit(cursor, wall.hi);
  }

  // --- Start: the middle of the largest room. -----------------------------------------------
  int start_room = 0;
  for (int i = 1; i < rooms; ++i) {
    if (rects[i].area() > rects[start_room].area()) start_room = i;
  }
  // Beside one of its walls, at the right-hand wall follower's distance (body radius + the
  // 0.25 m default follow distance from the wall face), in the middle of the wall, facing
  // along it with the wall on the right, on the first wall (bottom, right, top, left) with
  // no doorway within 0.5 m of that spot: the follower takes up the outer boundary at once
  // instead of wandering into (and circling) a piece of furniture.
  const Rect& sr = rects[start_room];
  const double robot_r = world.robot.radius_m;
  const double standoff = half_t + robot_r + 0.25;
  const Vec2 mid{0.5 * (sr.x0 + sr.x1), 0.5 * (sr.y0 + sr.y1)};
  const struct {
    Vec2 p;         // start position
    Vec2 foot;      // its foot on the wall centre line
    double heading;
  } beside[4] = {{{mid.x, sr.y0 + standoff}, {mid.x, sr.y0}, 0.0},
                 {{sr.x1 - standoff, mid.y}, {sr.x1, mid.y}, 0.5 * kPi},
                 {{mid.x, sr.y1 - standoff}, {mid.x, sr.y1}, kPi},
                 {{sr.x0 + standoff, mid.y}, {sr.x0, mid.y}, -0.5 * kPi}};
  int side = 0;
  for (int k = 0; k < 4; ++k) {
    bool door_near = false;
    for (const Door& door : doors) {
      const Rect opening{std::min(door.a.x, door.b.x), std::min(door.a.y, door.b.y),
                         std::max(door.a.x, door.b.x), std::max(door.a.y, door.b.y)};
      if (RectPointDistance(opening, beside[k].foot) < 0.5) door_near = true;
    }
    if (!door_near) {
      side = k;
      break;
    }
  }
  const Vec2 start{Snap(beside[side].p.x, kGrid_m), Snap(beside[side].p.y, kGrid_m)};
  world.start = {start.x, start.y, beside[side].heading};

  // --- Furniture. -------------------------------------------------------------------------
  const double c = o.clearance_m;
  for (int room = 0; room < rooms; ++room) {
    const Rect& r = rects[room];
    const Rect inner{r.x0 + half_t, r.y0 + half_t, r.x1 - half_t, r.y1 - half_t};
    const double wall_c_table = 2.0 * robot_r + LintOptions{}.trap_margin_m + o.leg_radius_m - 0.05 + 0.01;
    std::vector<Rect> placed;  // footprints in this room
    std::vector<bool> placed_table;
    const int items = UniformInt(rng, 0, o.max_furniture_per_room);
    for (int item = 0; item < items; ++item) {
      const bool table = rng.Uniform() < 0.4;
      const bool flush = !table && rng.Uniform() < 0.5;
      for (int attempt = 0; attempt < 20; ++attempt) {
        double w = Snap(table ? rng.Uniform(0.8, 1.4) : rng.Uniform(0.4, 1.0), kGrid_m);
        double d = Snap(table ? rng.Uniform(0.65, 0.9) : rng.Uniform(0.4, 0.6), kGrid_m);
        if (rng.Uniform() < 0.5) std::swap(w, d);
        Rect f{};
        // A table's legs (inset 5 cm) stand clear of lint's clutter trap: at least the body's
        // diameter plus LintOptions::trap_margin_m of free floor to every wall and door jamb.
        const double wall_c = table ? std::max(c, wall_c_table) : c;
        if (flush) {
          // Against one of the four walls, sunk 2 cm into it so the union joins them, and
          // ≥ clearance from the two walls across its ends.
          const int side = UniformInt(rng, 0, 3);
          const bool along_x = side < 2;  // bottom/top wall: the item runs along x
          const double len = along_x ? w : d, depth = along_x ? d : w;
          const double span_lo = (along_x ? inner.x0 : inner.y0) + c;
          const double span_hi = (along_x ? inner.x1 : inner.y1) - c - len;
          if (span_hi < span_lo) continue;
          const double s = Snap(rng.Uniform(span_lo, span_hi), kGrid_m);
          if (s < span_lo - 1e-9 || s > span_hi + 1e-9) continue;
          const double sink = std::min(0.02, half_t);
          switch (side) {
            case 0: f = {s, inner.y0 - sink, s + len, inner.y0 + depth}; break;
            case 1: f = {s, inner.y1 - depth, s + len, inner.y1 + sink}; break;
            case 2: f = {inner.x0 - sink, s, inner.x0 + depth, s + len}; break;
            default: f = {inner.x1 - depth, s, inner.x1 + sink, s + len}; break;
          }
          // The room must stay passable across the item: ≥ clearance to the opposite wall.
          if ((along_x ? inner.h() : inner.w()) - depth < c + 2.0 * robot_r) continue;
        } else {
          const double x_lo = inner.x0 + wall_c, x_hi = inner.x1 - wall_c - w;
          const double y_lo = inner.y0 + wall_c, y_hi = inner.y1 - wall_c - d;
          if (x_hi < x_lo || y_hi < y_lo) continue;
          const double x = Snap(rng.Uniform(x_lo, x_hi), kGrid_m);
          const double y = Snap(rng.Uniform(y_lo, y_hi), kGrid_m);
          f = {x, y, x + w, y + d};
          if (f.x0 < x_lo - 1e-9 || f.x1 > inner.x1 - wall_c + 1e-9 || f.y0 < y_lo - 1e-9 ||
              f.y1 > inner.y1 - wall_c + 1e-9) {
            continue;
          }
        }
        bool ok = RectPointDistance(f, start) >= robot_r + c;
        for (std::size_t k = 0; k < placed.size(); ++k) {
          // Between a table and any other piece, the table's clearance (its legs are clutter).
          const double need = table || placed_table[k] ? std::max(c, wall_c_table) : c;
          ok = ok && RectDistance(f, placed[k]) >= need;
        }
        for (const Door& door : doors) {
          const Rect opening{std::min(door.a.x, door.b.x), std::min(door.a.y, door.b.y),
                             std::max(door.a.x, door.b.x), std::max(door.a.y, door.b.y)};
          ok = ok && RectDistance(f, opening) >= wall_c;
        }
        if (!ok) continue;
        placed.push_back(f);
        placed_table.push_back(table);
        if (table) {
          // Four legs inset 5 cm from the table-top corners: the sizes above leave ≥ 0.5 m of
          // free space between neighbouring legs (0.65 − 2·0.05 − 2·0.025).
          const double inset = 0.05;
          for (Vec2 p : {Vec2{f.x0 + inset, f.y0 + inset}, Vec2{f.x1 - inset, f.y0 + inset},
                         Vec2{f.x1 - inset, f.y1 - inset}, Vec2{f.x0 + inset, f.y1 - inset}}) {
            ObstacleDef leg;
            leg.circle_center = Vec2{Snap(p.x, kGrid_m), Snap(p.y, kGrid_m)};
            leg.circle_radius_m = o.leg_radius_m;
            world.obstacles.push_back(leg);
          }
        } else {
          ObstacleDef box;
          box.polygon = {{f.x0, f.y0}, {f.x1, f.y0}, {f.x1, f.y1}, {f.x0, f.y1}};
          for (Vec2& p : box.polygon) p = {Snap(p.x, 0.001), Snap(p.y, 0.001)};
          world.obstacles.push_back(box);
        }
        break;
      }
    }
  }
  return world;
}

}  // namespace irslam::worlds
