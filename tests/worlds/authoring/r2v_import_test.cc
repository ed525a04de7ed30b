// Specifies worlds/authoring/r2v_import.h: strict plan parsing, the hand-computable import
// of a small plan, refusals, and the import of all 40 real plans shipped in data/r2v_lifull.
#include "worlds/authoring/r2v_import.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::worlds {
namespace {

const std::string kPlanDir = std::string(IRSLAM_SOURCE_DIR) + "/data/r2v_lifull";
const std::string kApartmentDir = std::string(IRSLAM_SOURCE_DIR) + "/worlds/apartments";

struct ScaleRow {
  std::string plan;
  std::string kind;
  double px_per_m{0.0};
  std::string world;  // shipped file name, "" if not shipped
};

// worlds/apartments/scales.csv: plan,kind,px_per_m,world (lines starting with # are notes).
std::vector<ScaleRow> ReadScales() {
  std::ifstream in(kApartmentDir + "/scales.csv");
  std::vector<ScaleRow> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    if (f.size() == 3) f.push_back("");
    if (f.size() != 4) ADD_FAILURE() << "scales.csv: bad row " << line;
    if (f.size() != 4) continue;
    rows.push_back({f[0], f[1], std::stod(f[2]), f[3]});
  }
  return rows;
}

std::string Line(double x1, double y1, double x2, double y2, const std::string& category) {
  std::ostringstream out;
  out << x1 << '\t' << y1 << '\t' << x2 << '\t' << y2 << '\t' << category << "\t1\t1\t\n";
  return out.str();
}

// Even-odd point-in-ring test, independent of Boost.
bool InRing(const std::vector<Vec2>& ring, Vec2 p) {
  bool inside = false;
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const Vec2 a = ring[i], b = ring[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y)) {
      inside = !inside;
    }
  }
  return inside;
}

// The outer ring (loop 0) of the true map: the boundary of the start's free region.
std::vector<Vec2> OuterLoop(const TrueMap& map) {
  std::vector<Vec2> ring;
  for (const TrueWall& w : map.walls) {
    if (w.loop == 0) ring.push_back(w.a);
  }
  return ring;
}

// Distance from p to the nearest true wall.
double Clearance(const TrueMap& map, Vec2 p) {
  double best = 1e9;
  for (const TrueWall& w : map.walls) {
    const Vec2 d = w.b - w.a;
    const double t = std::clamp(Dot(p - w.a, d) / Dot(d, d), 0.0, 1.0);
    best = std::min(best, Distance(p, w.a + t * d));
  }
  return best;
}

bool Near(Vec2 a, Vec2 b) { return Distance(a, b) < 1e-9; }

// A 400 × 300 px flat at 100 px/m: a partition at x = 240 px with a door (y 100…180 px), an
// exterior door on the right wall, the top wall drawn in two collinear pieces, the partition
// overshooting the top by 2 px and stopping 1 px short of the bottom (snapped away).
std::string HandPlan() {
  return Line(60, 60, 100, 100, "bedroom") + Line(300, 150, 340, 190, "kitchen") +
         Line(240, 100, 240, 180, "door") + Line(400, 100, 400, 180, "door") +
         Line(0, 0, 250, 0, "wall") + Line(250, 0, 400, 0, "wall") +
         Line(400, 0, 400, 300, "wall") + Line(400, 300, 0, 300, "wall") +
         Line(0, 300, 0, 0, "wall") + Line(240, -2, 240, 299, "wall");
}

