// Imports a Raster-to-Vector (R2V, LIFULL HOME'S) vector floor plan as an irslam world.
//
// Plan format (`data/r2v_lifull/README.md`): one element per line, tab-separated,
// `x1 y1 x2 y2 category aux1 aux2` in pixels of the raster image, origin top-left, y down.
// `wall` lines are wall centre lines, `door` lines are openings lying on top of walls, room
// labels are small boxes somewhere inside a room, icons are fixture boxes.
//
// Import, in order:
//   1. pixels → snapped pixels: x and y coordinates within `snap_px` of each other are merged
//      (most frequent wall value wins); wall endpoints within `snap_px` of another wall's
//      endpoint join it; a loose end (meeting nothing) within 2·snap_px of a crossing wall is
//      moved along its own direction onto it (closes small gaps and overshoots at L/T
//      junctions without tilting walls);
//   2. pixels → metres: x_m = (x − x_min) / s, y_m = (y_max − y) / s with s = px_per_m and
//      the walls' bounding box, so y points up and the plan's lower-left corner is (0, 0);
//   3. collinear overlapping or touching wall pieces are merged into one straight wall;
//   4. rooms are the faces of the thick-wall union (its holes); the unbounded face is the
//      outside; a face holding a `balcony` label is a balcony;
//   5. a door whose two sides are both rooms is cut out of its wall (and out of a parallel
//      wall closer than one thickness: a thick wall drawn as two lines); a door with the
//      outside or a balcony on one side (window, entrance, balcony door) stays closed, so
//      the unit outline is closed and balconies stay out of reach;
//   6. remnants of a cut that would stick out of a crossing wall by < 5 cm are dropped, and
//      loose ends overshooting a junction by < half a thickness + 5 cm are pulled back to it
//      (so cuts and small overshoots leave no stub shorter than the sensors resolve);
//   7. pieces meeting two at a time are chained into polylines (mitred joints), other L
//      junctions are squared by extending the ends by half a thickness;
//   8. optionally, fixture icons become box obstacles;
//   9. the start pose is the free point farthest from solid in the largest non-balcony room,
//      with at least robot radius + margin of clearance, heading (in 22.5° steps) towards
//      the nearest point of the free space's outer boundary that a straight ray meets first
//      (so a wall follower does not start by circling a free-standing wall piece);
//  10. coordinates are rounded to millimetres so the JSON is readable; if two wall boxes
//      would then touch exactly (parallel walls one thickness apart: Boost.Geometry's union
//      is fragile there), the thickness is raised by 1 mm steps (≤ 5 mm, reported); the
//      result is checked with ComputeTrueMap.
// A plan the importer cannot make sense of is refused with a WorldError saying why.
#pragma once

#include <string>
#include <vector>

#include "core/vec2.h"
#include "worlds/world.h"
#include "worlds/world_error.h"

namespace irslam::worlds {

enum class R2vDoorHandling {
  kCutInterior,  // interior openings are cut out of their walls, exterior ones stay closed
  kKeepClosed,   // no opening is cut: every room is closed (the robot stays in its room)
};

struct R2vImportOptions {
  double px_per_m{0.0};          // required, > 0: the plan's scale (README column est. px/m)
  double snap_px{3.0};           // coordinates / endpoints this close are merged, pixels
  double wall_thickness_m{0.10};  // R2V gives no thickness; 0.10 m ≈ a Japanese partition
  bool keep_fixtures{false};     // bathtub, toilet, washing_basin, cooking_counter → obstacles
  R2vDoorHandling doors{R2vDoorHandling::kCutInterior};
  double start_margin_m{0.05};   // start clearance ≥ robot radius + this
  std::string name;              // world name; "" ⇒ "r2v_" + the plan file's stem
};

// What the importer did, for a one-line summary and for tests.
struct R2vImportReport {
  int wall_lines{0};        // `wall` lines read
  int walls_merged{0};      // straight walls after snapping and merging collinear pieces
  int walls_written{0};     // wall pieces in the world (after door cuts)
  int doors_cut{0};         // interior openings cut out of their walls
  int doors_exterior{0};    // openings to the outside or a balcony, left closed
  int doors_unmatched{0};   // openings not lying on any wall (left as they are)
  int rooms{0};             // faces of the wall graph
  int balconies{0};         // faces holding a balcony label
  int fixtures{0};          // fixture obstacles written (keep_fixtures)
  std::string start_room;   // label of the room holding the start ("" when unlabelled)
  double start_clearance_m{0.0};  // distance from the start to the nearest solid
  double wall_thickness_m{0.0};   // thickness written: the option's, or up to 5 mm more when
                                  // walls would otherwise touch exactly (see r2v_import.cc)
};

enum class R2vKind { kWall, kDoor, kRoomLabel, kFixture };

// One line of a plan, in pixels.
struct R2vElement {
  Vec2 a_px;
  Vec2 b_px;
  std::string category;  // "wall", "door", "bedroom", "toilet", …
  R2vKind kind{R2vKind::kRoomLabel};
  int line{0};           // 1-based line number in the plan file
};

struct R2vPlan {
  std::string source_name;  // file name used in messages
  std::vector<R2vElement> elements;
};

// Parses plan text strictly: every non-blank line must hold exactly the 7 tab-separated
// fields (a trailing tab is allowed), numbers finite, aux fields integers. Throws WorldError
// "plan.txt:12: field 3 (x2): expected a number of pixels, got \"4o\"".
R2vPlan ParseR2vPlan(const std::string& text, const std::string& source_name);

// Imports a parsed plan. Throws WorldError for bad options or a plan it cannot make sense of.
World ImportR2vPlan(const R2vPlan& plan, const R2vImportOptions& options,
                    R2vImportReport* report = nullptr);

// Reads, parses and imports the plan file at `plan_path`.
World ImportR2v(const std::string& plan_path, const R2vImportOptions& options,
                R2vImportReport* report = nullptr);

// The default world name for a plan file: "r2v_" + stem, e.g. "r2v_07285a69…_0001".
std::string R2vWorldName(const std::string& plan_path);

}  // namespace irslam::worlds
