// Specifies the polygon predicates used by world validation: area sign, simplicity, distance.
#include "worlds/polygon.h"

#include <gtest/gtest.h>

namespace irslam::worlds {
namespace {

TEST(PolygonTest, SignedAreaIsPositiveCounterClockwise) {
  const std::vector<Vec2> square = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  EXPECT_DOUBLE_EQ(SignedArea(square), 2.0);
  EXPECT_DOUBLE_EQ(SignedArea({{0, 1}, {2, 1}, {2, 0}, {0, 0}}), -2.0);
}

TEST(PolygonTest, FindsTheCrossingEdgesOfABowTie) {
  // Edges 0: (0,0)-(1,1) and 2: (1,0)-(0,1) cross at (0.5, 0.5).
  const auto crossing = FindSelfIntersection({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, true);
  ASSERT_TRUE(crossing.has_value());
  EXPECT_EQ(crossing->first, 0);
  EXPECT_EQ(crossing->second, 2);
}

TEST(PolygonTest, AcceptsSimplePolygonsIncludingNonConvexOnes) {
  EXPECT_FALSE(FindSelfIntersection({{0, 0}, {5, 0}, {5, 3}, {3, 3}, {3, 5}, {0, 5}}, true));
  EXPECT_FALSE(FindSelfIntersection({{0, 0}, {1, 0}, {1, 1}}, true));
}

TEST(PolygonTest, RejectsAVertexTouchingAnotherEdge) {
  // Vertex 3 (1, 0) lies on edge 0 from (0,0) to (2,0).
  EXPECT_TRUE(FindSelfIntersection({{0, 0}, {2, 0}, {2, 2}, {1, 0}, {0, 2}}, true));
}

TEST(PolygonTest, RejectsNeighbouringEdgesThatFoldBack) {
  // (0,0) → (2,0) → (1,0): the second edge runs back along the first.
  EXPECT_TRUE(FindSelfIntersection({{0, 0}, {2, 0}, {1, 0}, {1, 1}}, true));
}

TEST(PolygonTest, OpenPolylineIgnoresTheClosingEdge) {
  // Closed, (0,0)-(2,2)-(2,0)-(0,2) crosses; as an open polyline of 3 edges it crosses too,
  // but the U (0,2)-(0,0)-(2,0)-(2,2) is simple either way.
  EXPECT_FALSE(FindSelfIntersection({{0, 2}, {0, 0}, {2, 0}, {2, 2}}, false));
  EXPECT_TRUE(FindSelfIntersection({{0, 0}, {2, 2}, {2, 0}, {0, 2}}, false));
}

TEST(PolygonTest, DistanceToSegmentClampsToTheEndpoints) {
  EXPECT_DOUBLE_EQ(DistanceToSegment({1, 1}, {0, 0}, {2, 0}), 1.0);
  EXPECT_DOUBLE_EQ(DistanceToSegment({3, 0}, {0, 0}, {2, 0}), 1.0);
  EXPECT_DOUBLE_EQ(DistanceToSegment({-3, 4}, {0, 0}, {2, 0}), 5.0);
}

}  // namespace
}  // namespace irslam::worlds