TEST(R2vImportTest, HandBuiltPlanGivesHandComputedWorld) {
  R2vImportOptions options;
  options.px_per_m = 100.0;
  R2vImportReport report;
  const World world = ImportR2vPlan(ParseR2vPlan(HandPlan(), "hand.txt"), options, &report);

  // x_m = x / 100, y_m = (300 − y) / 100. Outline: one closed polyline through the corners.
  // Partition x = 2.4 m from y = 0 to 3 m, door px y 100…180 → m y 1.2…2.0 cut out.
  ASSERT_EQ(world.walls.size(), 3u);
  int closed = 0;
  std::vector<std::pair<Vec2, Vec2>> open;
  for (const WallDef& w : world.walls) {
    EXPECT_DOUBLE_EQ(w.thickness_m, 0.10);
    if (w.closed) {
      ++closed;
      ASSERT_EQ(w.points.size(), 4u);
      for (Vec2 corner : {Vec2{0, 0}, Vec2{4, 0}, Vec2{4, 3}, Vec2{0, 3}}) {
        EXPECT_TRUE(std::any_of(w.points.begin(), w.points.end(),
                                [&](Vec2 p) { return Near(p, corner); }))
            << "corner " << corner.x << ", " << corner.y;
      }
    } else {
      ASSERT_EQ(w.points.size(), 2u);
      open.push_back({w.points[0], w.points[1]});
    }
  }
  EXPECT_EQ(closed, 1);
  ASSERT_EQ(open.size(), 2u);
  auto has_piece = [&](Vec2 a, Vec2 b) {
    return std::any_of(open.begin(), open.end(), [&](const auto& s) {
      return (Near(s.first, a) && Near(s.second, b)) || (Near(s.first, b) && Near(s.second, a));
    });
  };
  EXPECT_TRUE(has_piece({2.4, 0.0}, {2.4, 1.2}));  // below the door (px y 180…300)
  EXPECT_TRUE(has_piece({2.4, 2.0}, {2.4, 3.0}));  // above the door (px y 0…100)

  EXPECT_EQ(report.doors_cut, 1);
  EXPECT_EQ(report.doors_exterior, 1);
  EXPECT_EQ(report.rooms, 2);
  EXPECT_EQ(report.start_room, "bedroom");

  // Start: in the larger (left) room, free faces x 0.05…2.35, y 0.05…2.95: the widest spot
  // is on x = 1.2 with clearance 1.15 m.
  EXPECT_NEAR(world.start.x, 1.2, 0.01);
  EXPECT_GT(world.start.y, 1.2 - 0.01);
  EXPECT_LT(world.start.y, 1.8 + 0.01);
  const TrueMap map = ComputeTrueMap(world);
  EXPECT_NEAR(Clearance(map, world.start.translation()), 1.15, 0.01);
  // The door joined the rooms: the right room's middle is in the start's free region, the
  // exterior door kept the outline closed.
  EXPECT_TRUE(InRing(OuterLoop(map), {3.2, 1.5}));
  for (const TrueWall& w : map.walls) {
    EXPECT_LE(std::max(w.a.x, w.b.x), 3.95 + 1e-9);
  }
}

TEST(R2vImportTest, ExteriorDoorToBalconyStaysClosed) {
  // A room 0…300 px with a balcony 300…380 px behind a glazed door on x = 300.
  const std::string plan =
      Line(100, 100, 150, 150, "living_room") + Line(320, 140, 360, 160, "balcony") +
      Line(300, 80, 300, 220, "door") + Line(0, 0, 380, 0, "wall") +
      Line(380, 0, 380, 300, "wall") + Line(380, 300, 0, 300, "wall") +
      Line(0, 300, 0, 0, "wall") + Line(300, 0, 300, 300, "wall");
  R2vImportOptions options;
  options.px_per_m = 100.0;
  R2vImportReport report;
  const World world = ImportR2vPlan(ParseR2vPlan(plan, "balcony.txt"), options, &report);
  EXPECT_EQ(report.balconies, 1);
  EXPECT_EQ(report.doors_exterior, 1);
  EXPECT_EQ(report.doors_cut, 0);
  EXPECT_EQ(report.start_room, "living_room");
  const TrueMap map = ComputeTrueMap(world);
  EXPECT_FALSE(InRing(OuterLoop(map), {3.4, 1.5}));  // balcony middle, y flipped
  for (const TrueWall& w : map.walls) EXPECT_LE(std::max(w.a.x, w.b.x), 2.95 + 1e-9);
}

