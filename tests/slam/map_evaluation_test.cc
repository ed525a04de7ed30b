// Specifies slam/map_evaluation.h: the estimated map against the true map (SPEC §6).
#include "slam/map_evaluation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"
#include "tests/slam/synthetic_sim.h"

namespace irslam::slam {
namespace {

MapFeature Wall(double r, double phi, double s0, double s1) {
  MapFeature f;
  f.type = MapFeature::Type::kWall;
  f.params << r, phi, 0.0;
  f.extent_min = s0;
  f.extent_max = s1;
  return f;
}

TEST(MapEvaluationTest, PerfectRectangleMapIsFullyFound) {
  const TrueMapRef truth = testing::TrueMapOf(testing::RectangleRoom(4.0, 3.0));
  std::vector<MapFeature> map;
  for (const TrueMapRef::Wall& w : truth.walls) {
    const Vec2 u = UnitVector(w.phi_rad);
    map.push_back(Wall(w.r_m, w.phi_rad, Dot(u, w.a), Dot(u, w.b)));
  }
  const MapMetrics m = EvaluateMap(map, truth);
  EXPECT_EQ(m.walls_seen, 4);
  EXPECT_EQ(m.walls_found, 4);
  EXPECT_EQ(m.walls_spurious, 0);
  EXPECT_NEAR(m.wall_offset_rmse_m, 0.0, 1e-12);
  EXPECT_NEAR(m.wall_angle_rmse_rad, 0.0, 1e-12);
}

TEST(MapEvaluationTest, WallErrorsAreMeasuredAtTheTrueMidpoint) {
  const TrueMapRef truth = testing::TrueMapOf(testing::RectangleRoom(4.0, 3.0));
  // The floor wall y = 0, x ∈ [0, 4], estimated rotated by 1° about (0, 0.01).
  const double phi = DegToRad(1.0);
  const double r = std::cos(phi) * 0.01;  // n(φ)·(0, 0.01)
  const MapMetrics m = EvaluateMap({Wall(r, phi, 0.5, 3.5), Wall(1.0, kPi / 4, 0, 1)}, truth);
  EXPECT_EQ(m.walls_found, 1);
  EXPECT_EQ(m.walls_spurious, 1);
  EXPECT_EQ(m.walls_missed, 3);
  EXPECT_NEAR(m.wall_angle_error_rad[0], phi, 1e-12);
  // Distance from (2, 0) to the line through (0, 0.01) at 1°.
  EXPECT_NEAR(m.wall_offset_error_m[0], std::abs(-std::sin(phi) * 2.0 - r), 1e-12);
}

TEST(MapEvaluationTest, CornerSegmentsCountAsWallsAndCornerTypeIsChecked) {
  const TrueMapRef truth = testing::TrueMapOf(testing::RectangleRoom(4.0, 3.0));
  MapFeature corner;
  corner.type = MapFeature::Type::kConcaveCorner;
  corner.params << 4.02, 0.0, DegToRad(90.0);  // joins the floor (B) and the right wall (A)
  corner.extent_min = 1.0;
  corner.extent_max = 1.0;
  MapFeature wrong = corner;
  wrong.type = MapFeature::Type::kConvexCorner;
  wrong.params << 0.0, 3.05, 0.0;
  const MapMetrics m = EvaluateMap({corner, wrong}, truth);
  EXPECT_EQ(m.corners_matched, 2);
  EXPECT_EQ(m.corners_type_correct, 1);
  EXPECT_EQ(m.corners_found, 1);  // the convex one sits at a concave vertex
  EXPECT_EQ(m.corners_wrong, 1);
  EXPECT_NEAR(m.corner_position_rmse_m, 0.02, 1e-12);  // over found corners
  EXPECT_EQ(m.walls_spurious, 0);
  EXPECT_GE(m.walls_found, 2);  // floor and right wall through the concave corner's segments
  EXPECT_GE(m.wall_match[0], 0);
  EXPECT_GE(m.wall_match[1], 0);
}

// The map of a rectangle room wall by wall, each over its whole length.
std::vector<MapFeature> PerfectWalls(const TrueMapRef& truth) {
  std::vector<MapFeature> map;
  for (const TrueMapRef::Wall& w : truth.walls) {
    const Vec2 u = UnitVector(w.phi_rad);
    map.push_back(Wall(w.r_m, w.phi_rad, Dot(u, w.a), Dot(u, w.b)));
  }
  return map;
}

MapFeature Corner(MapFeature::Type type, double x, double y, double phi_c, double a_m,
                  double b_m) {
  MapFeature f;
  f.type = type;
  f.params << x, y, phi_c;
  f.extent_min = a_m;
  f.extent_max = b_m;
  return f;
}

TEST(MapEvaluationTest, PerfectWallsArePreciseAndCoverTheSeenLength) {
  const TrueMapRef truth = testing::TrueMapOf(testing::RectangleRoom(4.0, 3.0));
  const MapMetrics m = EvaluateMap(PerfectWalls(truth), truth);
  EXPECT_EQ(m.lines_mapped, 4);
  EXPECT_NEAR(m.mapped_length_m, 14.0, 1e-9);
  EXPECT_NEAR(m.line_precision, 1.0, 1e-9);
  EXPECT_NEAR(m.line_recall, 1.0, 1e-9);
  EXPECT_NEAR(m.phantom_length_m, 0.0, 1e-9);
  EXPECT_EQ(m.lines_duplicate, 0);
  EXPECT_EQ(m.lines_spurious, 0);
}

// The furniture-room failure of issue 10: a convex corner whose segments lie on no true wall
// (1.2 m and 0.9 m, 30° off the room's walls, in the middle of the room) was invisible to
// every metric. By length it is 2.1 m of phantom, and the corner itself is spurious.
TEST(MapEvaluationTest, PhantomCornerSegmentsAreCountedByLength) {
  const TrueMapRef truth = testing::TrueMapOf(testing::RectangleRoom(4.0, 3.0));
  std::vector<MapFeature> map = PerfectWalls(truth);
  map.push_back(
      Corner(MapFeature::Type::kConvexCorner, 2.0, 1.5, DegToRad(30.0), 1.2, 0.9));
  const MapMetrics m = EvaluateMap(map, truth);
  EXPECT_NEAR(m.phantom_length_m, 2.1, 1e-9);
  EXPECT_NEAR(m.line_precision, 14.0 / 16.1, 1e-9);
  EXPECT_NEAR(m.line_recall, 1.0, 1e-9);
  EXPECT_EQ(m.lines_spurious, 2);
  EXPECT_EQ(m.walls_spurious, 0);  // the feature count of stand-alone walls cannot see it
  EXPECT_EQ(m.corners_spurious, 1);
  EXPECT_EQ(m.corners_found, 0);
}

// A piece is right within 5 cm and 3° of a true wall, and phantom beyond either.
TEST(MapEvaluationTest, LineGatesAreFiveCentimetresAndThreeDegrees) {
  const TrueMapRef truth = testing::TrueMapOf(testing::RectangleRoom(4.0, 3.0));
  // The floor y = 0 (φ = 0, r = n·p = y) from x = 1 to 3, shifted or rotated.
  const auto floor_at = [&](double offset_m, double angle_rad) {
    // The line through (2, offset) at angle: r = n(φ)·(2, offset).
    const double r = -std::sin(angle_rad) * 2.0 + std::cos(angle_rad) * offset_m;
    const Vec2 u = UnitVector(angle_rad);
    const double s_mid = Dot(u, Vec2{2.0, offset_m});
    return EvaluateMap({Wall(r, angle_rad, s_mid - 1.0, s_mid + 1.0)}, truth);
  };
  EXPECT_NEAR(floor_at(0.04, 0.0).line_precision, 1.0, 1e-9);
  EXPECT_NEAR(floor_at(0.06, 0.0).line_precision, 0.0, 1e-9);
  EXPECT_NEAR(floor_at(0.0, DegToRad(2.0)).line_precision, 1.0, 1e-9);  // ≤ 3.5 cm at its ends
  EXPECT_NEAR(floor_at(0.0, DegToRad(4.0)).line_precision, 0.0, 1e-9);
  // Recall: 2 m of the 14 m room boundary.
  EXPECT_NEAR(floor_at(0.0, 0.0).line_recall, 2.0 / 14.0, 1e-9);
  // A wall facing the other way (free side behind it) is never right.
  EXPECT_NEAR(floor_at(0.0, kPi).line_precision, 0.0, 1e-9);
}

TEST(MapEvaluationTest, RecallIsMeasuredAgainstTheSeenIntervals) {
  TrueMapRef truth = testing::TrueMapOf(testing::RectangleRoom(4.0, 3.0));
  // Only the floor was seen, and only its first 2 m; the map covers x ∈ [1, 3].
  for (TrueMapRef::Wall& w : truth.walls) w.seen = false;
  truth.walls[0].seen = true;
  truth.walls[0].seen_intervals = {{0.0, 2.0}};
  const MapMetrics m = EvaluateMap({Wall(0.0, 0.0, 1.0, 3.0)}, truth);
  EXPECT_NEAR(m.seen_wall_length_m, 2.0, 1e-9);
  EXPECT_NEAR(m.line_recall, 0.5, 1e-9);
  EXPECT_NEAR(m.line_precision, 1.0, 1e-9);  // right is right, seen or not
}

// Two estimates of one wall (the second one, mapped again after drift, silently dropped by
// the feature matching) are a duplicate: the overlap is counted.
TEST(MapEvaluationTest, DuplicateWallsAreCounted) {
  const TrueMapRef truth = testing::TrueMapOf(testing::RectangleRoom(4.0, 3.0));
  const MapMetrics m =
      EvaluateMap({Wall(0.0, 0.0, 0.0, 2.5), Wall(0.01, 0.0, 1.5, 4.0)}, truth);
  EXPECT_EQ(m.lines_duplicate, 1);
  EXPECT_NEAR(m.duplicate_length_m, 1.0, 0.021);  // one piece of 2 cm either way
  EXPECT_NEAR(m.line_recall, 4.0 / 14.0, 1e-9);
  EXPECT_EQ(m.walls_found, 1);
  // Two pieces of one wall that meet without overlap are not duplicates.
  EXPECT_EQ(EvaluateMap({Wall(0.0, 0.0, 0.0, 2.0), Wall(0.0, 0.0, 2.0, 4.0)}, truth)
                .lines_duplicate,
            0);
}

// A corner at the right place is found only with its type and its orientation: a concave
// corner rotated by 90° spans the wrong quadrant.
TEST(MapEvaluationTest, MisorientedCornerIsMatchedButNotFound) {
  const TrueMapRef truth = testing::TrueMapOf(testing::RectangleRoom(4.0, 3.0));
  // Vertex (4, 0): concave, φ_c = 90° (A up the right wall, B back along the floor).
  const MapMetrics right = EvaluateMap(
      {Corner(MapFeature::Type::kConcaveCorner, 4.0, 0.0, DegToRad(92.0), 1.0, 1.0)}, truth);
  EXPECT_EQ(right.corners_found, 1);
  EXPECT_NEAR(right.corner_angle_rmse_rad, DegToRad(2.0), 1e-9);
  const MapMetrics turned = EvaluateMap(
      {Corner(MapFeature::Type::kConcaveCorner, 4.0, 0.0, DegToRad(180.0), 1.0, 1.0)}, truth);
  EXPECT_EQ(turned.corners_matched, 1);
  EXPECT_EQ(turned.corners_found, 0);
  EXPECT_EQ(turned.corners_wrong, 1);
  EXPECT_EQ(turned.corners_missed, 4);
  EXPECT_NEAR(turned.corner_angle_max_rad, DegToRad(90.0), 1e-9);
  // Two estimates of one vertex: one is a duplicate.
  const MapMetrics twice = EvaluateMap(
      {Corner(MapFeature::Type::kConcaveCorner, 4.0, 0.0, DegToRad(90.0), 1.0, 1.0),
       Corner(MapFeature::Type::kConcaveCorner, 3.9, 0.1, DegToRad(90.0), 1.0, 1.0)},
      truth);
  EXPECT_EQ(twice.corners_found, 1);
  EXPECT_EQ(twice.corners_duplicate, 1);
}

// A right-angle corner placed at a 135° vertex forces the model where it does not hold.
TEST(MapEvaluationTest, RightAngleCornerAtA135DegreeVertexIsSpurious) {
  TrueMapRef truth = testing::TrueMapOf(testing::RectangleRoom(4.0, 3.0));
  TrueMapRef::Corner chamfer;  // a 135° vertex of a chamfered corner
  chamfer.p = {2.0, 1.0};
  chamfer.concave = true;
  chamfer.right_angle = false;
  chamfer.seen = true;
  truth.corners.push_back(chamfer);
  const MapMetrics m = EvaluateMap(
      {Corner(MapFeature::Type::kConcaveCorner, 2.05, 1.0, DegToRad(45.0), 0.5, 0.5)}, truth);
  EXPECT_EQ(m.corners_spurious, 1);
  EXPECT_EQ(m.corners_at_non_right_vertex, 1);
  EXPECT_EQ(m.corners_matched, 0);
  EXPECT_EQ(m.corners_seen, 4);
  EXPECT_EQ(m.corners_seen_other, 1);
}

}  // namespace
}  // namespace irslam::slam
