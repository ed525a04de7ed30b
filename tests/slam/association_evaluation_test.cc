// Specifies slam/association_evaluation.h: scenario association scored by identity against
// ground-truth labels, on a hand-built beam log whose every count is known.
#include "slam/association_evaluation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/angle.h"

namespace irslam::slam {
namespace {

using Kind = BeamDecision::Kind;

TrueMapRef::Wall TrueWall(Vec2 a, Vec2 b) {
  TrueMapRef::Wall w;
  w.a = a;
  w.b = b;
  w.phi_rad = std::atan2(b.y - a.y, b.x - a.x);
  w.r_m = Dot(Perp(UnitVector(w.phi_rad)), a);
  w.seen = true;
  return w;
}

// A 4 m × 3 m room at x ∈ [6, 10], y ∈ [0, 3] (walls 0–3, counter-clockwise, free space on the
// left), a wall piece 4 on the floor's line beyond a gap (the same line class as wall 0), and
// a far diagonal wall 5. Its four vertices are right-angle corners.
TrueMapRef Truth() {
  TrueMapRef t;
  t.walls = {TrueWall({6, 0}, {10, 0}), TrueWall({10, 0}, {10, 3}), TrueWall({10, 3}, {6, 3}),
             TrueWall({6, 3}, {6, 0}),  TrueWall({11, 0}, {12, 0}), TrueWall({20, 20}, {21, 21})};
  const Vec2 p[4] = {{10, 0}, {10, 3}, {6, 3}, {6, 0}};
  for (int i = 0; i < 4; ++i) {
    TrueMapRef::Corner c;
    c.p = p[i];
    c.concave = true;
    c.right_angle = true;
    c.wall_in = i;
    c.wall_out = (i + 1) % 4;
    c.seen = true;
    t.corners.push_back(c);
  }
  return t;
}

// A beam log: every decision on a scan of its own, sensor 0, with its label.
struct Log {
  std::vector<BeamDecision> decisions;
  ScanLabels labels;
  void Add(int n, Kind kind, int feature, int label) {
    for (int i = 0; i < n; ++i) {
      decisions.push_back({static_cast<std::int64_t>(labels.size()), 0, kind, feature});
      labels.push_back({label});
    }
  }
};

constexpr int kClutter = kLabelClutter;

// The log of the tests, counted by hand (wall indices as in Truth()):
//   wall 10 on the floor's line: initialised from 3 beams on wall 0 and 1 on wall 1 (a mixed
//     track); committed 25 on wall 0, 3 on wall 4 (collinear: right), 2 on wall 1 (adjacent:
//     wrong), 1 on wall 2 (parallel: wrong), 1 on wall 5 (other: wrong), 2 on clutter.
//     Identity: class 0 (3 + 25 + 3 votes against 3, 1, 1).
//   corner 30 at (10, 3): segment A (wall 1's line) 10 on wall 1, 1 on wall 0 (adjacent);
//     segment B (wall 2's line) 8 on wall 2, 2 on wall 3 (adjacent).
//   wall 40 on wall 2's line: initialised from 4 beams on wall 2 and 1 on clutter; 5 committed
//     on wall 2.
//   wall 60 on wall 3's line, fused away since (absent from the final map): initialised from
//     2 beams on wall 3, 4 committed on wall 3.
//   wall 70: committed first 2 beams on wall 0, then 3 on wall 1: identity wall 1 (the
//     majority, not the first beam), the 2 are wrong (adjacent).
//   clutter decisions: 3 beams on wall 0, 4 on clutter; a pending track: 2 beams on wall 3;
//     new corners: 30 from a beam on wall 2, 80 from a clutter beam; 2 dropped beams on wall 1.
//   two decisions without a valid label (an invalid reading, a scan past the labels).
Log HandLog() {
  Log log;
  log.Add(3, Kind::kNewWall, 10, 0);
  log.Add(1, Kind::kNewWall, 10, 1);
  log.Add(25, Kind::kKnownWall, 10, 0);
  log.Add(3, Kind::kKnownWall, 10, 4);
  log.Add(2, Kind::kKnownWall, 10, 1);
  log.Add(1, Kind::kKnownWall, 10, 2);
  log.Add(1, Kind::kKnownWall, 10, 5);
  log.Add(2, Kind::kKnownWall, 10, kClutter);
  log.Add(10, Kind::kCornerA, 30, 1);
  log.Add(1, Kind::kCornerA, 30, 0);
  log.Add(8, Kind::kCornerB, 30, 2);
  log.Add(2, Kind::kCornerB, 30, 3);
  log.Add(4, Kind::kNewWall, 40, 2);
  log.Add(1, Kind::kNewWall, 40, kClutter);
  log.Add(5, Kind::kKnownWall, 40, 2);
  log.Add(2, Kind::kNewWall, 60, 3);
  log.Add(4, Kind::kKnownWall, 60, 3);
  log.Add(2, Kind::kKnownWall, 70, 0);
  log.Add(3, Kind::kKnownWall, 70, 1);
  log.Add(3, Kind::kClutter, -1, 0);
  log.Add(4, Kind::kClutter, -1, kClutter);
  log.Add(2, Kind::kNewWall, -1, 3);
  log.Add(1, Kind::kNewCorner, 30, 2);
  log.Add(1, Kind::kNewCorner, 80, kClutter);
  log.Add(2, Kind::kDropped, -1, 1);
  log.Add(1, Kind::kKnownWall, 10, kLabelInvalid);
  log.decisions.push_back({static_cast<std::int64_t>(log.labels.size()), 0, Kind::kKnownWall, 10});
  return log;
}

MapFeature WallFeature(int id, double r, double phi) {
  MapFeature f;
  f.id = id;
  f.type = MapFeature::Type::kWall;
  f.params << r, phi, 0.0;
  return f;
}

// The final map on the true lines: walls 10, 40, 70 on walls 0, 2, 1; corner 30 at (10, 3)
// with A along +y (wall 1's line) and B along −x (wall 2's); wall 60 fused away.
std::vector<MapFeature> ExactMap() {
  const TrueMapRef t = Truth();
  MapFeature corner;
  corner.id = 30;
  corner.type = MapFeature::Type::kConcaveCorner;
  corner.params << 10.0, 3.0, 0.5 * kPi;
  return {WallFeature(10, t.walls[0].r_m, t.walls[0].phi_rad), corner,
          WallFeature(40, t.walls[2].r_m, t.walls[2].phi_rad),
          WallFeature(70, t.walls[1].r_m, t.walls[1].phi_rad)};
}

// The same map turned by θ about c (the start, far from the room): a map whose heading has
// drifted, every association unchanged.
std::vector<MapFeature> Turned(std::vector<MapFeature> map, double theta, Vec2 c) {
  const auto rotate = [&](Vec2 p) {
    const Vec2 d = p - c;
    return c + Vec2{std::cos(theta) * d.x - std::sin(theta) * d.y,
                    std::sin(theta) * d.x + std::cos(theta) * d.y};
  };
  for (MapFeature& f : map) {
    if (f.type == MapFeature::Type::kWall) {
      const Vec2 foot = rotate(f.params[0] * Perp(UnitVector(f.params[1])));
      f.params[1] = WrapAngle(f.params[1] + theta);
      f.params[0] = Dot(Perp(UnitVector(f.params[1])), foot);
    } else {
      const Vec2 p = rotate({f.params[0], f.params[1]});
      f.params << p.x, p.y, WrapAngle(f.params[2] + theta);
    }
  }
  return map;
}

void ExpectIdentityCounts(const AssociationScore& s) {
  EXPECT_EQ(s.beams, 93);  // 95 decisions, 2 without a valid label
  EXPECT_EQ(s.feature_correct, 28 + 10 + 8 + 5 + 4 + 3);
  EXPECT_EQ(s.feature_wrong, 4 + 1 + 2 + 2);
  EXPECT_EQ(s.feature_wrong_adjacent, 2 + 1 + 2 + 2);
  EXPECT_EQ(s.feature_wrong_parallel, 1);
  EXPECT_EQ(s.feature_wrong_other, 1);
  EXPECT_EQ(s.clutter_as_feature, 2);
  EXPECT_EQ(s.wall_as_clutter, 3);
  EXPECT_EQ(s.clutter_as_clutter, 4);
  EXPECT_EQ(s.new_feature, 4 + 5 + 2 + 2 + 2);
  EXPECT_EQ(s.new_feature_on_clutter, 2);
  EXPECT_EQ(s.dropped, 2);
  EXPECT_EQ(s.lines, 6);         // 10, 30 A, 30 B, 40, 60, 70
  EXPECT_EQ(s.lines_impure, 1);  // 70: 2 of 5 wrong; 10 has 6 of 34, 30 B 2 of 10 (not > 20 %)
  EXPECT_EQ(s.wall_inits, 3);    // 10, 40, 60 (the pending track is none yet)
  EXPECT_EQ(s.wall_inits_mixed, 1);
}

TEST(AssociationEvaluationTest, LineClassesJoinCollinearWallsOnly) {
  const TrueMapRef t = Truth();
  EXPECT_EQ(TrueLineClasses(t), (std::vector<int>{0, 1, 2, 3, 0, 5}));
  const std::vector<int> cls = TrueLineClasses(t);
  EXPECT_TRUE(ClassesAdjacent(t, cls, 0, 1));
  EXPECT_TRUE(ClassesAdjacent(t, cls, 3, 0));
  EXPECT_FALSE(ClassesAdjacent(t, cls, 0, 2));  // opposite walls
  EXPECT_FALSE(ClassesAdjacent(t, cls, 5, 0));
}

TEST(AssociationEvaluationTest, IdentityIsTheMajorityOfCommittedAndInitialisingBeams) {
  const Log log = HandLog();
  const AssociationIdentity id = ComputeAssociationIdentity(log.decisions, log.labels, Truth());
  EXPECT_EQ(id.IdentityOf({10, 0}), 0);
  EXPECT_EQ(id.IdentityOf({30, 0}), 1);
  EXPECT_EQ(id.IdentityOf({30, 1}), 2);
  EXPECT_EQ(id.IdentityOf({40, 0}), 2);
  EXPECT_EQ(id.IdentityOf({60, 0}), 3);
  EXPECT_EQ(id.IdentityOf({70, 0}), 1);
  EXPECT_EQ(id.IdentityOf({80, 0}), -1);  // a corner whose only beam was clutter
  EXPECT_TRUE(id.Right({10, 0}, 4));      // the collinear piece beyond the gap
  EXPECT_FALSE(id.Right({10, 0}, kClutter));
  EXPECT_EQ(id.init_votes.at(10), (std::map<int, int>{{0, 3}, {1, 1}}));
}

TEST(AssociationEvaluationTest, InitialisingBeamsDecideTheIdentity) {
  // Wall 90 committed 2 beams on wall 1 and 1 on wall 0, initialised from 3 on wall 0: it
  // stands for wall 0 (4 votes against 2), so the 2 beams on wall 1 are wrong.
  Log log;
  log.Add(3, Kind::kNewWall, 90, 0);
  log.Add(2, Kind::kKnownWall, 90, 1);
  log.Add(1, Kind::kKnownWall, 90, 0);
  const AssociationScore s = ScoreAssociation(log.decisions, log.labels, Truth());
  EXPECT_EQ(s.feature_correct, 1);
  EXPECT_EQ(s.feature_wrong, 2);
  EXPECT_EQ(s.feature_wrong_adjacent, 2);
  EXPECT_EQ(s.wall_inits_mixed, 0);
  EXPECT_EQ(s.feature_off_final_map, -1);  // no final map given
}

TEST(AssociationEvaluationTest, EveryCounterOfAHandCountedLog) {
  const Log log = HandLog();
  const std::vector<MapFeature> map = ExactMap();
  const AssociationScore s = ScoreAssociation(log.decisions, log.labels, Truth(), &map);
  ExpectIdentityCounts(s);
  // On the exact map the geometric count finds the same 9 wrong beams, plus the 4 beams of
  // wall 60, which is no longer in the map.
  EXPECT_EQ(s.feature_off_final_map, 9 + 4);
}

TEST(AssociationEvaluationTest, AMapTurnedByThreeDegreesLeavesTheIdentityCountsUnchanged) {
  // Turned by 3° about (−10, −10): a line through a wall's midpoint m moves off m by about
  // θ·|(m − c)·u| — 0.94 m for walls 0 and 2 (18 m along x), 0.60 m for walls 1 and 3
  // (11.5 m along y), 1.13 m for wall 4 — far beyond the 20 cm gate.
  const Log log = HandLog();
  const std::vector<MapFeature> map = Turned(ExactMap(), DegToRad(3.0), {-10.0, -10.0});
  const AssociationScore s = ScoreAssociation(log.decisions, log.labels, Truth(), &map);
  ExpectIdentityCounts(s);
  // The geometric count calls every committed beam on a true wall wrong: 58 right + 9 wrong.
  EXPECT_EQ(s.feature_off_final_map, 67);
}

}  // namespace
}  // namespace irslam::slam