TEST(R2vImportTest, DoorWithWallMeetingItsMiddleJoinsBothRoomsBehindIt) {
  // The opening on x = 200 px spans y 100…200; on its left a wall meets its middle (y = 150),
  // so the left side holds two rooms. Both connect to the right room.
  const std::string plan =
      Line(50, 50, 90, 90, "bedroom") + Line(50, 200, 90, 240, "closet") +
      Line(250, 100, 350, 200, "living_room") + Line(200, 100, 200, 200, "door") +
      Line(0, 0, 400, 0, "wall") + Line(400, 0, 400, 300, "wall") +
      Line(400, 300, 0, 300, "wall") + Line(0, 300, 0, 0, "wall") +
      Line(200, 0, 200, 300, "wall") + Line(0, 150, 200, 150, "wall");
  R2vImportOptions options;
  options.px_per_m = 100.0;
  R2vImportReport report;
  const World world = ImportR2vPlan(ParseR2vPlan(plan, "tee.txt"), options, &report);
  EXPECT_EQ(report.rooms, 3);
  EXPECT_EQ(report.doors_cut, 1);
  EXPECT_EQ(report.doors_exterior, 0);
  const TrueMap map = ComputeTrueMap(world);
  const std::vector<Vec2> outer = OuterLoop(map);
  EXPECT_TRUE(InRing(outer, {1.0, 0.75}));  // px y 150…300 → m y 0…1.5
  EXPECT_TRUE(InRing(outer, {1.0, 2.25}));
  EXPECT_TRUE(InRing(outer, {3.0, 1.5}));
}

TEST(R2vImportTest, KeepClosedCutsNoDoor) {
  R2vImportOptions options;
  options.px_per_m = 100.0;
  options.doors = R2vDoorHandling::kKeepClosed;
  R2vImportReport report;
  const World world = ImportR2vPlan(ParseR2vPlan(HandPlan(), "hand.txt"), options, &report);
  EXPECT_EQ(report.doors_cut, 0);
  const TrueMap map = ComputeTrueMap(world);
  EXPECT_FALSE(InRing(OuterLoop(map), {3.2, 1.5}));
}

TEST(R2vImportTest, FixturesBecomeBoxObstacles) {
  R2vImportOptions options;
  options.px_per_m = 100.0;
  options.keep_fixtures = true;
  const std::string plan = HandPlan() + Line(10, 250, 60, 290, "toilet") +
                           Line(150, 10, 200, 40, "special");  // special is not a fixture
  R2vImportReport report;
  const World world = ImportR2vPlan(ParseR2vPlan(plan, "fix.txt"), options, &report);
  ASSERT_EQ(world.obstacles.size(), 1u);
  EXPECT_EQ(report.fixtures, 1);
  // px (10, 250)…(60, 290) → m x 0.1…0.6, y 0.1…0.5.
  std::set<std::pair<double, double>> corners;
  for (Vec2 p : world.obstacles[0].polygon) corners.insert({p.x, p.y});
  const std::set<std::pair<double, double>> expected{{0.1, 0.1}, {0.6, 0.1}, {0.6, 0.5},
                                                     {0.1, 0.5}};
  EXPECT_EQ(corners, expected);
}

TEST(R2vImportTest, ClosesGapWhereWallStopsShortOfAnother) {
  // The partition stops 5 px (≤ 2·snap_px) below the top wall: a drawing slip. At 40 px/m the
  // 0.10 m boxes would leave a 1 px leak; the loose end is moved onto the top wall instead.
  const std::string plan = Line(60, 60, 100, 100, "bedroom") + Line(300, 150, 340, 190, "kitchen") +
                           Line(0, 0, 400, 0, "wall") + Line(400, 0, 400, 300, "wall") +
                           Line(400, 300, 0, 300, "wall") + Line(0, 300, 0, 0, "wall") +
                           Line(240, 5, 240, 300, "wall");
  R2vImportOptions options;
  options.px_per_m = 40.0;
  R2vImportReport report;
  const World world = ImportR2vPlan(ParseR2vPlan(plan, "gap.txt"), options, &report);
  EXPECT_EQ(report.rooms, 2);
  bool reaches_top = false;
  for (const WallDef& w : world.walls) {
    for (Vec2 p : w.points) reaches_top = reaches_top || Near(p, {6.0, 7.5});
  }
  EXPECT_TRUE(reaches_top);  // x = 240 / 40, y = (300 − 0) / 40
  const TrueMap map = ComputeTrueMap(world);
  EXPECT_FALSE(InRing(OuterLoop(map), {8.0, 3.75}));
}

