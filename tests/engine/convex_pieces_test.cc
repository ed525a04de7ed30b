// Decomposition of world solids into Box2D's convex pieces (≤ 8 vertices): the pieces
// cover exactly the solid, so ray casts and collisions see the world as written.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/angle.h"
#include "engine/convex_pieces.h"

namespace irslam::engine {
namespace {

bool InsideConvex(const ConvexPolygon& piece, Vec2 p) {
  for (std::size_t i = 0; i < piece.size(); ++i) {
    if (Cross(piece[(i + 1) % piece.size()] - piece[i], p - piece[i]) < 0.0) return false;
  }
  return true;
}

bool InsideAny(const std::vector<ConvexPolygon>& pieces, Vec2 p) {
  for (const auto& piece : pieces) {
    if (InsideConvex(piece, p)) return true;
  }
  return false;
}

bool InsideSimple(const std::vector<Vec2>& poly, Vec2 p) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

void ExpectValidPieces(const std::vector<ConvexPolygon>& pieces) {
  for (const auto& piece : pieces) {
    EXPECT_GE(piece.size(), 3u);
    EXPECT_LE(static_cast<int>(piece.size()), kMaxPieceVertices);
    EXPECT_GT(SignedArea(piece), 0.0);  // counter-clockwise
    for (std::size_t i = 0; i < piece.size(); ++i) {
      const Vec2 a = piece[i], b = piece[(i + 1) % piece.size()], c = piece[(i + 2) % piece.size()];
      EXPECT_GT(Cross(b - a, c - b), 0.0) << "not strictly convex";
    }
  }
}

// The pieces' union equals the polygon: same area (pieces do not overlap) and the same
// inside/outside answer on a grid offset from every vertex.
void ExpectExactCover(const std::vector<Vec2>& polygon, const std::vector<ConvexPolygon>& pieces) {
  double area = 0.0;
  for (const auto& piece : pieces) area += SignedArea(piece);
  EXPECT_NEAR(area, std::abs(SignedArea(polygon)), 1e-9);
  for (double x = -1.003; x < 3.0; x += 0.0371) {
    for (double y = -1.007; y < 3.0; y += 0.0373) {
      EXPECT_EQ(InsideAny(pieces, {x, y}), InsideSimple(polygon, {x, y})) << x << ", " << y;
    }
  }
}

TEST(ConvexPiecesTest, ConvexPolygonStaysOnePiece) {
  const std::vector<Vec2> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const auto pieces = DecomposeSimplePolygon(square);
  ASSERT_EQ(pieces.size(), 1u);
  ExpectExactCover(square, pieces);
}

TEST(ConvexPiecesTest, ClockwiseLShapeIsCoveredExactly) {
  const std::vector<Vec2> l_shape = {{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}};  // clockwise
  const auto pieces = DecomposeSimplePolygon(l_shape);
  ExpectValidPieces(pieces);
  EXPECT_EQ(pieces.size(), 2u);  // one reflex vertex: two convex pieces suffice
  ExpectExactCover(l_shape, pieces);
}

TEST(ConvexPiecesTest, StarIsCoveredByPiecesOfAtMostEightVertices) {
  std::vector<Vec2> star;
  for (int k = 0; k < 20; ++k) {
    const double r = k % 2 == 0 ? 1.0 : 0.45;
    star.push_back(Vec2{1.0, 1.0} + r * UnitVector(2.0 * kPi * k / 20.0));
  }
  const auto pieces = DecomposeSimplePolygon(star);
  ExpectValidPieces(pieces);
  ExpectExactCover(star, pieces);
}

TEST(ConvexPiecesTest, ConvexPolygonWithManyVerticesIsSplit) {
  std::vector<Vec2> circle;
  for (int k = 0; k < 24; ++k) circle.push_back(Vec2{1.0, 1.0} + UnitVector(2.0 * kPi * k / 24.0));
  const auto pieces = DecomposeSimplePolygon(circle);
  EXPECT_GT(pieces.size(), 1u);
  ExpectValidPieces(pieces);
  ExpectExactCover(circle, pieces);
}

TEST(ConvexPiecesTest, ClosedRectangularWallHasSquareCorners) {
  // Centre line (0,0)-(2,0)-(2,1)-(0,1), thickness 0.2: solid = [−0.1, 2.1]×[−0.1, 1.1]
  // minus (0.1, 1.9)×(0.1, 0.9).
  worlds::WallDef wall;
  wall.points = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  wall.closed = true;
  wall.thickness_m = 0.2;
  const auto pieces = WallPieces(wall);
  ExpectValidPieces(pieces);
  for (double x = -0.3013; x < 2.3; x += 0.0117) {
    for (double y = -0.3011; y < 1.3; y += 0.0113) {
      const bool outer = x > -0.1 && x < 2.1 && y > -0.1 && y < 1.1;
      const bool inner = x > 0.1 && x < 1.9 && y > 0.1 && y < 0.9;
      EXPECT_EQ(InsideAny(pieces, {x, y}), outer && !inner) << x << ", " << y;
    }
  }
}

TEST(ConvexPiecesTest, OpenWallHasFlatEndsAndAMitredJoint) {
  // (0,0) → (1,0) → turn 60° left, thickness 0.2. Mitre tip on the outer (right) side at
  // v − h·(n1 + n2)/(1 + n1·n2); flat ends at both open ends.
  worlds::WallDef wall;
  wall.points = {{0, 0}, {1, 0}, Vec2{1, 0} + UnitVector(DegToRad(60.0))};
  wall.thickness_m = 0.2;
  const auto pieces = WallPieces(wall);
  ExpectValidPieces(pieces);
  const Vec2 n1{0, 1}, n2 = Perp(UnitVector(DegToRad(60.0)));
  const Vec2 tip = Vec2{1, 0} - 0.1 * (n1 + n2) / (1.0 + Dot(n1, n2));
  EXPECT_TRUE(InsideAny(pieces, Vec2{1, 0} + 0.98 * (tip - Vec2{1, 0})));
  EXPECT_FALSE(InsideAny(pieces, Vec2{1, 0} + 1.02 * (tip - Vec2{1, 0})));
  EXPECT_TRUE(InsideAny(pieces, {0.01, 0.09}));
  EXPECT_FALSE(InsideAny(pieces, {-0.01, 0.0}));  // flat end, no cap
}

}  // namespace
}  // namespace irslam::engine
