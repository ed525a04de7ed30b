// Specifies scenario based data association (slam/scenario/scenario_estimator.h) on constructed scans:
// pure-Eigen geometry (line segments, one exact ray per beam, seeded Gaussian range noise),
// exact odometry, no engine. A straight wall, a concave and a convex corner approached along
// a wall must each end in the right committed scenario; wrong branches die within a bounded
// number of beams; the N-best cap and merging hold.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "core/angle.h"
#include "core/random.h"
#include "slam/motion_model.h"
#include "slam/range_prediction.h"
#include "slam/scenario/branch_merge.h"
#include "slam/scenario/line_fusion.h"
#include "slam/scenario/scenario_estimator.h"
#include "slam/wall_model.h"
#include "tests/slam/scenario/constructed_scans.h"

namespace irslam::slam::scenario {
namespace {

using constructed::ConstructedScan;
using constructed::CountStream;
using constructed::ExpectSameEstimate;
using constructed::Leg;
using constructed::Segment;

struct ConstructedRun {
  std::vector<Segment> walls;
  Pose2 start;
  std::vector<Leg> legs;
  std::uint64_t seed{1};
};

struct RunOutcome {
  Eigen::Vector3d truth;
  int max_hypotheses{1};
  int longest_ambiguity_beams{0};  // valid beams while more than one branch lived
};

constexpr int kStepsPerScan = 5;  // 100 Hz encoders, 20 Hz scans

EstimatorDef MakeDef(Pose2 start) {
  EstimatorDef def;
  def.jacobians = JacobianMode::kFej;
  def.robot.sensors = DefaultIrSensors();
  def.start = start;
  return def;
}

// Drives `est` along the legs: integer encoder counts whose motion (SPEC §5.1) is the truth,
// ranges by ray casting from the true pose with σ = noise_rel · d.
RunOutcome Drive(const ConstructedRun& run, ScenarioEstimator& est, const EstimatorDef& def) {
  RandomStream noise(run.seed, "scenario test range noise");
  RunOutcome out;
  out.truth = Eigen::Vector3d(run.start.x, run.start.y, run.start.theta_rad);
  CountStream counts(def.robot);
  int step = 0, ambiguity = 0;
  for (const Leg& leg : run.legs) {
    for (int k = 0; k < leg.steps; ++k, ++step) {
      const auto [counts_left, counts_right] = counts.Step(leg);
      out.truth = PropagatePose(out.truth, counts_left, counts_right, def.robot);
      est.Predict(counts_left, counts_right);
      if (step % kStepsPerScan != kStepsPerScan - 1) continue;
      const std::vector<RangeReading> scan = ConstructedScan(out.truth, def.robot.sensors, run.walls, noise);
      const auto valid = std::count_if(scan.begin(), scan.end(), [](const RangeReading& r) { return r.valid(); });
      est.Update(scan, nullptr);
      out.max_hypotheses = std::max(out.max_hypotheses, est.hypotheses());
      ambiguity = est.hypotheses() > 1 ? ambiguity + static_cast<int>(valid) : 0;
      out.longest_ambiguity_beams = std::max(out.longest_ambiguity_beams, ambiguity);
    }
  }
  return out;
}

constexpr double kSpeed_m_per_step = 0.002;  // 0.2 m/s at 100 Hz

// Along y = 0 (free above), 0.35 m from it, heading +x.
ConstructedRun StraightWallRun(std::uint64_t seed) {
  return {{{{-5.0, 0.0}, {5.0, 0.0}}}, {0.0, 0.35, 0.0}, {{1000, kSpeed_m_per_step, 0.0}}, seed};
}

// Along y = 0 into the concave corner (2, 0) with the wall x = 2; turn left on the spot,
// then along x = 2 upwards.
ConstructedRun ConcaveCornerRun(std::uint64_t seed) {
  const int turn_steps = 150;
  return {{{{-5.0, 0.0}, {2.0, 0.0}}, {{2.0, 0.0}, {2.0, 5.0}}},
          {0.0, 0.35, 0.0},
          {{800, kSpeed_m_per_step, 0.0},
           {turn_steps, 0.0, 0.5 * kPi / turn_steps},
           {600, kSpeed_m_per_step, 0.0}},
          seed};
}

// Along y = 0 to the convex corner (1, 0) where the wall turns down along x = 1; a right arc
// of radius 0.35 m around the corner, then along x = 1 downwards.
ConstructedRun ConvexCornerRun(std::uint64_t seed) {
  const double radius_m = 0.35;
  const int arc_steps = static_cast<int>(std::lround(0.5 * kPi * radius_m / kSpeed_m_per_step));
  return {{{{-5.0, 0.0}, {1.0, 0.0}}, {{1.0, 0.0}, {1.0, -5.0}}},
          {-1.0, 0.35, 0.0},
          {{1000, kSpeed_m_per_step, 0.0},
           {arc_steps, kSpeed_m_per_step, -0.5 * kPi / arc_steps},
           {600, kSpeed_m_per_step, 0.0}},
          seed};
}

int CountType(const std::vector<MapFeature>& map, MapFeature::Type type) {
  int n = 0;
  for (const MapFeature& f : map) n += f.type == type ? 1 : 0;
  return n;
}

const MapFeature* FindType(const std::vector<MapFeature>& map, MapFeature::Type type) {
  for (const MapFeature& f : map) {
    if (f.type == type) return &f;
  }
  return nullptr;
}

class ScenarioSeededTest : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(ScenarioSeededTest, StraightWallCommitsOneKnownWall) {
  const ConstructedRun run = StraightWallRun(GetParam());
  const EstimatorDef def = MakeDef(run.start);
  ScenarioEstimator est(def);
  const RunOutcome out = Drive(run, est, def);
  const std::vector<MapFeature> map = est.map();
  ASSERT_EQ(map.size(), 1u);
  ASSERT_EQ(map[0].type, MapFeature::Type::kWall);
  EXPECT_NEAR(map[0].params(0), 0.0, 0.02);                 // r_w of y = 0
  EXPECT_NEAR(WrapAngle(map[0].params(1)), 0.0, DegToRad(2.0));  // φ_w = 0, free side up
  EXPECT_EQ(est.hypotheses(), 1);
  // Once the wall is in the map every beam on it is committed to it.
  const std::vector<BeamDecision> decisions = est.decisions();
  std::size_t first_known = decisions.size();
  for (std::size_t k = 0; k < decisions.size(); ++k) {
    if (decisions[k].kind == BeamDecision::Kind::kKnownWall) {
      first_known = k;
      break;
    }
  }
  ASSERT_LT(first_known, decisions.size());
  int known = 0;
  for (std::size_t k = first_known; k < decisions.size(); ++k) {
    known += decisions[k].kind == BeamDecision::Kind::kKnownWall &&
             decisions[k].feature_id == map[0].id;
  }
  EXPECT_GE(known, static_cast<int>(0.95 * static_cast<double>(decisions.size() - first_known)));
  EXPECT_NEAR(out.truth(0), est.pose().x, 0.05);
  EXPECT_NEAR(out.truth(1), est.pose().y, 0.02);
}

TEST_P(ScenarioSeededTest, ConcaveCornerApproachedAlongWallIsCommittedConcave) {
  const ConstructedRun run = ConcaveCornerRun(GetParam());
  const EstimatorDef def = MakeDef(run.start);
  ScenarioEstimator est(def);
  Drive(run, est, def);
  const std::vector<MapFeature> map = est.map();
  EXPECT_EQ(est.hypotheses(), 1);
  EXPECT_EQ(CountType(map, MapFeature::Type::kConvexCorner), 0);
  ASSERT_EQ(CountType(map, MapFeature::Type::kConcaveCorner), 1);
  const MapFeature* corner = FindType(map, MapFeature::Type::kConcaveCorner);
  EXPECT_NEAR(corner->params(0), 2.0, 0.05);
  EXPECT_NEAR(corner->params(1), 0.0, 0.05);
  // Concave (2, 0) with the incoming wall y = 0 as segment B: φ_c = 0 + π/2.
  EXPECT_NEAR(WrapAngle(corner->params(2) - 0.5 * kPi), 0.0, DegToRad(3.0));
  // The wall became segment B and left the state; the beams on x = 2 go to segment A.
  EXPECT_EQ(CountType(map, MapFeature::Type::kWall), 0);
  int on_a = 0, on_b = 0;
  for (const BeamDecision& d : est.decisions()) {
    on_a += d.kind == BeamDecision::Kind::kCornerA && d.feature_id == corner->id;
    on_b += d.kind == BeamDecision::Kind::kCornerB && d.feature_id == corner->id;
    // No decision names a feature that left the state: the beams once decided on the wall
    // y = 0 are reported on the segment it became.
    if (d.kind == BeamDecision::Kind::kKnownWall || d.kind == BeamDecision::Kind::kCornerA ||
        d.kind == BeamDecision::Kind::kCornerB) {
      EXPECT_EQ(d.feature_id, corner->id) << "scan " << d.scan << " sensor " << d.sensor;
    }
  }
  EXPECT_GE(on_a, 100);
  // 1.6 m along y = 0 is 160 scans, 320 beams; the wall needs ≥ 0.25 m of spread (≤ 0.5 m
  // of travel with the side beam alone) before it is mapped, the front beam meets x = 2 in
  // the last ≈ 0.4 m: at least 2·(1.6 − 0.5 − 0.4)·100 = 140 beams lie on B, most far more.
  EXPECT_GE(on_b, 140);
}

TEST_P(ScenarioSeededTest, ConvexCornerApproachedAlongWallIsCommittedConvex) {
  const ConstructedRun run = ConvexCornerRun(GetParam());
  const EstimatorDef def = MakeDef(run.start);
  ScenarioEstimator est(def);
  Drive(run, est, def);
  const std::vector<MapFeature> map = est.map();
  EXPECT_EQ(est.hypotheses(), 1);
  EXPECT_EQ(CountType(map, MapFeature::Type::kConcaveCorner), 0);
  ASSERT_EQ(CountType(map, MapFeature::Type::kConvexCorner), 1);
  const MapFeature* corner = FindType(map, MapFeature::Type::kConvexCorner);
  EXPECT_NEAR(corner->params(0), 1.0, 0.05);
  EXPECT_NEAR(corner->params(1), 0.0, 0.05);
  // Convex with the incoming wall y = 0 (φ_w = 0) as segment A: φ_c = φ_w − π.
  EXPECT_NEAR(WrapAngle(corner->params(2) - kPi), 0.0, DegToRad(3.0));
  EXPECT_EQ(CountType(map, MapFeature::Type::kWall), 0);
}

// Along y = 0 into the concave corner (2, 0), up x = 2 into the concave corner (2, 1.6):
// with chaining the second corner grows from the first one's segment on x = 2 (SPEC §5.3);
// without, the wall y = 1.6 is a wall of its own.
ConstructedRun TwoCornerRun(std::uint64_t seed) {
  const int turn_steps = 150;
  return {{{{-5.0, 0.0}, {2.0, 0.0}}, {{2.0, 0.0}, {2.0, 1.6}}, {{2.0, 1.6}, {-5.0, 1.6}}},
          {0.0, 0.35, 0.0},
          {{800, kSpeed_m_per_step, 0.0},
           {turn_steps, 0.0, 0.5 * kPi / turn_steps},
           {450, kSpeed_m_per_step, 0.0},
           {turn_steps, 0.0, 0.5 * kPi / turn_steps},
           {600, kSpeed_m_per_step, 0.0}},
          seed};
}

TEST_P(ScenarioSeededTest, ChainedCornerGrowsFromTheFirstCornersSegment) {
  const ConstructedRun run = TwoCornerRun(GetParam());
  EstimatorDef def = MakeDef(run.start);
  def.scenario.chain_corners = true;
  ScenarioEstimator est(def);
  Drive(run, est, def);
  const std::vector<MapFeature> map = est.map();
  ASSERT_EQ(CountType(map, MapFeature::Type::kConcaveCorner), 2);
  EXPECT_EQ(CountType(map, MapFeature::Type::kConvexCorner), 0);
  EXPECT_EQ(CountType(map, MapFeature::Type::kWall), 0);
  std::vector<Vec2> corners;
  for (const MapFeature& f : map) corners.push_back({f.params(0), f.params(1)});
  std::sort(corners.begin(), corners.end(), [](Vec2 a, Vec2 b) { return a.y < b.y; });
  EXPECT_LT(Distance(corners[0], Vec2{2.0, 0.0}), 0.05);
  EXPECT_LT(Distance(corners[1], Vec2{2.0, 1.6}), 0.05);

  def.scenario.chain_corners = false;
  ScenarioEstimator plain(def);
  Drive(run, plain, def);
  EXPECT_EQ(CountType(plain.map(), MapFeature::Type::kConcaveCorner), 1);
}

TEST_P(ScenarioSeededTest, WrongBranchesDieWithinTheAmbiguityLimit) {
  // At both corners the readings are ambiguous for a while (corner, a new wall or clutter);
  // the losing branches die by the measurements within the ambiguity limit (30 beams) —
  // the drop rule may settle at most the odd beam of a sparse stretch (no returns while
  // turning around the convex corner still count as travel).
  for (const ConstructedRun& run : {ConcaveCornerRun(GetParam()), ConvexCornerRun(GetParam())}) {
    const EstimatorDef def = MakeDef(run.start);
    ScenarioEstimator est(def);
    const RunOutcome out = Drive(run, est, def);
    EXPECT_GT(out.max_hypotheses, 1) << "no branching: nothing was tested";
    EXPECT_LT(out.longest_ambiguity_beams, def.scenario.ambiguity_max_beams);
    EXPECT_LE(est.scenario_counters().beams_dropped, 1);
    EXPECT_GT(est.scenario_counters().commits, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, ScenarioSeededTest, ::testing::Values(1, 2, 3, 4, 5));

TEST(ScenarioEstimatorTest, NBestCapBoundsTheLiveBranches) {
  // With pruning, merging, commits and drops switched off, branches pile up to the cap and
  // never beyond it.
  for (int cap : {1, 3, 8}) {
    const ConstructedRun run = ConcaveCornerRun(1);
    EstimatorDef def = MakeDef(run.start);
    def.scenario.max_branches = cap;
    def.scenario.prune_log_ratio = 1e9;
    def.scenario.commit_log_ratio = 1e9;
    def.scenario.ambiguity_max_beams = 1 << 30;
    def.scenario.ambiguity_max_travel_m = 1e9;
    def.scenario.merge_pose_chi2 = -1.0;  // no two maps agree
    ScenarioEstimator est(def);
    const RunOutcome out = Drive(run, est, def);
    EXPECT_EQ(out.max_hypotheses, cap);
    EXPECT_EQ(est.scenario_counters().max_branches, cap);
  }
}

TEST(ScenarioEstimatorTest, AgreeingMapsMergeAndDifferentMapsDoNot) {
  const EstimatorDef def = MakeDef({0.0, 0.35, 0.0});
  EkfSlam filter(def.robot, def.odometry, JacobianMode::kFej, def.start,
                 Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal());
  ScenarioBranch a(filter);
  ScenarioBranch b(filter);
  EXPECT_TRUE(MapsAgree(a, b, def.scenario));
  // A wall in one map only.
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(2, filter.state_size());
  b.filter.AddFeature(StateKind::kWall, Eigen::Vector2d(0.0, 0.0), G,
                      Eigen::Vector2d(1e-4, 1e-4).asDiagonal());
  EXPECT_FALSE(MapsAgree(a, b, def.scenario));
  a.filter.AddFeature(StateKind::kWall, Eigen::Vector2d(0.005, 0.0), G,
                      Eigen::Vector2d(1e-4, 1e-4).asDiagonal());
  EXPECT_TRUE(MapsAgree(a, b, def.scenario));  // 0.5σ apart
  ScenarioBranch c(a.filter);
  c.filter.AddFeature(StateKind::kWall, Eigen::Vector2d(1.0, kPi / 2), Eigen::MatrixXd::Zero(2, c.filter.state_size()),
                      Eigen::Vector2d(1e-4, 1e-4).asDiagonal());
  ScenarioBranch d(a.filter);
  d.filter.AddFeature(StateKind::kWall, Eigen::Vector2d(1.05, kPi / 2), Eigen::MatrixXd::Zero(2, d.filter.state_size()),
                      Eigen::Vector2d(1e-4, 1e-4).asDiagonal());
  EXPECT_FALSE(MapsAgree(c, d, def.scenario));  // a wall 5σ apart
}

// Loop closure on lines: the same wall mapped twice (two features 1 cm apart, each known to
// 3 cm) is made one. With a perfect constraint both then have the same line and
// their difference no variance; with a tolerance σ the difference is what a linear update on
// Δr with prior variance v = 2·(3 cm)² leaves: mean Δr·σ²/(v + σ²), variance v·σ²/(v + σ²).
// A parallel wall 0.5 m away, or one 5 cm away but each known to 5 mm, stays apart.
TEST(ScenarioEstimatorTest, CoincidentLinesAreFusedAndDistinctOnesAreNot) {
  const EstimatorDef def = MakeDef({0.0, 0.35, 0.0});
  const auto with_walls = [&](double r2, double sigma) {
    EkfSlam filter(def.robot, def.odometry, JacobianMode::kFej, def.start,
                   Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal());
    const Eigen::Matrix2d cov = Eigen::Vector2d(sigma * sigma, 1e-4).asDiagonal();
    filter.AddFeature(StateKind::kWall, Eigen::Vector2d(0.0, 0.0),
                      Eigen::MatrixXd::Zero(2, filter.state_size()), cov);
    filter.AddFeature(StateKind::kWall, Eigen::Vector2d(r2, 0.0),
                      Eigen::MatrixXd::Zero(2, filter.state_size()), cov);
    return ScenarioBranch(filter);
  };
  const double v = 2.0 * 0.03 * 0.03;
  for (const double tolerance_m : {0.0, 0.005}) {
    SCOPED_TRACE(tolerance_m);
    ScenarioOptions o = def.scenario;
    o.fuse_sigma_m = tolerance_m;
    o.fuse_sigma_rad = 0.0;
    ScenarioBranch same = with_walls(0.01, 0.03);
    EXPECT_EQ(FuseCoincidentLines(same, o), 1);
    const std::vector<StateBlock>& b = same.filter.blocks();
    const Eigen::Vector2d w1 = same.filter.mean().segment<2>(b[0].offset);
    const Eigen::Vector2d w2 = same.filter.mean().segment<2>(b[1].offset);
    const double s2 = tolerance_m * tolerance_m;
    EXPECT_NEAR(w2(0) - w1(0), 0.01 * s2 / (v + s2), 1e-6);
    EXPECT_NEAR(0.5 * (w1(0) + w2(0)), 0.005, 1e-9);  // equal weights: about the mean of the two
    const double var_diff = same.filter.covariance()(b[0].offset, b[0].offset) +
                            same.filter.covariance()(b[1].offset, b[1].offset) -
                            2.0 * same.filter.covariance()(b[0].offset, b[1].offset);
    EXPECT_NEAR(var_diff, v * s2 / (v + s2), 1e-8);
    EXPECT_EQ(FuseCoincidentLines(same, o), 0);  // once is enough
  }
  ASSERT_EQ(def.scenario.fuse_sigma_m, 0.005);  // the default: 5 mm (and 0.25°)

  ScenarioBranch far = with_walls(0.5, 0.03);
  EXPECT_EQ(FuseCoincidentLines(far, def.scenario), 0);
  ScenarioBranch sure = with_walls(0.05, 0.005);  // 7σ of the difference apart
  EXPECT_EQ(FuseCoincidentLines(sure, def.scenario), 0);
}

// The gauge rows against geometry: move a wall's line and a corner by a small global
// translation t and rotation δψ about the origin, recompute their parameters (the wall's
// anchor stays where it is, as in the filter), and compare the change with N·(t, δψ).
TEST(ScenarioEstimatorTest, FeatureGaugeRowsAreTheParametersChangeUnderAGlobalMotion) {
  const double h = 1e-7;
  const Vec2 anchor{1.5, -0.7};
  StateBlock wall;
  wall.kind = StateKind::kWall;
  wall.dim = 2;
  wall.anchor = anchor;
  const double d = 0.3, phi = 0.4;
  const auto moved_wall = [&](const Eigen::Vector3d& g) {
    const Vec2 u = UnitVector(phi), n = Perp(u);
    const Vec2 p0 = anchor + d * n;  // a point of the line
    const double c = std::cos(g(2)), s = std::sin(g(2));
    const Vec2 p1{c * p0.x - s * p0.y + g(0), s * p0.x + c * p0.y + g(1)};
    const double phi1 = phi + g(2);
    return Eigen::Vector2d(Dot(Perp(UnitVector(phi1)), p1 - anchor), phi1);
  };
  StateBlock corner;
  corner.kind = StateKind::kConcaveCorner;
  corner.dim = 3;
  const Eigen::Vector3d c0(2.0, -1.25, 0.7);
  const auto moved_corner = [&](const Eigen::Vector3d& g) {
    const double c = std::cos(g(2)), s = std::sin(g(2));
    return Eigen::Vector3d(c * c0(0) - s * c0(1) + g(0), s * c0(0) + c * c0(1) + g(1), c0(2) + g(2));
  };
  const Eigen::Matrix3d N_wall = FeatureGaugeRows(wall, Eigen::Vector3d(d, phi, 0.0));
  const Eigen::Matrix3d N_corner = FeatureGaugeRows(corner, c0);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d g = h * Eigen::Vector3d::Unit(k);
    const Eigen::Vector2d dw = (moved_wall(g) - moved_wall(-g)) / (2 * h);
    const Eigen::Vector3d dc = (moved_corner(g) - moved_corner(-g)) / (2 * h);
    EXPECT_NEAR(dw(0), N_wall(0, k), 1e-6) << "wall d, gauge column " << k;
    EXPECT_NEAR(dw(1), N_wall(1, k), 1e-6) << "wall phi, gauge column " << k;
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(dc(r), N_corner(r, k), 1e-6) << r << ", " << k;
  }
  // An axis direction only turns with the map.
  StateBlock axis;
  axis.kind = StateKind::kAxis;
  axis.dim = 1;
  EXPECT_EQ(FeatureGaugeRows(axis, Eigen::Vector3d(0.3, 0.0, 0.0)).row(0),
            Eigen::RowVector3d(0.0, 0.0, 1.0));
}

// The observability-constrained Jacobian sees no gauge motion, differs from H only along
// the gauge (H' v = H v for every v orthogonal to N's columns), and keeps H that already
// sees none; a rank-deficient N (a zero column) is allowed.
TEST(ScenarioEstimatorTest, ObservabilityConstrainedJacobianDropsOnlyTheGaugePart) {
  RandomStream rng(7, "oc_jacobian");
  Eigen::MatrixXd H(2, 5), N(5, 3);
  for (Eigen::Index i = 0; i < H.size(); ++i) H(i) = rng.Gaussian();
  for (Eigen::Index i = 0; i < N.size(); ++i) N(i) = rng.Gaussian();
  N.col(1).setZero();
  const Eigen::MatrixXd Hc = ObservabilityConstrained(H, N);
  EXPECT_LT((Hc * N).norm(), 1e-12);
  Eigen::VectorXd v(5);
  for (int i = 0; i < 5; ++i) v(i) = rng.Gaussian();
  // N has rank 2: its column space is spanned by N's columns 0 and 2.
  Eigen::MatrixXd span(5, 2);
  span << N.col(0), N.col(2);
  const Eigen::MatrixXd P = span * (span.transpose() * span).inverse() * span.transpose();
  const Eigen::VectorXd v_perp = v - P * v;
  EXPECT_LT((Hc * v_perp - H * v_perp).norm(), 1e-12);
  EXPECT_GT((Hc - H).norm(), 1e-3);  // it did change H
  const Eigen::MatrixXd H_free = H * (Eigen::MatrixXd::Identity(5, 5) - P);
  EXPECT_LT((ObservabilityConstrained(H_free, N) - H_free).norm(), 1e-12);
}

// With FEJ the constrained fusion still makes two non-parallel copies of one wall (1 cm and
// 1.1° apart) one line, to within what dropping the gauge part of its Jacobian leaves.
TEST(ScenarioEstimatorTest, ObservabilityConstrainedFusionStillMakesTheLinesOne) {
  const EstimatorDef def = MakeDef({0.0, 0.35, 0.0});
  EkfSlam filter(def.robot, def.odometry, JacobianMode::kFej, def.start,
                 Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal());
  const Eigen::Matrix2d cov = Eigen::Vector2d(0.03 * 0.03, 0.03 * 0.03).asDiagonal();
  filter.AddFeature(StateKind::kWall, Eigen::Vector2d(0.0, 0.0),
                    Eigen::MatrixXd::Zero(2, filter.state_size()), cov, Vec2{0.5, 0.0});
  filter.AddFeature(StateKind::kWall, Eigen::Vector2d(0.01, 0.02),
                    Eigen::MatrixXd::Zero(2, filter.state_size()), cov, Vec2{1.5, 0.0});
  ScenarioBranch branch(filter);
  ASSERT_TRUE(def.scenario.fuse_observability_constrained);
  const auto gap = [&] {
    const std::vector<StateBlock>& b = branch.filter.blocks();
    Eigen::Vector2d l1 = WallAboutOrigin(branch.filter.mean().segment<2>(b[0].offset), b[0].anchor);
    Eigen::Vector2d l2 = WallAboutOrigin(branch.filter.mean().segment<2>(b[1].offset), b[1].anchor);
    return Eigen::Vector2d(l1(0) - l2(0), WrapAngle(l1(1) - l2(1)));
  };
  const Eigen::Vector2d before = gap();
  EXPECT_EQ(FuseCoincidentLines(branch, def.scenario), 1);
  const Eigen::Vector2d after = gap();
  EXPECT_LT(std::abs(after(0)), 0.1 * std::abs(before(0)));
  EXPECT_LT(std::abs(after(1)), 0.1 * std::abs(before(1)));
}

TEST(ScenarioEstimatorTest, MergingKeepsOneBranchOnAPlainWall) {
  // Every beam on the wall could also be clutter; those children have the same map and merge.
  const ConstructedRun run = StraightWallRun(1);
  const EstimatorDef def = MakeDef(run.start);
  ScenarioEstimator est(def);
  Drive(run, est, def);
  EXPECT_GT(est.scenario_counters().merged, 100);
  EXPECT_EQ(est.hypotheses(), 1);
}

TEST(ScenarioEstimatorTest, RejectsBadOptions) {
  EstimatorDef def = MakeDef({0.0, 0.0, 0.0});
  def.scenario.max_branches = 0;
  EXPECT_THROW(ScenarioEstimator{def}, std::invalid_argument);
  def = MakeDef({0.0, 0.0, 0.0});
  def.scenario.detection_probability = 1.0;
  EXPECT_THROW(ScenarioEstimator{def}, std::invalid_argument);
  def = MakeDef({0.0, 0.0, 0.0});
  def.robot.sensors.clear();
  EXPECT_THROW(ScenarioEstimator{def}, std::invalid_argument);
}

TEST(ScenarioEstimatorTest, SameInputsGiveIdenticalOutputs) {
  const ConstructedRun run = ConvexCornerRun(3);
  const EstimatorDef def = MakeDef(run.start);
  ScenarioEstimator a(def), b(def);
  Drive(run, a, def);
  Drive(run, b, def);
  ExpectSameEstimate(a, b);
}

}  // namespace
}  // namespace irslam::slam::scenario