TEST(R2vImportTest, NudgesThicknessWhenDoubleWallWouldTouchExactly) {
  // Two partitions 10 px = 0.10 m apart: 0.10 m thick boxes would touch along a line.
  const std::string plan = HandPlan() + Line(0, 150, 240, 150, "wall") +
                           Line(0, 160, 240, 160, "wall");
  R2vImportOptions options;
  options.px_per_m = 100.0;
  R2vImportReport report;
  const World world = ImportR2vPlan(ParseR2vPlan(plan, "double.txt"), options, &report);
  EXPECT_DOUBLE_EQ(report.wall_thickness_m, 0.101);
  for (const WallDef& w : world.walls) EXPECT_DOUBLE_EQ(w.thickness_m, 0.101);
  EXPECT_NO_THROW(ComputeTrueMap(world));
  R2vImportReport plain;
  ImportR2vPlan(ParseR2vPlan(HandPlan(), "hand.txt"), options, &plain);
  EXPECT_DOUBLE_EQ(plain.wall_thickness_m, 0.10);
}

TEST(R2vImportTest, CoordinatesAreRoundedToMillimetres) {
  R2vImportOptions options;
  options.px_per_m = 37.3;
  const World world = ImportR2vPlan(ParseR2vPlan(HandPlan(), "hand.txt"), options);
  auto on_mm = [](double v) { return std::abs(v * 1000.0 - std::round(v * 1000.0)) < 1e-6; };
  for (const WallDef& w : world.walls) {
    for (Vec2 p : w.points) EXPECT_TRUE(on_mm(p.x) && on_mm(p.y)) << p.x << ", " << p.y;
  }
  EXPECT_TRUE(on_mm(world.start.x) && on_mm(world.start.y));
}

// --- Strict parsing: the message names the file, the line and what was expected. ---------

