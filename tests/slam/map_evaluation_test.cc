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
  EXPECT_EQ(m.corners_found, 2);
  EXPECT_EQ(m.corners_type_correct, 1);
  EXPECT_NEAR(m.corner_position_rmse_m, std::sqrt((0.02 * 0.02 + 0.05 * 0.05) / 2.0), 1e-12);
  EXPECT_EQ(m.walls_spurious, 0);
  EXPECT_GE(m.walls_found, 2);  // floor and right wall through the concave corner's segments
  EXPECT_GE(m.wall_match[0], 0);
  EXPECT_GE(m.wall_match[1], 0);
}

}  // namespace
}  // namespace irslam::slam