void ExpectParseError(const std::string& text, const std::string& fragment) {
  try {
    ParseR2vPlan(text, "plan.txt");
    ADD_FAILURE() << "accepted: " << text;
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(R2vImportTest, RejectsLineWithMissingFieldNamingTheLine) {
  ExpectParseError(Line(0, 0, 10, 0, "wall") + "\n" + "10\t20\t30\twall\t1\t1\t\n",
                   "plan.txt:3: expected 7 tab-separated fields");
}

TEST(R2vImportTest, RejectsNonNumericCoordinateNamingField) {
  ExpectParseError(Line(0, 0, 10, 0, "wall") + "10\t2x\t30\t40\twall\t1\t1\t\n",
                   "plan.txt:2: field 2 (y1): expected a number of pixels, got \"2x\"");
}

TEST(R2vImportTest, RejectsNonFiniteCoordinate) {
  ExpectParseError("inf\t0\t10\t0\twall\t1\t1\t\n", "plan.txt:1: field 1 (x1)");
}

TEST(R2vImportTest, RejectsEmptyCategoryAndNonIntegerAux) {
  ExpectParseError("0\t0\t10\t0\t\t1\t1\t\n", "plan.txt:1: field 5 (category)");
  ExpectParseError("0\t0\t10\t0\twall\t1.5\t1\t\n", "plan.txt:1: field 6 (aux1): expected an integer");
}

TEST(R2vImportTest, AcceptsMissingTrailingTabAndBlankLines) {
  // One of the shared plans has a line without the trailing tab.
  const R2vPlan plan = ParseR2vPlan("38\t76\t59\t76\tdoor\t5\t1\r\n\n0\t0\t9\t0\twall\t1\t1\t\n", "p");
  ASSERT_EQ(plan.elements.size(), 2u);
  EXPECT_EQ(plan.elements[0].kind, R2vKind::kDoor);
  EXPECT_EQ(plan.elements[1].line, 3);
  EXPECT_EQ(plan.elements[1].kind, R2vKind::kWall);
}

// --- Refusals: bad options and plans the importer cannot make sense of. ------------------

void ExpectImportError(const std::string& text, double px_per_m, const std::string& fragment) {
  R2vImportOptions options;
  options.px_per_m = px_per_m;
  try {
    ImportR2vPlan(ParseR2vPlan(text, "plan.txt"), options);
    ADD_FAILURE() << "accepted";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

// Hostile plan fixtures (tests/worlds/authoring/plans/NAME.txt): each is refused at 50 px/m
// with the message of NAME.expect, beginning with the file name.
const std::string kPlanFixtureDir = std::string(IRSLAM_SOURCE_DIR) + "/tests/worlds/authoring/plans";

std::vector<std::string> PlanFixtureNames() {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(kPlanFixtureDir)) {
    if (entry.path().extension() == ".txt") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

class HostilePlanTest : public testing::TestWithParam<std::string> {};

TEST_P(HostilePlanTest, IsRefusedNamingTheFileAndCause) {
  const std::string path = kPlanFixtureDir + "/" + GetParam() + ".txt";
  std::ifstream expect_in(kPlanFixtureDir + "/" + GetParam() + ".expect");
  std::string expected;
  std::getline(expect_in, expected);
  ASSERT_FALSE(expected.empty());
  R2vImportOptions options;
  options.px_per_m = 50.0;
  try {
    ImportR2v(path, options);
    ADD_FAILURE() << path << " imported";
  } catch (const WorldError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path, 0), 0u) << message;
    EXPECT_NE(message.find(expected), std::string::npos) << "expected \"" << expected << "\" in\n  " << message;
    EXPECT_LT(message.size(), 400u) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Plans, HostilePlanTest, testing::ValuesIn(PlanFixtureNames()),
                         [](const testing::TestParamInfo<std::string>& info) { return info.param; });

TEST(R2vImportTest, RefusesAPlanOfMoreThanTenThousandLines) {
  std::string text;
  for (int i = 0; i < 10001; ++i) text += Line(0, i, 10, i, "wall");
  try {
    ParseR2vPlan(text, "long.txt");
    ADD_FAILURE() << "accepted";
  } catch (const WorldError& e) {
    EXPECT_NE(std::string(e.what()).find("long.txt:10001: expected at most 10000 element lines"),
              std::string::npos)
        << e.what();
  }
}

TEST(R2vImportTest, LeavesOutFixtureBoxesNoFixtureCouldBe) {
  // A "toilet" box of 2000 × 2000 px (40 m at 50 px/m) over the whole flat: an annotation
  // slip. It is not made an obstacle (it would bury the start), and the world validates.
  R2vImportOptions options;
  options.px_per_m = 50.0;
  options.keep_fixtures = true;
  const std::string plan = HandPlan() + Line(-800, -800, 1200, 1200, "toilet");
  const World world = ImportR2vPlan(ParseR2vPlan(plan, "slip.txt"), options);
  EXPECT_TRUE(world.obstacles.empty());
  EXPECT_NO_THROW(ParseWorld(WorldToJson(world), "slip.json"));
}

TEST(R2vImportTest, RefusesMissingScale) {
  ExpectImportError(HandPlan(), 0.0, "plan.txt: import option px_per_m");
}

TEST(R2vImportTest, RefusesPlanWithoutWalls) {
  ExpectImportError(Line(0, 0, 10, 10, "bedroom"), 100.0, "it has no wall lines");
}

TEST(R2vImportTest, RefusesOpenOutline) {
  ExpectImportError(Line(0, 0, 400, 0, "wall") + Line(400, 0, 400, 300, "wall"), 100.0,
                    "enclose no room");
}

TEST(R2vImportTest, RefusesPlanTooSmallForTheRobot) {
  // At 1000 px/m the 400 × 300 px flat is 0.4 × 0.3 m.
  ExpectImportError(HandPlan(), 1000.0, "no room has space for the robot");
}

// --- All shared real plans. --------------------------------------------------------------

TEST(R2vImportTest, ScaleTableListsAllSharedPlans) {
  const std::vector<ScaleRow> rows = ReadScales();
  ASSERT_EQ(rows.size(), 40u);
  std::set<std::string> kinds;
  int shipped = 0;
  for (const ScaleRow& row : rows) {
    EXPECT_TRUE(std::filesystem::exists(kPlanDir + "/" + row.plan)) << row.plan;
    EXPECT_GT(row.px_per_m, 0.0);
    if (!row.world.empty()) {
      ++shipped;
      kinds.insert(row.kind);
    }
  }
  EXPECT_GE(shipped, 10);
  EXPECT_EQ(kinds.size(), 7u);  // every kind of the README is shipped
}

void CheckImportsAll(bool keep_fixtures) {
  for (const ScaleRow& row : ReadScales()) {
    SCOPED_TRACE(row.plan);
    R2vImportOptions options;
    options.px_per_m = row.px_per_m;
    options.keep_fixtures = keep_fixtures;
    const std::string path = kPlanDir + "/" + row.plan;
    R2vImportReport report;
    World world;
    try {
      world = ImportR2v(path, options, &report);
    } catch (const std::exception& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    const std::string json = WorldToJson(world);
    World again;
    ASSERT_NO_THROW(again = ParseWorld(json, row.plan));
    // What import-r2v writes reads back to the same text (found by fuzz/r2v_import_fuzz:
    // the importer's world had no sensors, written as an empty list the loader then filled).
    EXPECT_EQ(WorldToJson(again), json);
    EXPECT_EQ(again.walls.size(), world.walls.size());
    TrueMap map;
    ASSERT_NO_THROW(map = ComputeTrueMap(again));
    EXPECT_GE(Clearance(map, again.start.translation()),
              again.robot.radius_m + options.start_margin_m);
    if (report.rooms >= 2) {
      EXPECT_GT(report.doors_cut, 0);
    }
    // No balcony label lies in the start's free region.
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    const R2vPlan plan = ParseR2vPlan(text.str(), row.plan);
    double x_min = 1e18, y_max = -1e18;
    for (const R2vElement& e : plan.elements) {
      if (e.kind != R2vKind::kWall) continue;
      x_min = std::min({x_min, e.a_px.x, e.b_px.x});
      y_max = std::max({y_max, e.a_px.y, e.b_px.y});
    }
    const std::vector<Vec2> outer = OuterLoop(map);
    for (const R2vElement& e : plan.elements) {
      if (e.category != "balcony") continue;
      const Vec2 c = 0.5 * (e.a_px + e.b_px);
      const Vec2 c_m{(c.x - x_min) / row.px_per_m, (y_max - c.y) / row.px_per_m};
      EXPECT_FALSE(InRing(outer, c_m)) << "balcony label at line " << e.line << " reachable";
    }
  }
}

TEST(R2vImportTest, ImportsAllSharedPlansAsValidWorlds) { CheckImportsAll(false); }

TEST(R2vImportTest, ImportsAllSharedPlansWithFixtures) { CheckImportsAll(true); }

TEST(R2vImportTest, ShippedApartmentsLoadAndValidate) {
  int shipped = 0;
  for (const ScaleRow& row : ReadScales()) {
    if (row.world.empty()) continue;
    ++shipped;
    SCOPED_TRACE(row.world);
    World world;
    ASSERT_NO_THROW(world = LoadWorld(kApartmentDir + "/" + row.world));
    EXPECT_NO_THROW(ComputeTrueMap(world));
  }
  EXPECT_GE(shipped, 10);
}

// Writes worlds/apartments/*.json from scales.csv. Run on purpose only:
//   build-authoring/tests/worlds/authoring_test --gtest_also_run_disabled_tests
//       --gtest_filter='*DISABLED_WriteShippedApartments*'
// (the same as `irslam import-r2v PLAN --px-per-m S -o worlds/apartments/WORLD` per row).
TEST(R2vImportTest, DISABLED_WriteShippedApartments) {
  for (const ScaleRow& row : ReadScales()) {
    if (row.world.empty()) continue;
    R2vImportOptions options;
    options.px_per_m = row.px_per_m;
    options.name = std::filesystem::path(row.world).stem().string();
    const World world = ImportR2v(kPlanDir + "/" + row.plan, options);
    std::ofstream(kApartmentDir + "/" + row.world) << WorldToJson(world) << "\n";
  }
}

}  // namespace
}  // namespace irslam::worlds
